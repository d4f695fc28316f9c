// Small tensor helpers shared by every law with strength: deviatoric part, effective stress,
// the Jaumann rotation and the elastic trial of the update contract (point_state.hpp).
#pragma once

#include "material/point_state.hpp"

namespace sphimpact::material {

inline Mat3 deviatoric_part(const Mat3& a) {
  return a - (a.trace() / 3.0) * Mat3::Identity();
}

// Effective (von Mises) stress sqrt(3/2 s:s) of a deviator.
inline double effective_stress(const Mat3& s) {
  return std::sqrt(1.5 * s.squaredNorm());
}

// Equivalent strain rate sqrt(2/3 D':D'): equals the axial rate in incompressible uniaxial flow.
inline double equivalent_strain_rate(const Mat3& D) {
  return std::sqrt(2.0 / 3.0 * deviatoric_part(D).squaredNorm());
}

// Keeps s exactly symmetric and traceless against round-off drift.
inline void clean_deviator(Mat3& s) {
  s = deviatoric_part(0.5 * (s + s.transpose()));
}

// Jaumann rotation over dt: s += dt (W s - s W), W the spin (antisymmetric).
inline void jaumann_rotate(Mat3& s, const Mat3& W, double dt) {
  s += dt * (W * s - s * W);
}

// Jaumann rotation over dt, then the elastic trial 2 G D' dt (the order of the contract).
inline void rotate_and_trial(Mat3& s, const StepKinematics& k, double G) {
  jaumann_rotate(s, k.W, k.dt);
  s += (2.0 * G * k.dt) * deviatoric_part(k.D);
  clean_deviator(s);
}

}  // namespace sphimpact::material

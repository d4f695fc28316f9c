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

// Jaumann rotation over dt: s += dt (W s - s W), s symmetric and W the spin (antisymmetric);
// reads the upper triangles. The increment is symmetric and traceless, so its six entries are
// written out (a third of the multiplications of the two 3x3 products; the rotation was ~5% of
// the RZ glass step).
inline void jaumann_rotate(Mat3& s, const Mat3& W, double dt) {
  const double w01 = W(0, 1), w02 = W(0, 2), w12 = W(1, 2);
  const double s00 = s(0, 0), s11 = s(1, 1), s22 = s(2, 2);
  const double s01 = s(0, 1), s02 = s(0, 2), s12 = s(1, 2);
  s(0, 0) = s00 + dt * (2.0 * (w01 * s01 + w02 * s02));
  s(1, 1) = s11 + dt * (2.0 * (w12 * s12 - w01 * s01));
  s(2, 2) = s22 - dt * (2.0 * (w02 * s02 + w12 * s12));
  s(0, 1) = s(1, 0) = s01 + dt * (w01 * (s11 - s00) + w02 * s12 + w12 * s02);
  s(0, 2) = s(2, 0) = s02 + dt * (w02 * (s22 - s00) + w01 * s12 - w12 * s01);
  s(1, 2) = s(2, 1) = s12 + dt * (w12 * (s22 - s11) - w01 * s02 - w02 * s01);
}

// Jaumann rotation over dt, then the elastic trial 2 G D' dt (the order of the contract); s
// comes out exactly symmetric (written so) and traceless to round-off (its trace removed).
// Returns the trial's effective stress, from the entries as they are computed: read back from
// memory, the scalar stores stalled the vector loads of s.squaredNorm() (store forwarding).
inline double rotate_and_trial(Mat3& s, const StepKinematics& k, double G) {
  jaumann_rotate(s, k.W, k.dt);
  const double g = 2.0 * G * k.dt;
  const Mat3& D = k.D;
  const double mean_D = D.trace() / 3.0;
  double s00 = s(0, 0) + g * (D(0, 0) - mean_D);
  double s11 = s(1, 1) + g * (D(1, 1) - mean_D);
  double s22 = s(2, 2) + g * (D(2, 2) - mean_D);
  const double s01 = s(0, 1) + g * D(0, 1);
  const double s02 = s(0, 2) + g * D(0, 2);
  const double s12 = s(1, 2) + g * D(1, 2);
  const double mean_s = (s00 + s11 + s22) / 3.0;
  s00 -= mean_s;
  s11 -= mean_s;
  s22 -= mean_s;
  s(0, 0) = s00;
  s(1, 1) = s11;
  s(2, 2) = s22;
  s(0, 1) = s(1, 0) = s01;
  s(0, 2) = s(2, 0) = s02;
  s(1, 2) = s(2, 1) = s12;
  const double ss = s00 * s00 + s11 * s11 + s22 * s22 + 2.0 * (s01 * s01 + s02 * s02 + s12 * s12);
  return std::sqrt(1.5 * ss);
}

}  // namespace sphimpact::material

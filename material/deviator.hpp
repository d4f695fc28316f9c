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

// Jaumann rotation over dt, then the elastic trial 2 G D' dt (the order of the contract).
// The rotation s + dt (W s - s W) is written out element by element. As the Eigen expression
// `s += k.dt * (k.W * s - s * k.W)` it compiled to an out-of-line loop that stalled on its
// loads of W (which the caller has just stored), and the whole material stage ran twice as slow
// in a 2-thread process (serial or not: 0.41 s against 0.21 s over 20 steps of the glass scene
// at 1e5 particles), no faster on 2 threads than on 1. The same sums in the same order as that
// expression: the same bits.
inline void rotate_and_trial(Mat3& s, const StepKinematics& k, double G) {
  Mat3 rotated;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      double ws = 0.0, sw = 0.0;
      for (int c = 0; c < 3; ++c) {
        ws += k.W(a, c) * s(c, b);
        sw += s(a, c) * k.W(c, b);
      }
      rotated(a, b) = s(a, b) + k.dt * (ws - sw);
    }
  s = rotated;
  s += (2.0 * G * k.dt) * deviatoric_part(k.D);
  clean_deviator(s);
}

}  // namespace sphimpact::material

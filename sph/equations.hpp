// Small pure functions of the SPH equations, shared by the pair loops (geometry_solver.hpp).
// Each is a formula from the literature with its reference; none knows about particle arrays.
#pragma once

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "material/point_state.hpp"

namespace sphimpact::sph {

using Mat3 = material::Mat3;

// Symmetric 3x3 tensors are stored as 6 components (00, 11, 22, 01, 02, 12).
inline Mat3 tensor_from6(const double* t) {
  Mat3 m;
  m << t[0], t[3], t[4], t[3], t[1], t[5], t[4], t[5], t[2];
  return m;
}
inline void tensor_to6(const Mat3& m, double* t) {
  t[0] = m(0, 0);
  t[1] = m(1, 1);
  t[2] = m(2, 2);
  t[3] = m(0, 1);
  t[4] = m(0, 2);
  t[5] = m(1, 2);
}

// Monaghan artificial viscosity Pi_ij (Monaghan 1992, Ann. Rev. Astron. Astrophys. 30, 543),
// nonzero only for approaching pairs. vr = v_ij . x_ij; eta2 = 0.01 h^2 keeps it finite.
inline double monaghan_viscosity(double vr, double r2, double h, double c, double rho, double alpha,
                                 double beta) {
  if (vr >= 0.0) return 0.0;
  constexpr double kEtaSquared = 0.01;
  const double mu = h * vr / (r2 + kEtaSquared * h * h);
  return (-alpha * c * mu + beta * mu * mu) / rho;
}

// Balsara (1995) switch: ~1 in compression, ~0 in shear flow.
inline double balsara_factor(double div_v, double curl_v, double c, double h) {
  constexpr double kNoiseFloor = 1e-4;  // Balsara's 0.0001 c/h guard
  const double a = std::abs(div_v);
  return a / (a + std::abs(curl_v) + kNoiseFloor * c / h);
}

// A particle's factor on the artificial viscosity: Balsara's (or 1 without it), and 0 unless
// the particle is compressing (div v < 0) with the compression switch on.
inline double viscosity_factor(bool balsara, bool compression_switch, double div_v, double curl_v,
                               double c, double h) {
  if (compression_switch && !(div_v < 0.0)) return 0.0;
  return balsara ? balsara_factor(div_v, curl_v, c, h) : 1.0;
}

// Monaghan (2000) / Gray, Monaghan & Swift (2001) artificial stress against the tensile
// instability: in the principal frame R' = -epsilon sigma' / rho^2 for each tensile principal
// stress, 0 for compressive ones; rotated back to the lab frame.
inline Mat3 artificial_stress(const Mat3& sigma, double rho, double epsilon) {
  // Gershgorin: no eigenvalue exceeds max_k (sigma_kk + sum_l |sigma_kl|); if that bound is not
  // positive there is no tension and the eigen solve (a third of a force stage) is skipped.
  double bound = -1e300;
  for (int k = 0; k < 3; ++k)
    bound = std::max(
        bound, sigma(k, k) + std::abs(sigma(k, (k + 1) % 3)) + std::abs(sigma(k, (k + 2) % 3)));
  if (!(bound > 0.0)) return Mat3::Zero();
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(sigma);
  Eigen::Vector3d r = eig.eigenvalues();
  bool any = false;
  for (int k = 0; k < 3; ++k) {
    r[k] = r[k] > 0.0 ? -epsilon * r[k] / (rho * rho) : 0.0;
    any = any || r[k] != 0.0;
  }
  if (!any) return Mat3::Zero();
  return eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
}

// The in-plane (2x2) block of artificial_stress() when the plane is decoupled from the third
// direction (sigma_02 = sigma_12 = 0, as in every plane or RZ state: the third direction is then
// principal and adds nothing in the plane). The plane block's eigen-decomposition in closed form,
// without eigenvectors: both principal stresses tensile, R = -epsilon sigma / rho^2; one, the
// spectral projector P_1 = (sigma - s_2 I) / (s_1 - s_2) written with t = (s_xx - s_yy) / 2 and
// rad = hypot(t, s_xy) = (s_1 - s_2) / 2, its cancelling diagonal term as s_xy^2 / (rad + |t|).
// Eigen's 3x3 solver per tensile row was ~7% of the glass RZ force stage.
inline Eigen::Matrix2d planar_artificial_stress(const Mat3& sigma, double rho, double epsilon) {
  const double a = sigma(0, 0), d = sigma(1, 1), b = sigma(0, 1);
  const double t = 0.5 * (a - d), rad = std::hypot(t, b), mean = 0.5 * (a + d);
  const double s1 = mean + rad, s2 = mean - rad;  // s1 >= s2
  const double scale = -epsilon / (rho * rho);
  if (!(s1 > 0.0)) return Eigen::Matrix2d::Zero();
  if (s2 > 0.0) return scale * sigma.topLeftCorner<2, 2>();
  // s1 > 0 >= s2, so rad > 0. Diagonal of P_1: (rad + t) / (2 rad) and (rad - t) / (2 rad).
  const double big = rad + std::abs(t), small = b * b / big;
  const double p_xx = (t >= 0.0 ? big : small) / (2.0 * rad);
  const double p_yy = (t >= 0.0 ? small : big) / (2.0 * rad);
  const double p_xy = b / (2.0 * rad);
  Eigen::Matrix2d out;
  out << p_xx, p_xy, p_xy, p_yy;
  return (scale * s1) * out;
}

// The exponent n as a whole number if it is one in [1, kMaxWholeExponent], else 0: the
// artificial-stress weight f^n is then repeated multiplication (std::pow was a quarter of the
// run time of the glass scene at n = 4).
constexpr int kMaxWholeExponent = 16;
inline int whole_exponent(double n) {
  return n >= 1.0 && n <= kMaxWholeExponent && n == std::floor(n) ? int(n) : 0;
}
// x^n by squaring for n >= 1 (whole_exponent), std::pow(x, real_n) when n == 0.
inline double power(double x, int n, double real_n) {
  if (n == 0) return std::pow(x, real_n);
  double result = 1.0, base = x;
  for (; n > 0; n >>= 1) {
    if (n & 1) result *= base;
    base *= base;
  }
  return result;
}

// The artificial-stress weight f = (W(r) / W(dp))^n of a pair (shape_ratio = W(r) / W(dp)),
// capped so that epsilon f <= 1: the artificial stress of a pair never exceeds the pair's own
// tensile stress term. Why: R = -epsilon sigma / rho^2 follows the stress, so a perturbation
// that raises the tension of a pair changes its force by (1 - epsilon f) times the change of
// the stress term; where epsilon f > 1 (uncapped: pairs closer than 0.83 dx at Wendland C2,
// h/dx 1.3, epsilon 0.3, n 4; f reaches 57 at r = 0) that response is reversed, more tension
// pushes harder, and the lattice is unstable wherever such pairs are in tension. A regular
// lattice has none (f <= 1 at r >= dx); a 20% disordered one has pairs at 0.6 dx (f = 12):
// there the uncapped term grew |v| to 57x an elastic pulse in 121 steps, at any time step
// (cfl 0.3 and 0.1 alike), and capped it stays at 1.3x (tests/stress/test_long_runs.cpp).
// The bar in tension keeps its pairs at 0.97 dx either way: the repulsion that stops clumping
// comes from pairs near dx, where f is below the cap.
// max_weight: the cap 1 / epsilon, taken once per loop (the division per pair was not hoisted:
// the loop's stores may alias epsilon).
inline double artificial_stress_weight(double shape_ratio, int n_whole, double n,
                                       double max_weight) {
  return std::min(power(shape_ratio, n_whole, n), max_weight);
}

}  // namespace sphimpact::sph

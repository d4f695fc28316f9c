// Tensor helpers of the strength laws (material/deviator.hpp): the Jaumann rotation against
// its definition and against the exact rotation of a stress in a steady spin.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "material/deviator.hpp"

using sphimpact::material::Mat3;

namespace {

// Entries uniform in [-1, 1].
Mat3 random_matrix(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat3 a;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      a(i, j) = u(rng);
  return a;
}
Mat3 random_symmetric(std::mt19937_64& rng) {
  const Mat3 a = random_matrix(rng);
  return 0.5 * (a + a.transpose());
}
Mat3 random_antisymmetric(std::mt19937_64& rng) {
  const Mat3 a = random_matrix(rng);
  return 0.5 * (a - a.transpose());
}

}  // namespace

TEST_CASE("Jaumann rotation: s + dt (W s - s W)", "[material][deviator]") {
  // Against the definition written out (products of the random tensors, evaluated in Eigen
  // with another association); tolerance: a few roundings of the increment
  // (1e-14 of |s| |W| dt) and of the sum s + increment (4 ulp of |s|).
  std::mt19937_64 rng(7);
  for (int k = 0; k < 1000; ++k) {
    const Mat3 s0 = 1e8 * random_symmetric(rng), W = 1e5 * random_antisymmetric(rng);
    const double dt = 1e-7;
    Mat3 s = s0;
    sphimpact::material::jaumann_rotate(s, W, dt);
    const Mat3 ws = W * s0, sw = s0 * W;
    const Mat3 expected = s0 + dt * (ws - sw);
    const double tolerance = 1e-14 * 1e8 * 1e5 * dt + 4.0 * 2.2e-16 * 1e8;
    CHECK((s - expected).cwiseAbs().maxCoeff() <= tolerance);
  }
}

TEST_CASE("Jaumann rotation: a steady spin turns the stress rigidly", "[material][deviator]") {
  // Spin w about z: the exact stress is R(w t) s0 R(w t)^T. Forward steps of the rotation err
  // by ~(w t)^2 / (2 N) of |s| after N steps; w t = 0.1 in 1000 steps: 5e-6, tolerance 2e-5.
  std::mt19937_64 rng(11);
  const Mat3 s0 = random_symmetric(rng);
  const double w = 1e4, t = 1e-5;
  const int n = 1000;
  Mat3 W = Mat3::Zero();
  W(0, 1) = -w, W(1, 0) = w;  // dx/dt = W x turns x anticlockwise about z
  Mat3 s = s0;
  for (int k = 0; k < n; ++k)
    sphimpact::material::jaumann_rotate(s, W, t / n);
  const double angle = w * t;
  Mat3 R = Mat3::Identity();
  R(0, 0) = R(1, 1) = std::cos(angle);
  R(0, 1) = -std::sin(angle), R(1, 0) = std::sin(angle);
  const Mat3 exact = R * s0 * R.transpose();
  CHECK((s - exact).norm() <= 2e-5 * s0.norm());
  // Not the identity: the rotation moved the stress by far more than the tolerance.
  CHECK((s0 - exact).norm() > 100 * 2e-5 * s0.norm());
}

TEST_CASE("Rotation and elastic trial: the deviator and the effective stress returned",
          "[material][deviator]") {
  // Against the contract written out: s' = dev(s + dt (W s - s W) + 2 G dt D'), evaluated with
  // Eigen's products. Tolerances: a few roundings of |s| ~ 1e8 Pa (1e-14 relative) for s', its
  // trace and the returned effective stress; s' exactly symmetric.
  std::mt19937_64 rng(13);
  for (int k = 0; k < 1000; ++k) {
    const Mat3 a = 1e8 * random_symmetric(rng);
    const Mat3 s0 = sphimpact::material::deviatoric_part(a);
    sphimpact::material::StepKinematics kin;
    kin.D = 1e4 * random_symmetric(rng);
    kin.W = 1e4 * random_antisymmetric(rng);
    kin.dt = 1e-7;
    const double G = 3e10;
    Mat3 s = s0;
    const double sigma = sphimpact::material::rotate_and_trial(s, kin, G);
    const Mat3 expected = sphimpact::material::deviatoric_part(
        s0 + kin.dt * (kin.W * s0 - s0 * kin.W) +
        2.0 * G * kin.dt * sphimpact::material::deviatoric_part(kin.D));
    const double scale = expected.norm();
    CHECK((s - expected).cwiseAbs().maxCoeff() <= 1e-14 * scale);
    CHECK((s - s.transpose()).cwiseAbs().maxCoeff() == 0.0);
    CHECK(std::abs(s.trace()) <= 1e-14 * scale);
    CHECK(std::abs(sigma - sphimpact::material::effective_stress(s)) <= 1e-14 * sigma);
  }
}

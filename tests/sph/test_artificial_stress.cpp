// The artificial stress of a row (sph/equations.hpp): the closed form for plane states
// (planar_artificial_stress) against the 3x3 eigen-decomposition (artificial_stress), and both
// against exact answers: pure compression gives nothing, equal tension in the plane gives
// -epsilon sigma / rho^2, uniaxial tension along a rotated axis gives that axis's projector.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "sph/equations.hpp"

using namespace sphimpact;
using material::Mat3;

namespace {

constexpr double kRho = 2500.0, kEpsilon = 0.3;

// A plane state: the plane block [[a, b], [b, d]] and a third principal stress e.
Mat3 plane_state(double a, double b, double d, double e) {
  Mat3 s;
  s << a, b, 0.0, b, d, 0.0, 0.0, 0.0, e;
  return s;
}

// The reference: the definition evaluated with Eigen's iterative (QR) eigen-solver of the 3x3
// tensor, accurate to round-off also near equal eigenvalues, where the direct (closed-form)
// solver artificial_stress() uses loses digits (1e-10 relative near isotropic tension).
Eigen::Matrix2d reference(const Mat3& s) {
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(s);
  Eigen::Vector3d r = eig.eigenvalues();
  for (int k = 0; k < 3; ++k)
    r[k] = r[k] > 0.0 ? -kEpsilon * r[k] / (kRho * kRho) : 0.0;
  const Mat3 full = eig.eigenvectors() * r.asDiagonal() * eig.eigenvectors().transpose();
  return full.topLeftCorner<2, 2>();
}

}  // namespace

TEST_CASE("planar artificial stress: exact cases", "[artificial_stress]") {
  const double scale = -kEpsilon / (kRho * kRho);
  SECTION("compression in the plane (any third stress): zero") {
    for (const double e : {-1e9, 0.0, 1e9}) {
      const Mat3 s = plane_state(-3e8, 1e8, -2e8, e);
      CHECK(sph::planar_artificial_stress(s, kRho, kEpsilon).isZero(0.0));
    }
  }
  SECTION("both principal stresses tensile: -epsilon sigma / rho^2, exactly") {
    const Mat3 s = plane_state(3e8, 1e8, 2e8, -5e8);
    const Eigen::Matrix2d expected = scale * s.topLeftCorner<2, 2>();
    CHECK(sph::planar_artificial_stress(s, kRho, kEpsilon) == expected);
  }
  SECTION("uniaxial tension T along (cos phi, sin phi): scale T n n^T") {
    const double tension = 4e8;
    for (const double phi : {0.0, 0.3, 1.2, M_PI / 2, 2.5, -0.7}) {
      const Eigen::Vector2d n(std::cos(phi), std::sin(phi));
      const Eigen::Matrix2d plane = tension * n * n.transpose();
      const Mat3 s = plane_state(plane(0, 0), plane(0, 1), plane(1, 1), 0.0);
      const Eigen::Matrix2d expected = (scale * tension) * n * n.transpose();
      const Eigen::Matrix2d got = sph::planar_artificial_stress(s, kRho, kEpsilon);
      // Tolerance: 1e-14 of the largest entry, a few roundings of the projector's terms.
      CHECK((got - expected).cwiseAbs().maxCoeff() <= 1e-14 * std::abs(scale * tension));
    }
  }
}

TEST_CASE("planar artificial stress equals the 3x3 eigen-decomposition's plane block",
          "[artificial_stress]") {
  // Random plane states, also nearly isotropic, nearly uniaxial and with the smaller principal
  // stress just below zero. Tolerance, chosen before the run: 1e-13 of |scale| times the plane
  // block's norm (its largest principal stress in magnitude), some tens of roundings: a small
  // tensile principal stress next to a large compressive one is known only to round-off of
  // the larger.
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double scale = kEpsilon / (kRho * kRho);
  int tensile = 0, mixed = 0;
  for (int k = 0; k < 20000; ++k) {
    double a = 1e8 * u(rng), b = 1e8 * u(rng), d = 1e8 * u(rng);
    const int kind = k % 4;
    if (kind == 1) b *= 1e-7, d = a * (1.0 + 1e-9 * u(rng));  // nearly isotropic
    if (kind == 2) b *= 1e-9;                                 // nearly principal axes
    if (kind == 3) {  // the smaller principal stress within 1e-9 of zero
      const double s1 = 1e8 * std::abs(u(rng)), s2 = 1e-1 * u(rng), phi = 3.0 * u(rng);
      const double c = std::cos(phi), sn = std::sin(phi);
      a = s1 * c * c + s2 * sn * sn, d = s1 * sn * sn + s2 * c * c, b = (s1 - s2) * c * sn;
    }
    const Mat3 s = plane_state(a, b, d, 1e8 * u(rng));
    const Eigen::Matrix2d got = sph::planar_artificial_stress(s, kRho, kEpsilon);
    const Eigen::Matrix2d ref = reference(s);
    const double hi = 0.5 * (a + d) + std::hypot(0.5 * (a - d), b);
    const double lo = 0.5 * (a + d) - std::hypot(0.5 * (a - d), b);
    const double norm = std::max(std::abs(hi), std::abs(lo));
    INFO("a " << a << " b " << b << " d " << d);
    REQUIRE((got - ref).cwiseAbs().maxCoeff() <= 1e-13 * scale * norm);
    tensile += lo > 0.0;
    mixed += hi > 0.0 && lo <= 0.0;
  }
  // Both branches were exercised many times.
  CHECK(tensile > 1000);
  CHECK(mixed > 1000);
}

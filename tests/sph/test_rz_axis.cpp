// The RZ axis: a body at rest with a pressure that varies linearly along the axis,
// p = p0 + g z, has the exact acceleration a = -grad p / rho = (0, -g / rho) everywhere inside,
// also on the rows next to the axis whose kernels reach across it (ghosts at r < 0).
// Observed as v / dt after one tiny step from rest (the half-step motion changes nothing).
//
// Criteria fixed before the run, from the lattice sums of the Wendland C2 kernel at
// h = 1.3 dx (the uncorrected SPH gradient of a linear field on this lattice is 0.974 of the
// exact one, everywhere):
//  - radial: |a_r| <= 0.1 p0 / (rho dx) on every interior row. The 2.6% lattice deficit
//    against the exact hoop term leaves 0.026 p / (rho r) = 0.052 p0 / (rho dx) on the row
//    r = dx/2. Ghosts whose planar stress has |r| (the error this test was written for) leave
//    0.54 p / (rho r) = 1.07 p0 / (rho dx) there.
//  - axial: |a_z / (-g / rho) - 1| <= 0.05 (the lattice: 2.6%; |r| ghosts: +46% on the axis
//    row, whose neighbours across the axis then weigh |r| instead of r; the pair-midpoint ring
//    weight of the axial row, sph/geometry.hpp pair_stress: -1.5% on the axis row).
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>

#include "material/linear_elastic.hpp"
#include "sph/fields.hpp"
#include "sph/geometry.hpp"
#include "sph/solver.hpp"
#include "tests/support/sph_fixtures.hpp"

using namespace sphimpact;

TEST_CASE("RZ axis rows see the exact force of a linear pressure field", "[rz-axis]") {
  constexpr double kDx = 1e-3, kRho0 = 2700.0, kK = 70e9, kG = 26e9;
  constexpr double kR = 12 * kDx, kHalfZ = 12 * kDx;
  constexpr double kP0 = 1e9, kGradient = 0.1 * kP0 / (2 * kHalfZ);  // p varies 10% over z
  const sph::Geometry g = sph::Geometry::kAxisymmetric2D;
  auto p = testing::make_block(g, {0.0, -kHalfZ, 0.0}, {kR, kHalfZ, 0.0}, kDx, kRho0, 1.3, 0, 0);
  auto& x = p.real("position");
  auto& rho = p.real("rho");
  auto& m = p.real("mass");
  auto& pressure = p.add_real(sph::fields::p());
  for (std::size_t i = 0; i < p.size(); ++i) {
    pressure[i] = kP0 + kGradient * x[2 * i + 1];
    const double r = std::exp(pressure[i] / kK) * kRho0;  // p = K ln(rho / rho0)
    m[i] *= r / rho[i];
    rho[i] = r;
  }

  sph::SolverSetup s;
  s.geometry = g;
  material::LinearElastic law;
  law.rho0 = kRho0;
  law.K = kK;
  law.G = kG;
  s.materials.push_back({"elastic", law});
  sph::Solver solver(s, p);
  const double dt = 1e-12;
  solver.step_forced(dt);
  REQUIRE(solver.clock().last_dt == dt);

  const auto& out = solver.particles();
  const auto& xo = out.real("position");
  const auto& vo = out.real("velocity");
  const auto& rhoo = out.real("rho");
  const double reach = 2.0 * 1.3 * kDx;  // kernel support: rows farther in see no surface
  double worst_radial = 0.0, worst_axial = 0.0, axis_radial = 0.0, axis_axial = 0.0;
  for (std::size_t i = 0; i < out.owned(); ++i) {
    const double r = xo[2 * i], z = xo[2 * i + 1];
    if (r + reach >= kR || std::abs(z) + reach >= kHalfZ) continue;
    const double radial = std::abs(vo[2 * i] / dt) / (kP0 / (rhoo[i] * kDx));
    const double axial = std::abs(vo[2 * i + 1] / dt / (-kGradient / rhoo[i]) - 1.0);
    worst_radial = std::max(worst_radial, radial);
    worst_axial = std::max(worst_axial, axial);
    if (r < kDx)
      axis_radial = std::max(axis_radial, radial), axis_axial = std::max(axis_axial, axial);
  }
  WARN("worst |a_r| / (p0 / (rho dx)) " << worst_radial << " (axis row " << axis_radial
                                        << "), worst axial relative error " << worst_axial
                                        << " (axis row " << axis_axial << ")");
  CHECK(worst_radial <= 0.1);
  CHECK(worst_axial <= 0.05);
}

// Axial momentum in RZ without walls, in a collision that is not mirror-symmetric in z: a
// short cylinder (8 x 6 cells) at 50 m/s strikes a longer, wider one at rest (10 x 14 cells),
// both on the axis. Only the axis ghosts act from outside the bodies, so sum m v_z must stay at
// its start value to round-off; the colliding blocks of test_conservation.cpp are symmetric in
// z, and there the axis ghosts' axial forces cancel whatever their form.
// Tolerance fixed before the run: 1e-12 of m_A v, i.e. some 10^4 ulps of the sum over ~200
// particles and ~100 steps (round-off gives 1e-14 and less; an axis treatment whose mirror
// pairs' axial forces add instead of cancel gives an O(discretisation error) drift, 1e-4 of
// m_A v and more).
TEST_CASE("RZ axial momentum to round-off in a collision not symmetric in z", "[rz-axis]") {
  // Both momentum forms: the plain pair term and the corrected (Bonet-Lok) one.
  const bool corrected = GENERATE(false, true);
  constexpr double kDx = 1e-3, kRho0 = 2700.0, kSpeed = 50.0, kEnd = 2e-6;
  const sph::Geometry g = sph::Geometry::kAxisymmetric2D;
  auto striker =
      testing::make_block(g, {0.0, 0.0, 0.0}, {8 * kDx, 6 * kDx, 0.0}, kDx, kRho0, 1.3, 0, 0);
  auto target =
      testing::make_block(g, {0.0, 6 * kDx, 0.0}, {10 * kDx, 20 * kDx, 0.0}, kDx, kRho0, 1.3, 0, 1);
  auto& v = striker.real("velocity");
  for (std::size_t i = 0; i < striker.size(); ++i)
    v[2 * i + 1] = kSpeed;
  sph::SolverSetup s;
  s.geometry = g;
  s.numerics.corrected_momentum = corrected;
  material::LinearElastic law;
  law.rho0 = kRho0;
  law.K = 70e9;
  law.G = 26e9;
  s.materials.push_back({"elastic", law});
  sph::Solver solver(s, testing::concatenate(striker, target));
  const auto t0 = solver.totals();
  const double scale = t0.momentum[1];  // m_A v: the target is at rest
  while (solver.time() < kEnd)
    solver.step(kEnd - solver.time());
  const auto t1 = solver.totals();
  // How much momentum the target took: the bodies really collided.
  const auto& out = solver.particles();
  const auto& body = out.integer("body");
  const auto& vo = out.real("velocity");
  const auto& m = out.real("mass");
  double target_momentum = 0.0;
  for (std::size_t i = 0; i < out.owned(); ++i)
    if (body[i] == 1) target_momentum += m[i] * vo[2 * i + 1];
  const double drift = (t1.momentum[1] - t0.momentum[1]) / scale;
  WARN("corrected momentum " << corrected << ": axial momentum drift " << drift << " of m_A v over "
                             << solver.steps() << " steps; target took "
                             << target_momentum / scale);
  CHECK(std::abs(drift) < 1e-12);
  CHECK(target_momentum / scale > 0.2);
}

// The RZ force loop takes the own weights only (pair_stress_off_axis) for rows beyond
// off_axis_radius: that must be the general pair stress bit for bit, also for rows right at the
// radius and neighbours anywhere in their support, with any smoothing lengths up to h_max.
TEST_CASE("RZ pair stress off the axis is the general pair stress bit for bit", "[rz-axis]") {
  using G = sph::Axisymmetric;
  constexpr double kHMax = 1.3e-3;
  std::mt19937_64 rng(20261220);
  std::uniform_real_distribution<double> unit(0.0, 1.0), sym(-1.0, 1.0);
  const double r0 = G::off_axis_radius(kHMax);  // every other row right at the radius
  for (int n = 0; n < 20000; ++n) {
    const double hi = kHMax * (0.5 + 0.5 * unit(rng)), hj = kHMax * (0.5 + 0.5 * unit(rng));
    const double hij = 0.5 * (hi + hj), reach = sph::kKernelSupport * hij;
    const G::Vec xi(r0 * (1.0 + 0.01 * unit(rng) * (n % 2)), sym(rng));
    const double angle = 2.0 * std::numbers::pi * unit(rng), dist = reach * unit(rng);
    const G::Vec xj = xi + dist * G::Vec(std::cos(angle), std::sin(angle));
    G::Mat si, sj;
    si << sym(rng), sym(rng), 0.0, sym(rng);
    sj << sym(rng), sym(rng), 0.0, sym(rng);
    si(1, 0) = si(0, 1);
    sj(1, 0) = sj(0, 1);
    const G::Vec grad = (xi - xj) * sym(rng);
    const double scale = unit(rng);
    const auto general = G::pair_stress(scale, 1e9 * si, 1e9 * sj, grad, xi, xj, reach);
    const auto off = G::pair_stress_off_axis(scale, 1e9 * si, 1e9 * sj, grad, xi, xj);
    for (int d = 0; d < 2; ++d) {
      REQUIRE(off.own[d] == general.own[d]);
      REQUIRE(off.force[d] == general.force[d]);
    }
  }
}

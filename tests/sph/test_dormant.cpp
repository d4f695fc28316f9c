// Dormant particles (Numerics::dormant_particles, sph/geometry_solver.cpp find_dormant), with the
// midpoint and the leapfrog integrators: a
// particle at rest, unstressed, among unstressed neighbours at rest is skipped (no sums,
// forces or material law). Oracle: the same run with dormancy off, which computes everything.
// Quiet means below 1e-20 of the particle's own scales (kQuietFraction), not exact zero, so the
// skipped particles' tiny values freeze instead of evolving; the runs are then equal to
// round-off, not bitwise.
// Tolerance, fixed before the run: every field within 1e-12 of its largest magnitude after
// 20 steps. The frozen values enter at 1e-20 of the scales; what remains is round-off growth
// (the glass scene at 2 us: 6e-15). A particle wrongly skipped next to the wave misses O(1)
// of its motion and fails by many orders of magnitude.
#include <catch2/catch.hpp>
#include <cmath>

#include "material/library.hpp"
#include "sph/solver_core.hpp"
#include "tests/support/sph_fixtures.hpp"

namespace {

using namespace sphimpact;

constexpr double kDx = 0.5e-3;     // m
constexpr double kImpact = 300.0;  // m/s, copper onto glass
constexpr int kSteps = 20;         // the disturbance front is then near the far side of the block
constexpr double kRelativeTolerance = 1e-12;

sph::SolverSetup glass_setup(bool dormant, sph::Integrator integrator) {
  const material::MaterialLibrary lib;
  sph::SolverSetup s;
  s.geometry = sph::Geometry::kAxisymmetric2D;
  s.materials = {lib.get("glass-seed"), lib.get("copper")};
  s.numerics.dormant_particles = dormant;
  s.numerics.integrator = integrator;
  return s;
}

// A copper disc (radius 3 mm, 2 mm thick) touching a glass block (16 x 16 mm) at y = 0; with
// 1072 particles the threaded loops (kMinParallelParticles) run too.
sph::Particles impact_particles() {
  const auto g = sph::Geometry::kAxisymmetric2D;
  const auto lib = material::MaterialLibrary();
  auto glass = testing::make_block(g, {0, -0.016, 0}, {0.016, 0, 0}, kDx,
                                   lib.get("glass-seed").reference_density(), 1.3, 0, 0);
  auto rod = testing::make_block(g, {0, 0, 0}, {0.003, 0.002, 0}, kDx,
                                 lib.get("copper").reference_density(), 1.3, 1, 1);
  auto& v = rod.real("velocity");
  for (std::size_t i = 0; i < rod.size(); ++i)
    v[i * 2 + 1] = -kImpact;
  return testing::concatenate(glass, rod);
}

void check_dormant_matches_full(sph::Integrator integrator) {
  const auto initial = impact_particles();
  auto on = sph::make_solver_core(glass_setup(true, integrator), initial, nullptr);
  auto off = sph::make_solver_core(glass_setup(false, integrator), initial, nullptr);
  std::vector<std::size_t> dormant;
  for (int k = 0; k < kSteps; ++k) {
    on->step(1e30);
    off->step(1e30);
    dormant.push_back(on->dormant_particles());
    REQUIRE(off->dormant_particles() == 0);
  }
  const std::size_t n = initial.size();
  std::string history;
  for (std::size_t d : dormant)
    history.append(" ").append(std::to_string(d));  // not " " + ...: GCC 12 -Wrestrict bug
  WARN("dormant particles per step:" << history);
  INFO("dormant after step 1: " << dormant.front() << ", after step " << kSteps << ": "
                                << dormant.back() << " of " << n);
  // Early on most of the glass is untouched; the count falls as the wave spreads.
  CHECK(dormant.front() > n / 2);
  CHECK(dormant.back() < dormant.front());
  CHECK(dormant.back() > 0);

  const auto& a = on->particles();
  const auto& b = off->particles();
  REQUIRE(a.owned() == b.owned());
  for (const auto& f : b.real_fields()) {
    const auto& x = a.real(f.desc.name);
    const std::size_t m = b.owned() * f.components();
    double largest = 0.0, diff = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      largest = std::max(largest, std::abs(f.data[i]));
      diff = std::max(diff, std::abs(f.data[i] - x[i]));
    }
    INFO("field " << f.desc.name << ": largest difference " << diff << " of " << largest);
    CHECK(diff <= kRelativeTolerance * largest);
  }
  CHECK(std::abs(on->clock().time - off->clock().time) <= kRelativeTolerance * off->clock().time);
}

}  // namespace

TEST_CASE("dormant particles: the result of computing everything, to round-off", "[dormant]") {
  check_dormant_matches_full(sph::Integrator::kMidpoint);
}

// The leapfrog tests dormancy twice an evaluation: before the sums, and again before the forces,
// after the material update has stressed the rows next to the stirred ones (wake_for_forces).
// Without the second test this run fails by orders of magnitude.
TEST_CASE("dormant particles with the leapfrog: the result of computing everything",
          "[dormant][leapfrog]") {
  check_dormant_matches_full(sph::Integrator::kLeapfrog);
}

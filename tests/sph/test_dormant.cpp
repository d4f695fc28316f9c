// Dormant particles (Numerics::dormant_particles, sph/geometry_solver.cpp find_dormant), with the
// midpoint and the leapfrog integrators: a
// particle at rest, unstressed, among unstressed neighbours at rest is skipped (no sums,
// forces or material law). Oracle: the same run with dormancy off, which computes everything.
// Quiet means below 1e-20 of the particle's own scales (kQuietFraction), not exact zero, so the
// skipped particles' tiny values freeze instead of evolving; the runs are then equal to
// round-off, not bitwise.
// Tolerance, fixed before the run: every field within 1e-12 of its largest magnitude after
// 20 steps. The frozen values enter at 1e-20 of the scales; what remains is round-off growth
// (the glass scene at 0.75 us: 3.4e-16; kQuietFraction says why later times compare less
// closely). A particle wrongly skipped next to the wave misses O(1) of its motion and fails
// by many orders of magnitude.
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

sph::Particles copper_rod(double length) {
  const auto lib = material::MaterialLibrary();
  auto rod = testing::make_block(sph::Geometry::kAxisymmetric2D, {0, 0, 0}, {0.003, length, 0}, kDx,
                                 lib.get("copper").reference_density(), 1.3, 1, 1);
  auto& v = rod.real("velocity");
  for (std::size_t i = 0; i < rod.size(); ++i)
    v[i * 2 + 1] = -kImpact;
  return rod;
}

// A copper rod (radius 3 mm, 2 mm long by default: a disc) touching a glass block (16 x 16 mm)
// at y = 0; with 1072 particles the threaded loops (kMinParallelParticles) run too.
constexpr std::size_t kGlassParticles = 32 * 32;
sph::Particles impact_particles(double rod_length = 0.002) {
  const auto g = sph::Geometry::kAxisymmetric2D;
  const auto lib = material::MaterialLibrary();
  auto glass = testing::make_block(g, {0, -0.016, 0}, {0.016, 0, 0}, kDx,
                                   lib.get("glass-seed").reference_density(), 1.3, 0, 0);
  REQUIRE(glass.size() == kGlassParticles);
  return testing::concatenate(glass, copper_rod(rod_length));
}

// Every field of the dormant run `on` within kRelativeTolerance of its largest magnitude in the
// full run `off`.
void check_fields_match(const sph::SolverCore& on, const sph::SolverCore& off) {
  const auto& a = on.particles();
  const auto& b = off.particles();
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
  CHECK(std::abs(on.clock().time - off.clock().time) <= kRelativeTolerance * off.clock().time);
}

void check_dormant_matches_full(sph::Integrator integrator, double rod_length = 0.002) {
  const auto initial = impact_particles(rod_length);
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
  // The leapfrog skips the rod's rows in rigid motion too (the rows its wave has not reached):
  // more rows are dormant than the glass has.
  if (integrator == sph::Integrator::kLeapfrog && rod_length > 0.004)
    CHECK(dormant.front() > kGlassParticles);

  check_fields_match(*on, *off);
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

// A 10 mm rod: its far rows fly on in rigid motion while the impact's wave climbs it (quiet_row's
// kMoving class), skipped and drifted by the leapfrog.
TEST_CASE("dormant particles in rigid motion: an impact with a long rod, as computing everything",
          "[dormant][leapfrog]") {
  check_dormant_matches_full(sph::Integrator::kLeapfrog, 0.010);
}

// A rod in free flight: every row is dormant in rigid motion after the first evaluation, and the
// run equals the full computation bit for bit (uniform velocity and zero stress give exactly
// zero rates, and the drift is the same x + dt v), which itself is the exact translation x0 + v t
// to round-off (1e-12 of the rod's extent over 20 steps, chosen before the run).
TEST_CASE("dormant particles in rigid motion: a rod in free flight translates as computed",
          "[dormant][leapfrog]") {
  const auto initial = copper_rod(0.006);
  auto on = sph::make_solver_core(glass_setup(true, sph::Integrator::kLeapfrog), initial, nullptr);
  auto off =
      sph::make_solver_core(glass_setup(false, sph::Integrator::kLeapfrog), initial, nullptr);
  for (int k = 0; k < kSteps; ++k) {
    on->step(1e30);
    off->step(1e30);
    REQUIRE(on->dormant_particles() == initial.size());
  }
  const auto& x_on = on->particles().real("position");
  const auto& x_off = off->particles().real("position");
  const auto& v_on = on->particles().real("velocity");
  const auto& v_off = off->particles().real("velocity");
  const auto& x0 = initial.real("position");
  const double t = off->clock().time;
  REQUIRE(on->clock().time == t);
  double worst = 0.0;
  for (std::size_t i = 0; i < initial.size() * 2; ++i) {
    REQUIRE(x_on[i] == x_off[i]);
    REQUIRE(v_on[i] == v_off[i]);
    const double exact = x0[i] + (i % 2 == 1 ? -kImpact * t : 0.0);
    worst = std::max(worst, std::abs(x_off[i] - exact));
  }
  INFO("largest distance from x0 + v t: " << worst << " m after " << t << " s");
  CHECK(worst <= 1e-12 * 0.006);
}

// The scatter skips a stirred row whose last scan found only stirred neighbours (most rows inside
// the wave) until a neighbour comes nearer rest. Here the caller puts one glass row deep inside
// the stirred zone back to exact rest: its neighbours, all stirred and skipped by then, must wake
// it, or it keeps zero rates where the full run accelerates it (to -44 m/s in the two steps,
// 1e11 times the tolerance on the velocity).
TEST_CASE("dormant particles: a row put back to rest inside the wave is woken by its neighbours",
          "[dormant][leapfrog]") {
  const auto integrator = GENERATE(sph::Integrator::kLeapfrog, sph::Integrator::kMidpoint);
  const auto initial = impact_particles();
  auto on = sph::make_solver_core(glass_setup(true, integrator), initial, nullptr);
  auto off = sph::make_solver_core(glass_setup(false, integrator), initial, nullptr);
  // After 5 steps the stirred rows are still fewer than the candidates, so the tests take the
  // scatter (find_dormant), which the flags speed up; later the gather would cover the row.
  constexpr int kStirringSteps = 5;
  for (int k = 0; k < kStirringSteps; ++k) {
    on->step(1e30);
    off->step(1e30);
  }
  // The glass row nearest (r, y) = (3, -1) mm, below the rod's edge: inside the stirred zone and
  // beyond the reach of the axis ghosts, which the at-rest candidates read themselves.
  const auto& x = initial.real("position");
  std::size_t quiet = 0;
  const auto distance2 = [&](std::size_t i) {
    return std::pow(x[2 * i] - 0.003, 2) + std::pow(x[2 * i + 1] + 0.001, 2);
  };
  for (std::size_t i = 1; i < kGlassParticles; ++i)
    if (distance2(i) < distance2(quiet)) quiet = i;
  for (auto* core : {on.get(), off.get()}) {
    auto& p = core->mutable_particles();
    for (const char* name : {"velocity", "p", "s", "damage_rate"}) {
      if (!p.has(name)) continue;
      auto& field = p.real(name);
      const std::size_t nc = field.size() / p.size();
      std::fill_n(field.begin() + std::ptrdiff_t(quiet * nc), nc, 0.0);
    }
  }
  const std::size_t dormant_before = on->dormant_particles();
  for (int k = 0; k < 2; ++k) {
    on->step(1e30);
    off->step(1e30);
  }
  INFO("row " << quiet << " put to rest; dormant before " << dormant_before << ", after "
              << on->dormant_particles());
  CHECK(off->particles().real("velocity")[2 * quiet + 1] != 0.0);
  check_fields_match(*on, *off);
}

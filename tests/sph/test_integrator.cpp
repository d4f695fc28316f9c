// numerics.integrator = "lagged-midpoint" (one rate evaluation per step, geometry_solver.hpp)
// against the midpoint scheme (two), on a standing wave in a free elastic bar (1D, 100
// particles, 1 m/s: linear). The same spatial discretisation at dt / 16 (midpoint) is the
// reference, so the error measured is the time integrator's alone:
//  - second order: halving dt cuts the error by at least 3 (4 expected), both schemes;
//  - the lagged scheme's error at the CFL step is within 4 times the midpoint's (its error
//    constant is larger: the predictor lags by one step; bound chosen before the run);
//  - the first step of a run, with nothing to lag, is the midpoint's step, bit for bit.
// Conservation and restart of the lagged scheme: test_conservation.cpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <utility>

#include "sph/solver.hpp"
#include "tests/support/sph_fixtures.hpp"

using namespace sphimpact;

namespace {

constexpr double kRho = 2700.0, kK = 70e9, kG = 26e9, kDx = 1e-3, kLength = 0.1, kV = 1.0;

sph::Particles standing_wave() {
  auto p =
      testing::make_block(sph::Geometry::kLine1D, {0, 0, 0}, {kLength, 0, 0}, kDx, kRho, 1.3, 0, 0);
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < p.size(); ++i)
    p.real("velocity")[i] = kV * std::cos(pi * p.real("position")[i] / kLength);
  return p;
}

sph::SolverSetup bar_setup(sph::Integrator integrator) {
  sph::SolverSetup s = testing::elastic_line_setup(kRho, kK, kG);
  s.numerics.integrator = integrator;
  return s;
}

// The velocity field after `steps` steps of exactly dt (below every vote).
std::vector<double> velocity_after(sph::Integrator integrator, double dt, int steps) {
  sph::Solver solver(bar_setup(integrator), standing_wave());
  for (int k = 0; k < steps; ++k) {
    const sph::StepReport r = solver.step(dt);
    REQUIRE(r.dt == dt);
  }
  const auto& v = std::as_const(solver).particles().real("velocity");
  return {v.begin(), v.begin() + std::ptrdiff_t(std::as_const(solver).particles().owned())};
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    e = std::max(e, std::abs(a[i] - b[i]));
  return e / kV;
}

}  // namespace

TEST_CASE("lagged-midpoint integrator: second order in time on a standing wave", "[integrator]") {
  const double c = std::sqrt((kK + 4.0 * kG / 3.0) / kRho);
  const double dt_cfl = 0.95 * 0.3 * 1.3 * kDx / c;  // just below the CFL vote 0.3 h / (c + |v|)
  const int steps = 200;                             // 0.39 of the period 2 L / c at dt_cfl
  const auto ref = velocity_after(sph::Integrator::kMidpoint, dt_cfl / 16, 16 * steps);
  double err[2][2];
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < 2; ++k) {
      const auto integrator =
          s == 0 ? sph::Integrator::kMidpoint : sph::Integrator::kLaggedMidpoint;
      const int factor = 1 << k;
      err[s][k] = max_difference(velocity_after(integrator, dt_cfl / factor, steps * factor), ref);
    }
  WARN("standing wave, max |v - v_ref| / V at dt_cfl and dt_cfl / 2: midpoint "
       << err[0][0] << ", " << err[0][1] << " (ratio " << err[0][0] / err[0][1]
       << "); lagged-midpoint " << err[1][0] << ", " << err[1][1] << " (ratio "
       << err[1][0] / err[1][1] << ")");
  CHECK(err[1][0] > 0.0);
  CHECK(err[0][0] / err[0][1] > 3.0);
  CHECK(err[1][0] / err[1][1] > 3.0);
  CHECK(err[1][0] < 4.0 * err[0][0]);
}

TEST_CASE("lagged-midpoint integrator: the first step is the midpoint step", "[integrator]") {
  const double dt = 1e-8;
  CHECK(velocity_after(sph::Integrator::kMidpoint, dt, 1) ==
        velocity_after(sph::Integrator::kLaggedMidpoint, dt, 1));
  // The second step differs: it predicts from the first step's half-step rates.
  CHECK(velocity_after(sph::Integrator::kMidpoint, dt, 2) !=
        velocity_after(sph::Integrator::kLaggedMidpoint, dt, 2));
}

// The leapfrog (kick-drift-kick): second order (halving dt cuts the error by at least 3, 4
// expected), and at the CFL step within 2 times the midpoint's error (bound chosen before the
// run; on the oscillator the leapfrog's frequency error is theta^2 / 24 and the midpoint's
// theta^2 / 6, but the viscosity and the half-step velocity in the sums are not modelled there,
// so only the same order and a constant of the same size are asked).
TEST_CASE("leapfrog integrator: second order in time on a standing wave",
          "[integrator][leapfrog]") {
  const double c = std::sqrt((kK + 4.0 * kG / 3.0) / kRho);
  const double dt_cfl = 0.95 * 0.3 * 1.3 * kDx / c;
  const int steps = 200;
  const auto ref = velocity_after(sph::Integrator::kMidpoint, dt_cfl / 16, 16 * steps);
  double mid = max_difference(velocity_after(sph::Integrator::kMidpoint, dt_cfl, steps), ref);
  double err[2];
  for (int k = 0; k < 2; ++k) {
    const int factor = 1 << k;
    err[k] = max_difference(
        velocity_after(sph::Integrator::kLeapfrog, dt_cfl / factor, steps * factor), ref);
  }
  WARN("standing wave, max |v - v_ref| / V: midpoint at dt_cfl "
       << mid << "; leapfrog at dt_cfl " << err[0] << ", at dt_cfl / 2 " << err[1] << " (ratio "
       << err[0] / err[1] << ")");
  CHECK(err[0] > 0.0);
  CHECK(err[0] / err[1] > 3.0);
  CHECK(err[0] < 2.0 * mid);
}

// Solver::release_scratch frees the leapfrog's start copy (kept between steps so that a step
// copies only the rows that changed); the next step rebuilds it from the particles, so freeing
// it before every other step must leave the run bit for bit the same.
TEST_CASE("leapfrog integrator: freeing the kept start copy does not change the run",
          "[integrator][leapfrog]") {
  const double dt = 1e-8;
  const int steps = 40;
  const auto kept = velocity_after(sph::Integrator::kLeapfrog, dt, steps);
  sph::Solver solver(bar_setup(sph::Integrator::kLeapfrog), standing_wave());
  for (int k = 0; k < steps; ++k) {
    if (k % 2 == 1) solver.release_scratch();
    REQUIRE(solver.step(dt).dt == dt);
  }
  const auto& p = std::as_const(solver).particles();
  const auto& v = p.real("velocity");
  CHECK(std::vector<double>(v.begin(), v.begin() + std::ptrdiff_t(p.owned())) == kept);
}

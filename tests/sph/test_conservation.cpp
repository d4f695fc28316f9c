// Conservation laws and reproducibility of the solver, on two elastic blocks colliding at
// 2 x 50 m/s with no walls:
//  - momentum conserved to round-off (pair forces are antisymmetric) in 1D, 2D, RZ (axial; the
//    axis ghosts' forces cancel in mirror pairs) and 3D; these blocks are mirror-symmetric in z,
//    so an RZ axis treatment whose ghost forces do not cancel passes here too: the z-asymmetric
//    RZ collision of test_rz_axis.cpp is the check for that;
//  - kinetic + internal energy conserved to the time integrator's accuracy;
//  - results bit-identical on 1 and 2 threads (gather formulation, fixed summation order);
//  - restore() from a copy of the state and clock continues bit-identically;
//  - the same for numerics.integrator = "lagged-midpoint" (one rate evaluation per step), whose
//    restore needs the rates it carries (Solver::carried());
//  - the same for numerics.integrator = "leapfrog" (kick-drift-kick), which also holds the
//    energy bound at CFL 0.3 on the stiff set-ups where the lagged scheme does not.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <utility>

#include "material/linear_elastic.hpp"
#include "sph/solver.hpp"
#include "tests/support/sph_fixtures.hpp"

using namespace sphimpact;

namespace {

constexpr double kRho = 2700.0, kDx = 1e-3, kSpeed = 50.0;

material::LinearElastic aluminium_like() {
  material::LinearElastic law;
  law.rho0 = kRho;
  law.K = 70e9;
  law.G = 26e9;
  return law;
}

// Two blocks of n[0] x n[1] x n[2] cells, touching along the last axis, moving toward each
// other along it. In RZ the blocks are cylinders on the axis.
sph::Particles colliding_blocks(sph::Geometry g, std::array<int, 3> n) {
  const int D = sph::dimension(g);
  const int axis = D - 1;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  for (int k = 0; k < D; ++k)
    hi[k] = n[k] * kDx;
  if (g != sph::Geometry::kAxisymmetric2D)
    for (int k = 0; k < D - 1; ++k)
      lo[k] = -0.5 * hi[k], hi[k] *= 0.5;
  auto a = testing::make_block(g, lo, hi, kDx, kRho, 1.3, 0, 0);
  std::array<double, 3> lo2 = lo, hi2 = hi;
  lo2[axis] = hi[axis];
  hi2[axis] = 2 * hi[axis] - lo[axis];
  auto b = testing::make_block(g, lo2, hi2, kDx, kRho, 1.3, 0, 1);
  auto& va = a.real("velocity");
  for (std::size_t i = 0; i < a.size(); ++i)
    va[i * D + axis] = kSpeed;
  auto& vb = b.real("velocity");
  for (std::size_t i = 0; i < b.size(); ++i)
    vb[i * D + axis] = -kSpeed;
  // A small transverse velocity so that every momentum component is exercised.
  if (D >= 2 && g != sph::Geometry::kAxisymmetric2D)
    for (std::size_t i = 0; i < a.size(); ++i)
      va[i * D] = 3.0;
  return testing::concatenate(a, b);
}

sph::SolverSetup setup(sph::Geometry g, bool corrected_momentum = false,
                       sph::GradientOrder order = sph::GradientOrder::kLinear,
                       double hourglass_stiffness = 0.0,
                       sph::Integrator integrator = sph::Integrator::kMidpoint) {
  sph::SolverSetup s;
  s.geometry = g;
  s.numerics.integrator = integrator;
  s.numerics.corrected_momentum = corrected_momentum;
  s.numerics.gradient_order = order;
  s.numerics.hourglass_stiffness = hourglass_stiffness;
  s.materials.push_back({"elastic", aluminium_like()});
  return s;
}

void run(sph::Solver& s, int steps) {
  for (int k = 0; k < steps; ++k)
    s.step(1e30);
}

bool bit_identical(const sph::Particles& a, const sph::Particles& b) {
  if (a.owned() != b.owned()) return false;
  for (const auto& f : a.real_fields()) {
    const auto& g = b.real(f.desc.name);
    const std::size_t n = a.owned() * f.components();
    if (!std::equal(f.data.begin(), f.data.begin() + std::ptrdiff_t(n), g.begin())) {
      UNSCOPED_INFO("field " << f.desc.name << " differs");
      return false;
    }
  }
  return true;
}

struct Drift {
  double momentum[3];
  double energy_over_ke;  // (E(t) - E(0) - boundary work) / KE(0)
  double ke_fraction;     // KE(t) / KE(0)
};

Drift collide(sph::Geometry g, std::array<int, 3> n, double end_time, double cfl,
              bool corrected_momentum = false,
              sph::GradientOrder order = sph::GradientOrder::kLinear,
              double hourglass_stiffness = 0.0,
              sph::Integrator integrator = sph::Integrator::kMidpoint) {
  auto s = setup(g, corrected_momentum, order, hourglass_stiffness, integrator);
  s.numerics.cfl = cfl;
  sph::Solver solver(s, colliding_blocks(g, n));
  const auto t0 = solver.totals();
  while (solver.time() < end_time)
    solver.step(end_time - solver.time());
  const auto t1 = solver.totals();
  Drift d;
  for (int k = 0; k < 3; ++k)
    d.momentum[k] = (t1.momentum[k] - t0.momentum[k]) / (t0.mass * kSpeed);
  d.energy_over_ke = (t1.kinetic_energy + t1.internal_energy - t1.boundary_work -
                      t0.kinetic_energy - t0.internal_energy) /
                     t0.kinetic_energy;
  d.ke_fraction = t1.kinetic_energy / t0.kinetic_energy;
  WARN("geometry " << int(g) << ", integrator " << int(integrator) << ", cfl " << cfl << ", "
                   << solver.steps() << " steps: relative momentum drift " << d.momentum[0] << ", "
                   << d.momentum[1] << ", " << d.momentum[2] << "; energy drift "
                   << d.energy_over_ke << " of KE; KE fraction left " << d.ke_fraction);
  return d;
}

// 2 microseconds: the blocks (12-20 mm) are mid-impact, most kinetic energy is in strain.
constexpr double kImpactTime = 2e-6;

void check_conservation(sph::Geometry g, std::array<int, 3> n, bool corrected_momentum = false,
                        sph::GradientOrder order = sph::GradientOrder::kLinear,
                        double hourglass_stiffness = 0.0,
                        sph::Integrator integrator = sph::Integrator::kMidpoint) {
  const Drift d =
      collide(g, n, kImpactTime, 0.3, corrected_momentum, order, hourglass_stiffness, integrator);
  // Round-off: relative to sum m |v|, a few hundred ulps over the run.
  for (double m : d.momentum)
    CHECK(std::abs(m) < 1e-13);
  // Energy: the midpoint integrator's error, below 0.5% of the kinetic energy at CFL 0.3
  // (a factor or sign error in any pair term gives tens of percents).
  CHECK(std::abs(d.energy_over_ke) < 5e-3);
  CHECK(d.ke_fraction < 0.9);  // the blocks really interacted
}

}  // namespace

TEST_CASE("momentum to round-off and energy without walls, all geometries", "[conservation]") {
  check_conservation(sph::Geometry::kLine1D, {40, 1, 1});
  check_conservation(sph::Geometry::kPlane2D, {20, 15, 1});
  check_conservation(sph::Geometry::kAxisymmetric2D, {10, 15, 1});
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8});
}

// The corrected (Bonet-Lok) momentum and energy equations (Numerics::corrected_momentum):
// pair terms still antisymmetric, the stress power the laws see still the work of the forces,
// so the same bounds hold.
TEST_CASE("corrected momentum: momentum to round-off and energy, all geometries",
          "[conservation]") {
  check_conservation(sph::Geometry::kLine1D, {40, 1, 1}, true);
  check_conservation(sph::Geometry::kPlane2D, {20, 15, 1}, true);
  check_conservation(sph::Geometry::kAxisymmetric2D, {10, 15, 1}, true);
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8}, true);
}

// The quadratic (MLS) gradient with its adjoint force (Numerics::gradient_order): pair terms
// S_i g_ij - S_j g_ji are antisymmetric and the energy takes sigma_i : grad v_i of the same
// operator, so the same bounds hold.
TEST_CASE("quadratic gradient: momentum to round-off and energy, all geometries",
          "[conservation][quadratic]") {
  const auto q = sph::GradientOrder::kQuadratic;
  check_conservation(sph::Geometry::kLine1D, {40, 1, 1}, true, q);
  check_conservation(sph::Geometry::kPlane2D, {20, 15, 1}, true, q);
  check_conservation(sph::Geometry::kAxisymmetric2D, {10, 15, 1}, true, q);
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8}, true, q);
}

// The stiffness-form hourglass control (Numerics::hourglass_stiffness) on top of the quadratic
// gradient: its pair forces are antisymmetric and their work goes to the internal energy, so
// the same bounds hold (the impact deforms the blocks away from their reference lattice).
TEST_CASE("hourglass control: momentum to round-off and energy, all geometries",
          "[conservation][hourglass]") {
  const auto q = sph::GradientOrder::kQuadratic;
  check_conservation(sph::Geometry::kLine1D, {40, 1, 1}, true, q, 1.0);
  check_conservation(sph::Geometry::kPlane2D, {20, 15, 1}, true, q, 1.0);
  check_conservation(sph::Geometry::kAxisymmetric2D, {10, 15, 1}, true, q, 1.0);
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8}, true, q, 1.0);
}

TEST_CASE("energy error is second order in the time step", "[conservation]") {
  // Halving dt must cut the energy error by about 4 (at least 3: second order).
  const double e1 = collide(sph::Geometry::kPlane2D, {20, 15, 1}, kImpactTime, 0.3).energy_over_ke;
  const double e2 = collide(sph::Geometry::kPlane2D, {20, 15, 1}, kImpactTime, 0.15).energy_over_ke;
  CHECK(std::abs(e2) < std::abs(e1) / 3.0);
}

TEST_CASE("results are bit-identical on 1 and 2 threads", "[conservation][threads]") {
  const auto g = sph::Geometry::kPlane2D;
  const auto initial = colliding_blocks(g, {40, 30, 1});  // 2400 particles: loops go parallel
  const int saved = omp_get_max_threads();
  for (bool corrected : {false, true}) {
    omp_set_num_threads(1);
    sph::Solver one(setup(g, corrected), initial);
    run(one, 20);
    omp_set_num_threads(2);
    sph::Solver two(setup(g, corrected), initial);
    run(two, 20);
    omp_set_num_threads(saved);
    INFO("corrected momentum " << corrected);
    CHECK(one.time() == two.time());
    CHECK(bit_identical(one.particles(), two.particles()));
  }
}

TEST_CASE("restore() continues bit-identically", "[conservation][restart]") {
  for (auto g : {sph::Geometry::kPlane2D, sph::Geometry::kAxisymmetric2D}) {
    sph::Solver solver(setup(g), colliding_blocks(g, {16, 12, 1}));
    run(solver, 15);
    const sph::Particles state = solver.particles();
    const auto clock = solver.clock();
    run(solver, 15);
    auto restored = sph::Solver::restore(setup(g), state, clock);
    run(restored, 15);
    CHECK(restored.time() == solver.time());
    CHECK(restored.steps() == solver.steps());
    CHECK(bit_identical(solver.particles(), restored.particles()));
  }
}

namespace {
// The colliding blocks in the four geometries with the default numerics (check_conservation).
void check_conservation_all_geometries(sph::Integrator integrator) {
  const auto lin = sph::GradientOrder::kLinear;
  check_conservation(sph::Geometry::kLine1D, {40, 1, 1}, false, lin, 0.0, integrator);
  check_conservation(sph::Geometry::kPlane2D, {20, 15, 1}, false, lin, 0.0, integrator);
  check_conservation(sph::Geometry::kAxisymmetric2D, {10, 15, 1}, false, lin, 0.0, integrator);
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8}, false, lin, 0.0, integrator);
}

// 2D colliding blocks: the energy error at CFL cfl / 2 is below a third of that at cfl (a
// quarter for second order).
void check_energy_second_order(sph::Integrator integrator, double cfl) {
  const auto lin = sph::GradientOrder::kLinear;
  const auto g = sph::Geometry::kPlane2D;
  const double e1 =
      collide(g, {20, 15, 1}, kImpactTime, cfl, false, lin, 0.0, integrator).energy_over_ke;
  const double e2 =
      collide(g, {20, 15, 1}, kImpactTime, cfl / 2, false, lin, 0.0, integrator).energy_over_ke;
  CHECK(std::abs(e2) < std::abs(e1) / 3.0);
}
}  // namespace

// The lagged-midpoint integrator: the same pair terms, so momentum to round-off; energy to its
// accuracy, with the midpoint's bound (0.5% of KE at CFL 0.3, chosen before the run).
TEST_CASE("lagged-midpoint integrator: momentum to round-off and energy, all geometries",
          "[conservation][integrator]") {
  check_conservation_all_geometries(sph::Integrator::kLaggedMidpoint);
}

TEST_CASE("lagged-midpoint integrator: energy error is second order in the time step",
          "[conservation][integrator]") {
  check_energy_second_order(sph::Integrator::kLaggedMidpoint, 0.3);
}

// The scheme carries the last half step's rates: restore() with them continues bit for bit;
// without them it starts its scheme afresh, and the result differs (so they are needed).
// Solver `s` on colliding blocks in geometry g: 15 steps, the state and its carried arrays (as
// many as `n_carried`), 15 more; restored from them, 15 steps give the same time, steps,
// boundary work and particles bit for bit; restored without them, different particles.
namespace {
void check_restore_with_carried(sph::Geometry g, const sph::SolverSetup& s, std::size_t n_carried) {
  sph::Solver solver(s, colliding_blocks(g, {16, 12, 1}));
  run(solver, 15);
  const sph::Particles state = std::as_const(solver).particles();
  const auto clock = solver.clock();
  const auto carried = solver.carried();
  REQUIRE(carried.size() == n_carried);
  run(solver, 15);
  auto restored = sph::Solver::restore(s, state, clock, carried);
  run(restored, 15);
  CHECK(restored.time() == solver.time());
  CHECK(restored.steps() == solver.steps());
  CHECK(restored.totals().boundary_work == solver.totals().boundary_work);
  CHECK(bit_identical(std::as_const(solver).particles(), std::as_const(restored).particles()));
  auto afresh = sph::Solver::restore(s, state, clock);
  run(afresh, 15);
  CHECK_FALSE(bit_identical(std::as_const(solver).particles(), std::as_const(afresh).particles()));
}
}  // namespace

TEST_CASE("lagged-midpoint integrator: restore() with the carried rates continues bit-identically",
          "[conservation][restart][integrator]") {
  const auto lag = sph::Integrator::kLaggedMidpoint;
  for (auto g : {sph::Geometry::kPlane2D, sph::Geometry::kAxisymmetric2D})
    check_restore_with_carried(g, setup(g, false, sph::GradientOrder::kLinear, 0.0, lag),
                               8);  // dx, v, rho, e, h rates, grad v, Balsara, dormant
}

// Not run in CI: the energy drift of the two integrators against the CFL number for the
// colliding blocks, default numerics and the stiffer options (docs/solver.md, Time step).
TEST_CASE("integrators: energy drift against CFL", "[.][integrator-scan]") {
  const auto lin = sph::GradientOrder::kLinear, quad = sph::GradientOrder::kQuadratic;
  struct Case {
    const char* name;
    sph::Geometry g;
    std::array<int, 3> n;
    bool corrected;
    sph::GradientOrder order;
    double hourglass;
  };
  const Case cases[] = {
      {"2D default", sph::Geometry::kPlane2D, {20, 15, 1}, false, lin, 0.0},
      {"3D default", sph::Geometry::kCartesian3D, {8, 8, 8}, false, lin, 0.0},
      {"3D quadratic", sph::Geometry::kCartesian3D, {8, 8, 8}, true, quad, 0.0},
      {"RZ hourglass", sph::Geometry::kAxisymmetric2D, {10, 15, 1}, true, quad, 1.0},
      {"3D hourglass", sph::Geometry::kCartesian3D, {8, 8, 8}, true, quad, 1.0}};
  for (const Case& c : cases)
    for (double cfl : {0.025, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4})
      for (auto integrator : {sph::Integrator::kMidpoint, sph::Integrator::kLaggedMidpoint,
                              sph::Integrator::kLeapfrog}) {
        const Drift d =
            collide(c.g, c.n, kImpactTime, cfl, c.corrected, c.order, c.hourglass, integrator);
        WARN(c.name << " | cfl " << cfl << " | integrator " << int(integrator) << " | energy "
                    << d.energy_over_ke);
      }
}

namespace {
// 2D colliding blocks, 20 steps on 1 and on 2 threads: the same time and particles bit for bit.
void check_same_on_1_and_2_threads(sph::Integrator integrator) {
  const auto g = sph::Geometry::kPlane2D;
  const auto initial = colliding_blocks(g, {40, 30, 1});  // 2400 particles: loops go parallel
  const auto s = setup(g, false, sph::GradientOrder::kLinear, 0.0, integrator);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  sph::Solver one(s, initial);
  run(one, 20);
  omp_set_num_threads(2);
  sph::Solver two(s, initial);
  run(two, 20);
  omp_set_num_threads(saved);
  CHECK(one.time() == two.time());
  CHECK(bit_identical(std::as_const(one).particles(), std::as_const(two).particles()));
}
}  // namespace

TEST_CASE("lagged-midpoint integrator: bit-identical on 1 and 2 threads",
          "[conservation][threads][integrator]") {
  check_same_on_1_and_2_threads(sph::Integrator::kLaggedMidpoint);
}

// The leapfrog (kick-drift-kick) integrator: the same pair terms, so momentum to round-off;
// energy within the midpoint's bound (0.5% of KE at CFL 0.3, chosen before the run), also on
// the set-ups that nothing damps (3D quadratic gradient with corrected momentum, the
// hourglass stiffness in RZ and 3D), where the lagged-midpoint scheme at CFL 0.3 gives 2-10%
// (docs/solver.md): the leapfrog is stable on the imaginary axis.
TEST_CASE("leapfrog integrator: momentum to round-off and energy, all geometries",
          "[conservation][integrator][leapfrog]") {
  const auto q = sph::GradientOrder::kQuadratic;
  const auto lf = sph::Integrator::kLeapfrog;
  check_conservation_all_geometries(lf);
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8}, true, q, 0.0, lf);
  check_conservation(sph::Geometry::kAxisymmetric2D, {10, 15, 1}, true, q, 1.0, lf);
  check_conservation(sph::Geometry::kCartesian3D, {8, 8, 8}, true, q, 1.0, lf);
}

// Measured where the second-order term leads: from CFL 0.15 up a term of the other sign that
// grows faster takes over (2D: -2.6e-4 at 0.2, +8e-5 at 0.3, +2.4e-3 at 0.4; the hidden
// [integrator-scan] case prints the table), so halving 0.3 says nothing about the order.
TEST_CASE("leapfrog integrator: energy error is second order in the time step",
          "[conservation][integrator][leapfrog]") {
  check_energy_second_order(sph::Integrator::kLeapfrog, 0.05);
}

// The leapfrog carries the last evaluation's acceleration, energy rate and boundary power:
// restore() with them continues bit for bit; without them it evaluates the start state afresh
// (at v_n instead of the predicted v*), and the result differs.
TEST_CASE("leapfrog integrator: restore() with the carried rates continues bit-identically",
          "[conservation][restart][integrator][leapfrog]") {
  const auto lf = sph::Integrator::kLeapfrog;
  for (auto g : {sph::Geometry::kPlane2D, sph::Geometry::kAxisymmetric2D})
    check_restore_with_carried(g, setup(g, false, sph::GradientOrder::kLinear, 0.0, lf), 3);
}

TEST_CASE("leapfrog integrator: bit-identical on 1 and 2 threads",
          "[conservation][threads][integrator][leapfrog]") {
  check_same_on_1_and_2_threads(sph::Integrator::kLeapfrog);
}

// XSPH and adaptive h with the leapfrog: the drift takes the last evaluation's XSPH term, which
// the checkpoint carries (carried "dxdt"); h drifts after both pair loops. Restore with the
// carried arrays continues bit for bit.
TEST_CASE("leapfrog integrator: XSPH and adaptive h restore bit-identically",
          "[conservation][restart][integrator][leapfrog]") {
  const auto g = sph::Geometry::kPlane2D;
  auto s = setup(g, false, sph::GradientOrder::kLinear, 0.0, sph::Integrator::kLeapfrog);
  s.numerics.xsph = 0.5;
  s.numerics.adaptive_h = true;
  sph::Solver solver(s, colliding_blocks(g, {16, 12, 1}));
  const double h0 = solver.particles().real("h")[0];
  run(solver, 15);
  const sph::Particles state = std::as_const(solver).particles();
  const auto clock = solver.clock();
  const auto carried = solver.carried();
  REQUIRE(carried.size() == 4);
  CHECK(state.real("h")[0] != h0);  // h moved
  run(solver, 15);
  auto restored = sph::Solver::restore(s, state, clock, carried);
  run(restored, 15);
  CHECK(bit_identical(std::as_const(solver).particles(), std::as_const(restored).particles()));
  // The carried term matters: zeroed, the drift differs; missing, the restore is refused.
  auto zeroed = carried;
  std::fill(zeroed.back().second.begin(), zeroed.back().second.end(), 0.0);
  auto afresh = sph::Solver::restore(s, state, clock, zeroed);
  run(afresh, 15);
  CHECK_FALSE(bit_identical(std::as_const(solver).particles(), std::as_const(afresh).particles()));
  auto without = carried;
  without.pop_back();
  CHECK_THROWS_WITH(sph::Solver::restore(s, state, clock, without),
                    Catch::Contains("carried/dxdt"));
}

// Two-phase damage kinetics (docs/model.md section 5): boundedness and monotonicity for any dt,
// agreement with a fine-step reference integration, the sigma_crit freeze, and the two modes
// (pressure for the seed glass, shear for the seed concrete).
#include <catch2/catch.hpp>
#include <cmath>

#include "material/point_driver.hpp"
#include "two_phase_fixtures.hpp"

using namespace sphimpact;
using namespace sphimpact::material;
using sphimpact::testing::material_library;
using sphimpact::testing::two_phase;

namespace {

// A frozen mechanical state with effective stress sigma_e (a pure-shear deviator, principal
// spread 2 sigma_e / sqrt(3)) and mean stress near p, at temperature T0.
TwoPhase::FrozenMechanics mechanics(const TwoPhase& law, double sigma_e, double p, double c) {
  const auto& par = law.parameters();
  const auto m = law.moduli(c);
  // Pressure p = K (rho/rho0) x at S = 0: a few Newton steps on x.
  double x = p / m.K;
  for (int i = 0; i < 20; ++i) {
    const double f = m.K * std::exp(x) * x - p, df = m.K * std::exp(x) * (1 + x);
    x -= f / df;
  }
  const double e_scale = 1.0 / (2.0 * m.G * par.rho0);
  const double tau = sigma_e / std::sqrt(3.0);  // s = tau (e1 e2 + e2 e1)
  const double Je = 2.0 * tau * tau * e_scale * e_scale;
  const double rho = par.rho0 * std::exp(x);
  return {rho, std::log(rho / par.rho0), Je, 2.0 * tau * e_scale, 0.0};
}

// Fine-step reference: classical RK4 on dc/dt with dt/1000.
double reference_damage(const TwoPhase& law, const TwoPhase::FrozenMechanics& f, double c,
                        double dt) {
  constexpr int kSteps = 1000;
  const double h = dt / kSteps;
  const auto rate = [&](double cc) { return law.damage_rate(f, std::clamp(cc, 0.0, 1.0)); };
  for (int i = 0; i < kSteps; ++i) {
    const double k1 = rate(c), k2 = rate(c + 0.5 * h * k1), k3 = rate(c + 0.5 * h * k2),
                 k4 = rate(c + h * k3);
    c += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return c;
}

}  // namespace

TEST_CASE("Damage stays in [0, 1] and never decreases, for dt up to 1e-3 s",
          "[material][two-phase][damage]") {
  // Stresses up to 10 sigma_* in both modes, every dt decade, c from 0 to 1.
  for (const char* name : {"glass-seed", "concrete-seed"}) {
    const TwoPhase& law = two_phase(name);
    const double sstar = law.parameters().sigma_star;
    for (double fs : {0.0, 0.5, 1.0, 2.0, 5.0, 10.0}) {
      for (double fp : {0.0, 0.5, 1.0, 2.0, 5.0, 10.0}) {
        for (double c0 : {0.0, 1e-17, 1e-10, 1e-3, 0.3, 0.9, 1.0 - 1e-12, 1.0}) {
          const auto f = mechanics(law, fs * sstar, fp * sstar, c0);
          for (int decade = -12; decade <= -3; ++decade) {
            const double c1 = law.advance_damage(f, c0, std::pow(10.0, decade));
            CAPTURE(name, fs, fp, c0, decade, c1);
            REQUIRE(std::isfinite(c1));
            CHECK(c1 >= c0);
            CHECK(c1 <= 1.0);
          }
        }
      }
    }
  }
}

TEST_CASE("Damage through update(): bounded, monotone, finite for large steps",
          "[material][two-phase][damage]") {
  // A glass point compressed in uniaxial strain at 1e4 1/s with dt = 1e-6 ... 1e-3 s (up to
  // 10x the strain a solver would allow per step): c in [0, 1], never decreasing.
  const Material& glass = material_library().get("glass-seed");
  for (double dt : {1e-6, 1e-5, 1e-4, 1e-3}) {
    PointRun run;
    run.rate = -10.0 / (dt * 1e3);  // 1% strain per step at most
    run.to_strain = -0.1;
    run.dt = dt;
    double c_prev = 0.0;
    drive_material_point(glass, run, [&](const PointSample& s) {
      CAPTURE(dt, s.strain);
      CHECK(s.state.c >= c_prev);
      CHECK(s.state.c <= 1.0);
      CHECK(std::isfinite(s.state.p));
      c_prev = s.state.c;
    });
  }
}

TEST_CASE("Damage update agrees with a fine-step reference integration to 1%",
          "[material][two-phase][damage]") {
  // Steps chosen so that the logit z = ln((c + c_eps)/(1 - c)) grows by 0.1 ... 30 over dt
  // (from barely moving to fully crushed); tolerance 1% of min(c, 1 - c) of the reference.
  int compared = 0;
  double worst = 0.0;
  for (const char* name : {"glass-seed", "concrete-seed"}) {
    const TwoPhase& law = two_phase(name);
    const auto& par = law.parameters();
    const double sstar = par.sigma_star;
    for (double fs : {0.6, 1.0, 1.5}) {
      for (double fp : {0.0, 1.5, 3.0}) {
        for (double c0 : {0.0, 1e-6, 0.2, 0.7}) {
          const auto f = mechanics(law, fs * sstar, fp * sstar, c0);
          // The largest coefficient over [c0, 1] sets dt, so that the reference's dt/1000 is
          // a resolved step (the coefficient grows by orders of magnitude with c).
          double k0 = 0.0;
          for (int i = 0; i <= 1000; ++i) {
            const double c = c0 + (1.0 - c0) * i / 1000.0;
            k0 = std::max(k0, (1 + par.c_eps) * law.damage_coefficient(f, c));
          }
          if (k0 <= 0.0) continue;
          for (double dz : {0.1, 1.0, 5.0, 30.0}) {
            const double dt = dz / k0;
            if (dt > 1e-3) continue;
            const double c1 = law.advance_damage(f, c0, dt);
            const double ref = reference_damage(law, f, c0, dt);
            CAPTURE(name, fs, fp, c0, dz, dt, c1, ref);
            CHECK(std::abs(c1 - ref) <= 0.01 * std::min(ref, 1.0 - ref) + 1e-15);
            worst = std::max(worst, std::abs(c1 - ref) / (std::min(ref, 1.0 - ref) + 1e-300));
            ++compared;
          }
        }
      }
    }
  }
  CHECK(compared > 50);
  WARN(compared << " cases, largest deviation " << worst << " of min(c, 1 - c)");
}

TEST_CASE("Damage: below sigma_crit c stays frozen", "[material][two-phase][damage]") {
  for (const char* name : {"glass-seed", "concrete-seed"}) {
    const TwoPhase& law = two_phase(name);
    const auto& par = law.parameters();
    // Driving stress 0.95 sigma_crit in the mode the material responds to.
    const double sigma_e = par.A_S > 0.5 ? 0.95 * par.sigma_crit / par.A_S : 0.0;
    const double p = par.A_S > 0.5 ? 0.0 : 0.95 * par.sigma_crit / par.A_P;
    for (double c0 : {0.0, 1e-8, 0.5}) {
      const auto f = mechanics(law, sigma_e, p, c0);
      CHECK(law.damage_coefficient(f, c0) == 0.0);
      CHECK(law.advance_damage(f, c0, 1e-3) == c0);
    }
  }
}

TEST_CASE("Damage modes: glass damages at 3 GPa, concrete not under pure pressure but in shear",
          "[material][two-phase][damage]") {
  SECTION("glass, uniaxial-strain compression through 3 GPa") {
    // A_P p crosses sigma_crit at p = 2 GPa / 0.9 = 2.22 GPa: no damage before, full after.
    const Material& glass = material_library().get("glass-seed");
    PointRun run;
    run.rate = -1e5;
    run.to_strain = -0.05;
    double c_below = 0.0, c_at_3gpa = -1.0;
    drive_material_point(glass, run, [&](const PointSample& s) {
      if (s.state.p < 2.0e9) c_below = std::max(c_below, s.state.c);
      if (c_at_3gpa < 0 && s.state.p >= 3e9) c_at_3gpa = s.state.c;
    });
    CHECK(c_below < 1e-12);
    CHECK(c_at_3gpa > 0.5);
  }
  SECTION("glass and concrete, pure hydrostatic 3 GPa held for 1 ms") {
    // Concrete: A_P = 0 and no deviator, so the driver is zero. Glass: the seed's phases share
    // K, gamma and cv, so q = 0 without a deviator and pure pressure cannot damage it either.
    for (const char* name : {"concrete-seed", "glass-seed"}) {
      const TwoPhase& law = two_phase(name);
      PointState st = law.initial_state(1.0, 0.0);
      // Density carrying 3 GPa at T0: bisection on the cold pressure.
      double lo = law.parameters().rho0, hi = 2 * lo;
      for (int i = 0; i < 100; ++i) {
        const double mid = 0.5 * (lo + hi);
        (law.pressure(mid, 0.0, 0.0) < 3e9 ? lo : hi) = mid;
      }
      st = law.initial_state(lo, 3e9);
      StepKinematics k;
      k.dt = 1e-5;
      for (int i = 0; i < 100; ++i)
        law.update(st, k);
      CAPTURE(name);
      CHECK(st.c == 0.0);
      CHECK(st.p == Approx(3e9).epsilon(1e-9));
    }
  }
  SECTION("concrete in simple shear above sigma_p") {
    const Material& concrete = material_library().get("concrete-seed");
    PointRun run;
    run.path = LoadPath::kShear;
    run.rate = 1e5;
    run.to_strain = 1.0;
    double c_end = 0.0, spread_min = 1e300;
    drive_material_point(concrete, run, [&](const PointSample& s) {
      c_end = s.state.c;
      if (s.strain > 0.1 && s.state.c < 1e-6)
        spread_min = std::min(spread_min, 2.0 * s.sigma_e / std::sqrt(3.0));
    });
    // Damage grows by more than six orders of magnitude over c_eps = 1e-10. It stalls near
    // c ~ 5e-4, when the crushed phase's fast relaxation has cut sigma_max - sigma_min to
    // sigma_p (docs/model.md, "Damage in the seed concrete saturates").
    CHECK(spread_min > two_phase("concrete-seed").parameters().sigma_p);
    CHECK(c_end > 1e-4);
  }
}

TEST_CASE("Tensile limit YST: c -> 1, and a fully crushed point carries no tension",
          "[material][two-phase][damage]") {
  // glass-seed-spall: the seed glass with YST = 0.15 GPa (setups/materials). Uniaxial-strain
  // extension: the mean stress -p grows until it exceeds YST, then c = 1 and p = 0, s = 0 at
  // every later (tensile) state.
  MaterialLibrary lib;
  lib.load_file(std::string(SPHIMPACT_SOURCE_DIR) + "/setups/materials/example_library.toml");
  PointRun run;
  run.rate = 1e3;
  run.to_strain = 0.01;
  double max_tension_intact = 0.0;
  bool failed = false;
  drive_material_point(lib.get("glass-seed-spall"), run, [&](const PointSample& s) {
    if (s.state.c < 1.0) {
      CHECK_FALSE(failed);  // never heals
      max_tension_intact = std::max(max_tension_intact, -s.state.p);
    } else {
      failed = true;
      CHECK(s.state.p >= 0.0);
      CHECK(s.sigma_e == 0.0);
    }
  });
  CHECK(failed);
  CHECK(max_tension_intact <= 0.15e9);
  CHECK(max_tension_intact > 0.9 * 0.15e9);  // the step before failure was close to YST
  // Without YST (the seed set, YST = inf) the same path does not fail in tension.
  double c_end = 0.0;
  drive_material_point(lib.get("glass-seed"), run,
                       [&](const PointSample& s) { c_end = s.state.c; });
  CHECK(c_end < 1e-10);
}

TEST_CASE("Damage driver: the shear mode switches on the principal spread sigma_max - sigma_min",
          "[material][two-phase][damage]") {
  // Seed glass: sigma_p = 2 GPa, A_S = 0.3, A_P = 0.9. A uniaxial deviator has spread sigma_e,
  // a pure shear 2 sigma_e / sqrt(3): at sigma_e = 1.8 GPa the first is off, the second on.
  const TwoPhase& law = two_phase("glass-seed");
  const auto uniaxial = [](double sigma_e) {
    Mat3 s = Mat3::Zero();
    s(0, 0) = 2.0 * sigma_e / 3.0;
    s(1, 1) = s(2, 2) = -sigma_e / 3.0;
    return s;
  };
  const auto shear = [](double sigma_e) {
    Mat3 s = Mat3::Zero();
    s(0, 1) = s(1, 0) = sigma_e / std::sqrt(3.0);
    return s;
  };
  CHECK(law.damage_driver(uniaxial(1.8e9), 1e9) == Approx(0.9e9));
  CHECK(law.damage_driver(shear(1.8e9), 1e9) == Approx(0.3 * 1.8e9 + 0.9e9));
  CHECK(law.damage_driver(uniaxial(2.1e9), -1e9) == Approx(0.3 * 2.1e9));  // no A_P in tension
}

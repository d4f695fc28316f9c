// numerics.integrator = "leapfrog": the kick-drift-kick step of GeometrySolver (the scheme is
// written out at the top of geometry_solver.hpp; docs/solver.md, Time step). One evaluation a
// step, as the lagged-midpoint takes, but its two pair loops are split by the material update:
// the sums see the drifted positions with the half-step velocity, the forces see the stress
// the law made from that velocity gradient. So the stress and the positions are both
// "positions" of a partitioned scheme, and on an undamped oscillator it is Stoermer-Verlet
// (stable to omega dt = 2 with no growth) where the midpoint and the lagged scheme grow.
#include <fmt/format.h>

#include "sph/geometry_solver.hpp"

namespace sphimpact::sph {

// x_n+1 = x_n + dt v_h, v = v_h = v_n + dt/2 a_n (fixed particles: a = 0), every owned row.
template <class G>
void GeometrySolver<G>::leapfrog_drift(const Particles& start, double dt) {
  StageTimer t(timers_, "integrate");
  View w = view();
  const double* x0 = start.real("position").data();
  const double* v0 = start.real("velocity").data();
  const double* a0 = rates_n_.dvdt.data();
  if (rows_written_.size() != n_owned_) rows_written_.assign(n_owned_, 1);
#pragma omp parallel for schedule(static) if (n_owned_ >= kMinParallelParticles)
  for (std::size_t i = 0; i < n_owned_; ++i) {
    rows_written_[i] = 1;
    for (std::size_t a = i * D; a < (i + 1) * D; ++a) {
      w.v[a] = v0[a] + 0.5 * dt * a0[a];
      w.x[a] = x0[a] + dt * w.v[a];
    }
  }
}

// The one evaluation, into rates_h_: sums at (x_n+1, v_h); rho_n+1 and the predicted energy
// e* = e_n + dt de/dt_n; the law over dt from the start state; then the forces with the end
// state's stress and density at the predicted velocity v* = v_n + dt a_n.
template <class G>
void GeometrySolver<G>::leapfrog_evaluation(const Particles& start, double dt) {
  Rates& r = rates_h_;
  prepare_neighbours();
  r.written.swap(r.active);
  find_dormant(r, nullptr);  // every row is active (no dormancy with the leapfrog)
  r.reset(n_owned_);
  sums(r);
  {
    StageTimer t(timers_, "integrate");
    View w = view();
    const double* rho0 = start.real("rho").data();
    const double* e0 = start.real("e").data();
    const double* de0 = rates_n_.dedt.data();
    const bool continuity = setup_.numerics.density == DensityMode::kContinuity;
#pragma omp parallel for schedule(static) if (n_owned_ >= kMinParallelParticles)
    for (std::size_t i = 0; i < n_owned_; ++i) {
      if (continuity) w.rho[i] = rho0[i] + dt * r.drhodt[i];
      w.e[i] = e0[i] + dt * de0[i];
    }
  }
  if (setup_.numerics.density == DensityMode::kSummation) density_by_summation();
  material_update(start, r, dt);
  {
    StageTimer t(timers_, "integrate");
    View w = view();
    const double* v0 = start.real("velocity").data();
    const double* a0 = rates_n_.dvdt.data();
#pragma omp parallel for schedule(static) if (n_owned_ >= kMinParallelParticles)
    for (std::size_t a = 0; a < n_owned_ * D; ++a)
      w.v[a] = v0[a] + dt * a0[a];
  }
  {
    StageTimer t(timers_, "neighbours");
    // The ghosts mirror the new stress, density and v*; a wall's contact flags stay those the
    // sums had, so both pair loops of the evaluation see the same ghost pairs.
    const std::vector<char> contact = ghost_active_;
    refresh_ghosts();
    ghost_active_ = contact;
  }
  update_row_weights();  // 1 / eta of the new density, which the force loop weighs pairs with
  forces(r);
  std::fill(rows_written_.begin(), rows_written_.end(), std::uint8_t(0));
}

// v_n+1 = v_n + dt/2 (a_n + a_n+1), e_n+1 = e_n + dt/2 (de/dt_n + de/dt_n+1).
template <class G>
void GeometrySolver<G>::leapfrog_kick(const Particles& start, double dt) {
  StageTimer t(timers_, "integrate");
  View w = view();
  const double* v0 = start.real("velocity").data();
  const double* e0 = start.real("e").data();
  const double* a0 = rates_n_.dvdt.data();
  const double* a1 = rates_h_.dvdt.data();
  const double* de0 = rates_n_.dedt.data();
  const double* de1 = rates_h_.dedt.data();
#pragma omp parallel for schedule(static) if (n_owned_ >= kMinParallelParticles)
  for (std::size_t i = 0; i < n_owned_; ++i) {
    for (std::size_t a = i * D; a < (i + 1) * D; ++a)
      w.v[a] = v0[a] + 0.5 * dt * (a0[a] + a1[a]);
    w.e[i] = e0[i] + 0.5 * dt * (de0[i] + de1[i]);
  }
}

template <class G>
StepReport GeometrySolver<G>::step_leapfrog(double dt_cap) {
  const DtVote vote = next_dt();  // the votes of the last evaluation (rates_n_)
  StepReport report = limited_by(vote, dt_cap);
  double dt = report.limiting.value;
  const Particles start = copy_on_threads(p_, n_owned_ >= kMinParallelParticles);
  const auto fail = [&] {
    roll_back(start);
    all_rows_healthy_ = false;
  };
  for (;;) {
    if (!(dt >= setup_.numerics.dt_min)) {
      fail();
      throw collapse_error(dt, report);
    }
    std::string rejected;
    try {
      leapfrog_drift(start, dt);
      leapfrog_evaluation(start, dt);
      leapfrog_kick(start, dt);
      all_rows_healthy_ = false;  // every row changed: the full check
      rejected = checked_end_state(start, dt, report);
    } catch (...) {
      fail();
      rates_valid_ = false;  // as the midpoint: the next step evaluates its start state anew
      throw;
    }
    if (rejected.empty()) break;
    fail();  // rates_n_ still belong to the start state: the retry kicks with them again
    ++report.rejections;
    report.limiting.reason +=
        fmt::format("; step rejected at {:.4g} s: {}; reduced to {:.4g} s", dt, rejected, 0.5 * dt);
    dt *= 0.5;
  }
  // The ghost pairs' power at both ends of the step, as the energy's kicks take it.
  finish_step(report, dt,
              0.5 * (summed_boundary_power(rates_n_) + summed_boundary_power(rates_h_)));
  std::swap(rates_n_, rates_h_);  // this evaluation is the next step's first kick
  rates_valid_ = true;
  return report;
}

#define SPHIMPACT_LEAPFROG(G)                                                     \
  template StepReport GeometrySolver<G>::step_leapfrog(double);                   \
  template void GeometrySolver<G>::leapfrog_drift(const Particles&, double);      \
  template void GeometrySolver<G>::leapfrog_evaluation(const Particles&, double); \
  template void GeometrySolver<G>::leapfrog_kick(const Particles&, double);
SPHIMPACT_LEAPFROG(Line1D)
SPHIMPACT_LEAPFROG(PlaneStrain)
SPHIMPACT_LEAPFROG(Axisymmetric)
SPHIMPACT_LEAPFROG(Cartesian3D)
#undef SPHIMPACT_LEAPFROG

}  // namespace sphimpact::sph

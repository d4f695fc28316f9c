// numerics.integrator = "leapfrog": the kick-drift-kick step of GeometrySolver (the scheme is
// written out at the top of geometry_solver.hpp; docs/solver.md, Time step). One evaluation a
// step, as the lagged-midpoint takes, but its two pair loops are split by the material update:
// the sums see the drifted positions with the half-step velocity, the forces see the stress
// the law made from that velocity gradient. So the stress and the positions are both
// "positions" of a partitioned scheme, and on an undamped oscillator it is Stoermer-Verlet
// (stable to omega dt = 2 with no growth) where the midpoint and the lagged scheme grow.
// Dormant particles, XSPH and adaptive h as in the midpoint step, with what the split needs:
// dormancy tested again before the forces (wake_for_forces), the XSPH term of the last
// evaluation in the drift, h drifted after both loops.
#include <fmt/format.h>

#include <omp.h>
#include <algorithm>
#include <atomic>
#include <iterator>

#include "sph/geometry_solver.hpp"
#include "sph/row_loops.hpp"

namespace sphimpact::sph {

// v = v_h = v_n + dt/2 a_n, x_n+1 = x_n + dt (v_h + XSPH) (fixed particles: a = 0). The XSPH
// term is the last evaluation's (rates_n_.dxdt holds it alone, see keep_xsph_term): the drift
// comes before this step's sums. Only the rows the last force loop computed: a row dormant
// there has a = 0 and no XSPH term, so v_h = v_n, and it keeps x_n as the midpoint keeps its
// dormant rows (its quiet velocity, below 1e-20 of c, frozen). A row dormant in rigid motion
// (rates_n_.moving) is drifted too, by the same operations with a = 0 and no XSPH term (its
// rates are zero): x_n + dt v_n, as computing it would give. The rows drifted are the ones the
// next tests of dormancy look at again (rows_written_).
template <class G>
void GeometrySolver<G>::leapfrog_drift(const Particles& start, double dt) {
  StageTimer t(timers_, "integrate");
  View w = view();
  const double* x0 = start.real("position").data();
  const double* v0 = start.real("velocity").data();
  const double* a0 = rates_n_.dvdt.data();
  const double* xsph0 = setup_.numerics.xsph != 0.0 ? rates_n_.dxdt.data() : nullptr;
  if (rows_written_.size() != n_owned_) rows_written_.assign(n_owned_, 1);
  const auto drift = [&](std::size_t i) {
    rows_written_[i] = 1;
    for (std::size_t a = i * D; a < (i + 1) * D; ++a) {
      w.v[a] = v0[a] + 0.5 * dt * a0[a];
      w.x[a] = x0[a] + dt * (xsph0 ? w.v[a] + xsph0[a] : w.v[a]);
    }
  };
  for_each_row(rates_n_.active, n_owned_, kMinParallelParticles, drift);
  for_each_row(rates_n_.moving, n_owned_, kMinParallelParticles, drift);
}

// sums() gives dx/dt = v + XSPH for the active rows; the leapfrog drifts with its own v_h, so
// it keeps the XSPH term alone. Dormant rows have dx/dt = 0. Without XSPH the drift does not
// read dx/dt at all, so nothing to do.
template <class G>
void GeometrySolver<G>::keep_xsph_term(Rates& r) {
  if (setup_.numerics.xsph == 0.0) return;
  const double* v = p_.real("velocity").data();
  const std::size_t n_active = r.active.size();
#pragma omp parallel for schedule(static) if (n_active >= kMinParallelParticles)
  for (std::size_t k = 0; k < n_active; ++k) {
    const std::size_t i = r.active[k];
    for (std::size_t a = i * D; a < (i + 1) * D; ++a)
      r.dxdt[a] -= v[a];
  }
}

// Dormant particles: the sums took the rows quiet at the drifted state (start stress, v_h) with
// quiet neighbours; the material update has since stressed the rows next to the stirred ones,
// and v* replaced v_h. A row stays dormant for the forces only if it and every listed row are
// still quiet; the others join the active list, so the force loop computes them as the full
// computation would. Flags are tested again where the state may have changed since
// find_dormant: rows_written_ (the drifted rows, whose v* differs where a_n is not 0, and the
// rows the law wrote) and the ghosts (refreshed). The owned rows among them that are stirred
// now wake their listed neighbours (scatter; lists of owned pairs are symmetric); every other
// owned row is as find_dormant saw it. Each dormant row then tests itself and its ghost
// neighbours (which sort last). Rows only ever join: a dormant row's rates were zeroed before
// the sums (Rates::reset).
template <class G>
void GeometrySolver<G>::wake_for_forces(Rates& r) {
  if (r.n_dormant == 0) return;
  StageTimer t(timers_, "dormancy");
  View w = view();
  const std::size_t n_rows = p_.size();
  const bool threads = n_owned_ >= kMinParallelParticles;
#pragma omp parallel for schedule(static) if (n_rows >= kMinParallelParticles)
  for (std::size_t j = 0; j < n_rows; ++j) {
    if (j >= n_owned_ || rows_written_[j]) set_quiet_class(j, quiet_row(w, j));
  }
  wake_listed_neighbours(r, rows_written_.data());
  // A dormant row at rest tests itself and its ghost neighbours; a moving one its whole list
  // (a written neighbour may have changed its velocity and stayed quiet).
#pragma omp parallel for schedule(static) if (threads)
  for (std::size_t i = 0; i < n_owned_; ++i)
    if (r.dormant[i] && !stays_dormant(w, i, false)) r.dormant[i] = 0;
  const std::size_t still = std::size_t(std::count(r.dormant.begin(), r.dormant.end(), 1));
  if (still == r.n_dormant) return;
  list_active_and_moving(r);
}

template <class G>
void GeometrySolver<G>::leapfrog_evaluation(const Particles& start, double dt) {
  Rates& r = rates_h_;
  prepare_neighbours();
  r.written.swap(r.active);
  find_dormant(r, nullptr);  // quiet now: the start stress with v_h
  r.reset(n_owned_);
  sums(r);
  keep_xsph_term(r);
  {
    StageTimer t(timers_, "integrate");
    View w = view();
    const double* rho0 = start.real("rho").data();
    const double* e0 = start.real("e").data();
    const double* de0 = rates_n_.dedt.data();
    // rho where the sums computed (drho/dt is 0 elsewhere), e where the last force loop did.
    if (setup_.numerics.density == DensityMode::kContinuity)
      for_each_row(r.active, n_owned_, kMinParallelParticles,
                   [&](std::size_t i) { w.rho[i] = rho0[i] + dt * r.drhodt[i]; });
    for_each_row(rates_n_.active, n_owned_, kMinParallelParticles,
                 [&](std::size_t i) { w.e[i] = e0[i] + dt * de0[i]; });
  }
  if (setup_.numerics.density == DensityMode::kSummation) density_by_summation();
  material_update(start, r, dt);
  // The rows the law wrote (the sums' active ones): the force loop recomputes their stress
  // terms, wake_for_forces their quiet flags. The drifted rows are flagged already.
  for (const std::uint32_t i : r.active)
    rows_written_[i] = 1;
  {
    StageTimer t(timers_, "integrate");
    View w = view();
    const double* v0 = start.real("velocity").data();
    const double* a0 = rates_n_.dvdt.data();
    for_each_row(rates_n_.active, n_owned_, kMinParallelParticles, [&](std::size_t i) {
      for (std::size_t a = i * D; a < (i + 1) * D; ++a)
        w.v[a] = v0[a] + dt * a0[a];
    });
  }
  {
    StageTimer t(timers_, "neighbours");
    // The ghosts mirror the new stress, density and v*; a wall's contact flags stay those the
    // sums had, so both pair loops of the evaluation see the same ghost pairs.
    const std::vector<char> contact = ghost_active_;
    refresh_ghosts();
    ghost_active_ = contact;
  }
  wake_for_forces(r);
  update_row_weights();  // 1 / eta of the new density, which the force loop weighs pairs with
  forces(r);
  std::fill(rows_written_.begin(), rows_written_.end(), std::uint8_t(0));
}

// v_n+1 = v_n + dt/2 (a_n + a_n+1), e_n+1 = e_n + dt/2 (de/dt_n + de/dt_n+1); adaptive h:
// h_n+1 = h_n + dt dh/dt (of the sums, at v_h: h drifts as rho does, after both pair loops, so
// both used h_n).
template <class G>
void GeometrySolver<G>::leapfrog_kick(const Particles& start, double dt,
                                      const std::vector<std::uint32_t>& rows) {
  StageTimer t(timers_, "integrate");
  View w = view();
  const double* v0 = start.real("velocity").data();
  const double* e0 = start.real("e").data();
  const double* a0 = rates_n_.dvdt.data();
  const double* a1 = rates_h_.dvdt.data();
  const double* de0 = rates_n_.dedt.data();
  const double* de1 = rates_h_.dedt.data();
  const double* h0 = start.real("h").data();
  const double* dh = rates_h_.with_dhdt ? rates_h_.dhdt.data() : nullptr;
  for_each_row(rows, n_owned_, kMinParallelParticles, [&](std::size_t i) {
    for (std::size_t a = i * D; a < (i + 1) * D; ++a)
      w.v[a] = v0[a] + 0.5 * dt * (a0[a] + a1[a]);
    w.e[i] = e0[i] + 0.5 * dt * (de0[i] + de1[i]);
    if (dh) w.h[i] = h0[i] + dt * dh[i];
  });
}

// Between steps only a step writes the owned rows (and only its changed_rows_), the start
// state's evaluation (next_dt) writes ghost rows and rates, and a rollback puts start_ back: so
// start_ differs from the owned rows only in the last step's changed_rows_. The midpoint schemes
// (every_row) copy every row.
template <class G>
const Particles& GeometrySolver<G>::kept_start_copy(bool every_row) {
  StageTimer t(timers_, "integrate");
  const bool threads = n_owned_ >= kMinParallelParticles;
  std::vector<const Field<double>*> reals;
  std::vector<const Field<std::int64_t>*> ints;
  for (const auto& f : p_.real_fields())
    if (!constant_in_a_step(f.desc)) reals.push_back(&f);
  for (const auto& f : p_.int_fields())
    if (!constant_in_a_step(f.desc)) ints.push_back(&f);
  if (!start_current_ || start_.real_fields().size() != reals.size() ||
      start_.int_fields().size() != ints.size() || start_.owned() != n_owned_) {
    start_ = copy_on_threads(p_, threads);
    start_current_ = true;
    return start_;
  }
  const std::size_t n_rows = p_.size();
  start_.resize(n_rows);
  start_.set_owned(n_owned_);
  // Each thread copies a contiguous slice of the changed rows (all owned rows when every row
  // changed) in every field, and of the ghost rows: the slices the row loops take, so a thread
  // copies rows its own cache holds. (A field per thread, as copy_on_threads does, left each
  // whole field in one core's cache, and the other core's writes to it then waited on
  // invalidations.)
  const bool all = every_row || changed_rows_.size() == n_owned_;
  const std::size_t n_changed = all ? n_owned_ : changed_rows_.size(), n_ghost = n_rows - n_owned_;
#pragma omp parallel if (threads)
  {
    const std::size_t nt = std::size_t(omp_get_num_threads()),
                      t = std::size_t(omp_get_thread_num());
    const std::size_t lo = n_changed * t / nt, hi = n_changed * (t + 1) / nt;
    const std::size_t g_lo = n_owned_ + n_ghost * t / nt, g_hi = n_owned_ + n_ghost * (t + 1) / nt;
    const auto update = [&](auto& to, const auto& from) {
      const std::size_t nc = from.components();
      const auto row_range = [&](std::size_t a, std::size_t b) {
        std::copy(from.data.begin() + std::ptrdiff_t(a * nc),
                  from.data.begin() + std::ptrdiff_t(b * nc),
                  to.data.begin() + std::ptrdiff_t(a * nc));
      };
      if (all) {
        row_range(lo, hi);
      } else {
        // Runs of consecutive changed rows (the active rows cluster) are one copy each: a copy
        // per row and field was 3% of the glass run's first 2 us with dormant rows.
        for (std::size_t k = lo; k < hi;) {
          std::size_t end = k + 1;
          while (end < hi && changed_rows_[end] == changed_rows_[end - 1] + 1)
            ++end;
          row_range(changed_rows_[k], changed_rows_[end - 1] + 1);
          k = end;
        }
      }
      row_range(g_lo, g_hi);
    };
    for (std::size_t k = 0; k < reals.size(); ++k)
      update(start_.real_fields()[k], *reals[k]);
    for (std::size_t k = 0; k < ints.size(); ++k)
      update(start_.int_fields()[k], *ints[k]);
  }
  return start_;
}

template <class G>
StepReport GeometrySolver<G>::step_leapfrog(double dt_cap) {
  const DtVote vote = next_dt();  // the votes of the last evaluation (rates_n_)
  if (rates_at_start_) {
    keep_xsph_term(rates_n_);  // next_dt() just evaluated the start state (at v_n)
    rates_at_start_ = false;
  }
  StepReport report = limited_by(vote, dt_cap);
  double dt = report.limiting.value;
  const bool healthy_at_start = all_rows_healthy_;  // a rolled-back attempt may not keep it
  const Particles& start = kept_start_copy();
  const auto fail = [&] {
    roll_back(start);
    all_rows_healthy_ = healthy_at_start;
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
      // The rows a step can change: drifted (active in the last force loop, or dormant in
      // rigid motion) or computed now. The others are not written: they end bit for bit as
      // they started.
      const std::vector<std::uint32_t>* drifted = &rates_n_.active;
      if (!rates_n_.moving.empty()) {
        drifted_rows_.clear();
        std::set_union(rates_n_.active.begin(), rates_n_.active.end(), rates_n_.moving.begin(),
                       rates_n_.moving.end(), std::back_inserter(drifted_rows_));
        drifted = &drifted_rows_;
      }
      list_changed_rows(*drifted);
      leapfrog_kick(start, dt, changed_rows_);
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

#define SPHIMPACT_LEAPFROG(G)                                                        \
  template StepReport GeometrySolver<G>::step_leapfrog(double);                      \
  template void GeometrySolver<G>::leapfrog_drift(const Particles&, double);         \
  template void GeometrySolver<G>::leapfrog_evaluation(const Particles&, double);    \
  template void GeometrySolver<G>::leapfrog_kick(const Particles&, double,           \
                                                 const std::vector<std::uint32_t>&); \
  template void GeometrySolver<G>::keep_xsph_term(Rates&);                           \
  template void GeometrySolver<G>::wake_for_forces(Rates&);
SPHIMPACT_LEAPFROG(Line1D)
SPHIMPACT_LEAPFROG(PlaneStrain)
SPHIMPACT_LEAPFROG(Axisymmetric)
SPHIMPACT_LEAPFROG(Cartesian3D)
#undef SPHIMPACT_LEAPFROG

}  // namespace sphimpact::sph

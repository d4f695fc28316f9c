// The SPH solver for one geometry traits type G (geometry.hpp). Included by geometry_solver.cpp
// only, which instantiates it for the four geometries; nothing else sees it.
//
// One step (midpoint predictor-corrector, second order; two rate evaluations per step):
//   rates_n  = rates(state_n)                       [neighbours, ghosts, sums, forces]
//   dt       = min over votes(state_n, rates_n)     [CFL, acceleration, damage, growth, caps]
//   state_h  = state_n + dt/2 * rates_n, then material update over dt/2
//   rates_h  = rates(state_h)
//   state_n+1 = state_n + dt * rates_h, then material update over dt from state_n
//   health check; on failure the particles are put back to state_n and RunError is thrown.
// The material laws integrate the deviator themselves from the start-of-step state with the
// strain rate and spin of the stage (material/point_state.hpp), so each stage calls them once.
// Midpoint (the default): nothing is carried from one step to the next except the particle
// fields and the clock, so restoring from a checkpoint continues bit-identically.
//
// numerics.integrator = "lagged-midpoint": one rate evaluation per step,
//   state_h  = state_n + dt/2 * rates_h(previous step), then material update over dt/2
//   rates_h  = rates(state_h)                      [the one evaluation]
//   state_n+1 = state_n + dt * rates_h, then material update over dt from state_n
// i.e. the midpoint corrector with the half state predicted from the previous step's half-step
// rates (second order: the predictor's error is O(dt^2), the corrector's O(dt^3) per step). The
// votes use the latest rates (the previous half state's dvdt). The first step, and the step
// after a rollback, a change of the particles by the caller or a restart without carried rates,
// evaluate the start state first (the midpoint scheme's step). The carried rates (rates_h_) go
// into the checkpoint (carried()), so a restart continues bit-identically. Stability: on
// y' = lambda y the scheme is Adams-Bashforth 2 (docs/solver.md, Time step).
//
// numerics.integrator = "leapfrog" (sph/leapfrog.cpp): kick-drift-kick, one evaluation a step,
// its two pair loops split by the material update,
//   v_h = v_n + dt/2 a_n,  x_n+1 = x_n + dt v_h                  [kick, drift]
//   sums at (x_n+1, v_h): grad v, drho/dt;  rho_n+1 = rho_n + dt drho/dt
//   material law over dt from state_n with that grad v, at e* = e_n + dt de/dt_n
//   forces at (x_n+1, sigma_n+1) with v* = v_n + dt a_n:  a_n+1, de/dt_n+1
//   v_n+1 = v_h + dt/2 a_n+1,  e_n+1 = e_n + dt/2 (de/dt_n + de/dt_n+1)    [kick]
// (x, rho, s) drift with v_h and v is kicked by the stress they give: on the oscillator this is
// Stoermer-Verlet. The energy equation takes the force loop's pairwise work at the predicted
// end velocity v* (as Phantom's leapfrog does), so kinetic + internal energy is conserved to
// O(dt^2) without a first-order drift. a_n, de/dt_n and the boundary power (rates_n_) are
// carried to the next step and checkpointed.
//
// Formulation (documented choices):
//  - Gather: each particle sums over its own neighbours, no atomics, fixed summation order
//    (neighbour lists sorted by index, pairs beyond the support skipped), so results do not
//    depend on the thread count or on when the lists were rebuilt.
//  - Pairs use the mean smoothing length h_ij = (h_i + h_j) / 2; the search radius uses the
//    largest h, so lists are symmetric and pair terms exactly antisymmetric.
//  - Momentum: a_i = sum_j m_j (S_i + S_j) / (eta_i eta_j) . grad W_ij, with S = w sigma the
//    planar stress and eta = w rho (w = 2 pi r in RZ, 1 otherwise; in RZ the weights are taken
//    row by row from the pair, G::pair_stress in geometry.hpp). The symmetric
//    (sigma_i + sigma_j) / (rho_i rho_j) form (rather than sigma/rho^2) keeps the force across a
//    contact between materials of density ratio 4 and more (copper on glass) bounded by the
//    smaller density's stress; with the continuity equation below the interface density is
//    never smeared (tests/sph/test_contact.cpp: copper on glass, 1D, contact stress within
//    0.5% of the exact impedance match). Momentum is conserved to round-off (pair terms
//    antisymmetric) in 1D, 2D, 3D, and axially in RZ (the axis ghosts' axial pair forces
//    cancel in mirror pairs: tests/sph/test_rz_axis.cpp).
//  - Continuity: drho_i/dt = -rho_i tr(grad v), with the uncorrected in-plane gradient
//    sum_j (m_j/eta_j) (v_j - v_i) grad W_ij (+ v_r/r in RZ); exact for uniform flow.
//  - Energy: de_i/dt = sigma_i : grad v_i / rho_i in the pairwise form that makes
//    kinetic + internal energy exactly conserved with the momentum equation, plus the viscous
//    heating 1/2 sum m_j Pi_ij v_ij.grad W_ij and the matching artificial-stress term.
//  - Artificial stress weight capped at 1/epsilon (equations.hpp); contact pressure between
//    particles of different bodies closer than 0.6 dx (contact.hpp), energy paired the same way.
//  - Numerics::corrected_momentum (off by default): the pair term uses S_i C_i + S_j C_j with
//    C = M^-T of the kernel-gradient correction, and the energy sigma_i : (corrected grad v),
//    i.e. the force is the adjoint of the corrected strain rate (Bonet & Lok 1999); momentum
//    stays exactly conserved, angular momentum only approximately. Ghost rows take the mirror
//    image R C R of their source's C.
//  - In general the corrected gradient is grad v_i = sum_j (v_j - v_i) (x) V_j g_ij, and the
//    force its adjoint, a_i = sum_j m_j (S_i g_ij - S_j g_ji) / (eta_i eta_j): linear
//    correction g_ij = C_i grad W_ij (g_ji = -C_j grad W_ij); quadratic (MLS,
//    Numerics::gradient_order) g_ij = W_ij B_i P((x_j - x_i) / h_i) / h_i, with P the Taylor
//    monomials and B_i the first D rows of the inverse moment matrix (quadratic_weight).
//  - Strain rate and spin for the material laws: the velocity gradient with the kernel-gradient
//    correction (Randles & Libersky 1996) when enabled, exact for linear velocity fields.
//  - Boundaries: planes (rigid frictionless walls, symmetry planes, the RZ axis) are mirrors
//    with reflected ghosts. Symmetry planes and the axis are bilateral (they hold tension, as
//    the mirrored half does). A rigid wall only pushes: a particle is in contact with it while
//    it moves toward the wall or presses on it (normal stress n.sigma.n < 0), and a pair of a
//    particle and a wall ghost takes part in the sums only if both the particle and the
//    ghost's source are in contact; otherwise the particle sees a free surface there, so a
//    body leaves the wall instead of being pulled back by its own mirror image
//    (tests/sph/test_wall.cpp). The work of ghost pairs and of fixed particles on the system is
//    accumulated into Totals::boundary_work.
#pragma once

#include <omp.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "material/errors.hpp"
#include "sph/balanced_slices.hpp"
#include "sph/contact.hpp"
#include "sph/equations.hpp"
#include "sph/fields.hpp"
#include "sph/geometry.hpp"
#include "sph/kernels.hpp"
#include "sph/neighbours.hpp"
#include "sph/pair_block.hpp"
#include "sph/reductions.hpp"
#include "sph/row_extremum.hpp"
#include "sph/solver_core.hpp"

namespace sphimpact::sph {

// Named constants of the time-step votes and health checks.
constexpr double kAccelerationFactor = 0.25;        // dt <= f sqrt(h / |a|)
constexpr double kMaxDamageIncrement = 0.05;        // |dc| per step
constexpr double kDamageVoteFloorOfCfl = 0.2;       // damage vote >= f * CFL vote
constexpr double kMaxDtGrowth = 1.25;               // dt <= f * previous dt
constexpr std::size_t kMaxNeighbours = 5000;        // more means the particles have collapsed
constexpr double kMinCorrectionDeterminant = 1e-3;  // below: gradient correction skipped
// Smallest over largest pivot of the quadratic (MLS) moment matrix's LDL^T below which a row
// falls back to the linear correction. The matrix is built from offsets scaled by h, so a full
// or a half (free surface) support gives ~1e-2; collinear or very few neighbours give ~0.
constexpr double kMinQuadraticPivotRatio = 1e-6;
constexpr std::size_t kMinParallelParticles =
    1024;  // smaller runs: threads cost more than they save
// Ghost refresh: a ghost copies ~30 fields from a source row that another thread's slice
// wrote, so one thread alone pays the transfers; on 2 threads at 644 ghosts (glass RZ, 1e4
// particles, 187 refreshes) 7.4 ms serial against 4.9 ms parallel (4.8 ms on 1 thread).
constexpr std::size_t kMinParallelGhosts = 128;
// A particle is quiet when |v| <= f c and |p|, |s_ij| <= f rho c^2 (c its sound speed, so f
// is a strain). 0 would ask for exact rest, but the SPH sums carry every disturbance one
// kernel support per stage, ~13 times faster than the sound speed at CFL 0.3, as values like
// 1e-160 Pa: exact rest is gone from the whole glass block within 0.4 us. f = 1e-20 lies far
// below what the double state can resolve on top of any wave (2^-53 ~ 1e-16 of a strain of
// 1e-4 is 1e-20), so the skipped values are lost in round-off once a wave arrives. Measured on
// the glass scene at 22316 particles (2026-12-22): at 0.75 us the largest difference is 3.4e-16
// of each field's largest value, and both runs take the same 237 steps (to 1.05 us); then a
// damage-rate limit on dt falls one step apart, and from there the runs differ by the time
// discretisation's own error (~1e-2 at the damage front), as a change of the CFL number by 1e-13
// does within 0.75 us. f = 1e-16 would be 2.47 s against 2.68 s over the first 2 us, but already
// differs by 1.5e-2 at 0.75 us: not the same run.
constexpr double kQuietFraction = 1e-20;
// A row's quiet class (GeometrySolver::quiet_row): stirred; quiet at rest; quiet in rigid
// motion (unstressed and moving, |v| > f c: a projectile in flight ahead of its own wave; the
// leapfrog only, and in RZ only along the axis, as radial motion strains the hoop).
constexpr std::uint8_t kStirred = 0, kAtRest = 1, kMoving = 2;
constexpr int kMaterialChunk = 256;         // particles per dynamic chunk of the material update
constexpr int kDormantScatterChunk = 1024;  // rows per dynamic chunk of find_dormant's scatter
constexpr int kRowChunk = 1024;  // rows per dynamic chunk of the per-row terms that skip rows

// A mirror plane: rigid wall, symmetry plane or the RZ axis.
template <int D>
struct Plane {
  Eigen::Matrix<double, D, 1> point, normal;  // unit normal into the material
  std::string name;
  bool unilateral = false;  // rigid wall: pushes, never pulls (ghosts off when not in contact)
};

// The start-of-step copy: the fields a step writes (every field but mass, material, body, id,
// kind and reference_position), copied on the threads when `parallel`.
Particles copy_on_threads(const Particles& p, bool parallel);
// Fields no stage of a step writes (mass, material, body, id, kind, reference position): the
// start-of-step copy leaves them out.
bool constant_in_a_step(const FieldDesc& d);

template <class G>
class GeometrySolver final : public SolverCore {
 public:
  static constexpr int D = G::D;
  using Vec = typename G::Vec;
  using Mat = typename G::Mat;

  GeometrySolver(SolverSetup setup, Particles particles, const Solver::Clock* restoring,
                 const Solver::Carried* carried);

  StepReport step(double dt_cap) override;
  DtVote next_dt() const override;
  std::size_t dormant_particles() const override { return last_dormant_; }
  const Particles& particles() const override {
    if (ghosts_behind_) const_cast<GeometrySolver*>(this)->refresh_ghosts();  // a cache
    return p_;
  }
  Particles& mutable_particles() override {
    if (ghosts_behind_) refresh_ghosts();
    rates_valid_ = false;
    start_current_ = false;
    extrema_kept_ = false;
    rows_written_.clear();
    all_rows_healthy_ = false;
    return p_;
  }
  void release_scratch() override {
    start_ = Particles{};
    start_current_ = false;
  }
  const SolverSetup& setup() const override { return setup_; }
  Totals totals() const override;
  std::map<std::string, double> stage_seconds() const override { return timers_; }
  Solver::Clock clock() const override { return clock_; }
  Solver::Carried carried() const override;

 private:
  // Time derivatives of one stage state, per owned particle.
  struct Rates {
    std::vector<double> dxdt, dvdt, drhodt, dedt, dhdt, boundary_power;
    // Corrected velocity gradient (strain rate and spin), stored compactly (memory budget):
    // the D x D in-plane block, plus the hoop component v_r / r in RZ; zero elsewhere.
    static constexpr int kGradSize = D * D + (G::axisymmetric ? 1 : 0);
    std::vector<double> grad_v;
    // Strain rate (symmetric part) and spin (antisymmetric part) of the stored gradient, element
    // by element from the stored values: built as a Mat3 and then split by Eigen expressions,
    // the split's loads waited on the zeroing stores of that Mat3 (3% of the glass RZ run).
    void strain_rate_and_spin(std::size_t i, Mat3& rate, Mat3& spin) const {
      const double* g = grad_v.data() + i * kGradSize;
      rate.setZero();
      spin.setZero();
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b) {
          rate(a, b) = 0.5 * (g[a * D + b] + g[b * D + a]);
          spin(a, b) = 0.5 * (g[a * D + b] - g[b * D + a]);
        }
      if constexpr (G::axisymmetric) rate(2, 2) = 0.5 * (g[D * D] + g[D * D]);
    }
    void set_velocity_gradient(std::size_t i, const Mat3& full) {
      double* g = grad_v.data() + i * kGradSize;
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
          g[a * D + b] = full(a, b);
      if constexpr (G::axisymmetric) g[D * D] = full(2, 2);
    }
    std::vector<double> balsara;
    std::size_t max_neighbours = 0, max_neighbours_at = 0;
    // Dormant particles (find_dormant): quiet = the particle's own state is unstressed and at
    // rest or in rigid motion (quiet_row's class); dormant = quiet, every listed neighbour quiet
    // in the same way (at rest; or moving with it: moves_with), and quiet at the start of the
    // step. A dormant particle's rates are exactly zero but dx/dt = v, and its state is the
    // start state but x, so sums, forces and the material law are skipped; `active` lists the
    // others, ascending, `moving` the dormant rows in rigid motion, ascending (the leapfrog
    // drifts them).
    std::vector<std::uint8_t> quiet, dormant;
    std::vector<std::uint32_t> active, moving;
    std::size_t n_dormant = 0;
    // The active list of the previous evaluation into these rates: the only rows whose entries
    // can be non-zero before sums() and forces() write the active rows again.
    std::vector<std::uint32_t> written;
    // Zero rates for the dormant rows (after find_dormant): rows dormant before as well are
    // zero already, so only rows written before and dormant now are cleared, a cost that
    // follows the active rows rather than all rows. Active rows are overwritten by sums() and
    // forces() (dhdt and balsara exist only where used: with_dhdt, with_balsara).
    // No row dormant or quiet: every one of the n owned rows active.
    void set_all_active(std::size_t n) {
      quiet.assign(n, 0);
      dormant.assign(n, 0);
      moving.clear();
      active.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        active[i] = std::uint32_t(i);
      n_dormant = 0;
    }
    void reset(std::size_t n) {
      if (dxdt.size() != n * D) return resize(n);
      for (const std::uint32_t i : written) {
        if (!dormant[i]) continue;
        std::fill_n(dxdt.begin() + std::ptrdiff_t(i * D), D, 0.0);
        std::fill_n(dvdt.begin() + std::ptrdiff_t(i * D), D, 0.0);
        drhodt[i] = dedt[i] = boundary_power[i] = 0.0;
        if (with_dhdt) dhdt[i] = 0.0;
        std::fill_n(grad_v.begin() + std::ptrdiff_t(i * kGradSize), kGradSize, 0.0);
      }
    }
    // dhdt and balsara only where the numerics use them (8 B per particle and set each, of a 2D
    // peak memory budget of 1 KB per particle): empty otherwise.
    bool with_dhdt = true, with_balsara = true;
    void resize(std::size_t n) {
      dxdt.assign(n * D, 0.0);
      dvdt.assign(n * D, 0.0);
      drhodt.assign(n, 0.0);
      dedt.assign(n, 0.0);
      dhdt.assign(with_dhdt ? n : 0, 0.0);
      boundary_power.assign(n, 0.0);
      grad_v.assign(n * kGradSize, 0.0);
      balsara.assign(with_balsara ? n : 0, 1.0);
    }
  };

  // Raw views of the particle fields, taken after any resize.
  struct View {
    double* X = nullptr;
    double *x, *v, *m, *rho, *h, *e, *p, *cs, *T, *s = nullptr, *c = nullptr, *dc = nullptr,
                                                  *q = nullptr, *S = nullptr, *eps_p = nullptr;
    std::int64_t *material, *kind, *id, *body;

    // Scatters a law's result into particle i's fields (only those the scene allocated).
    void store(std::size_t i, const material::PointState& st) const {
      e[i] = st.e;
      p[i] = st.p;
      cs[i] = st.sound_speed;
      T[i] = st.T;
      if (s) tensor_to6(st.s, s + 6 * i);
      if (c) c[i] = st.c, dc[i] = st.damage_rate, q[i] = st.q;
      if (S) S[i] = st.S;
      if (eps_p) eps_p[i] = st.eps_p;
    }
  };
  View view();

  class StageTimer {
   public:
    StageTimer(std::map<std::string, double>& t, const char* name)
        : t_(t), name_(name), start_(std::chrono::steady_clock::now()) {}
    ~StageTimer() {
      t_[name_] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    }

   private:
    std::map<std::string, double>& t_;
    const char* name_;
    std::chrono::steady_clock::time_point start_;
  };

  // Construction.
  void check_and_register_fields();
  void set_up_planes();
  void initialise_material_state();

  // The stages.
  // start_quiet: as find_dormant's.
  void compute_rates(Rates& r, const std::uint8_t* start_quiet);
  bool dormancy_applies() const;
  // start_quiet: the quiet flags of the step's start state (null: r is of the start state).
  void find_dormant(Rates& r, const std::uint8_t* start_quiet);
  // Row j's quiet class: kStirred, kAtRest or kMoving.
  std::uint8_t quiet_row(const View& w, std::size_t j) const;
  // Stores row j's quiet class c (from quiet_row) and marks the rows a change lets the scatter
  // wake through: j itself, and j's listed neighbours when j came nearer rest (stirred to quiet,
  // or moving to at rest), as then they can wake j. Lists must be current.
  void set_quiet_class(std::size_t j, std::uint8_t c);
  // Rigid motion (leapfrog only: its drift and kick give a dormant row x + dt v and the same v,
  // as computing it would; the midpoint schemes advance x from dx/dt, which sums() writes).
  bool moving_dormancy() const { return leapfrog(); }
  // Row j, listed by the moving quiet row i, moves with it: quiet in rigid motion, of the same
  // body, with the same velocity to kQuietFraction c_i. Then every pair term of i is a product
  // with a (near) zero velocity difference or stress, as between rows at rest; a pair of two
  // bodies (contact) or with a row at rest is computed.
  bool moves_with(const View& w, std::size_t i, std::size_t j) const {
    if (quiet_rows_[j] != kMoving || w.body[j] != w.body[i]) return false;
    const double v_tol = kQuietFraction * w.cs[i];
    for (std::size_t k = 0; k < std::size_t(D); ++k)
      if (std::abs(w.v[j * D + k] - w.v[i * D + k]) > v_tol) return false;
    return true;
  }
  // Rebuilds r.active and r.moving from r.dormant and the quiet classes; counts r.n_dormant.
  void list_active_and_moving(Rates& r);
  // The scatter of the dormancy tests: each owned row j not at rest (of those flagged in
  // `only`, or of all with nullptr) wakes the listed owned rows that cannot stay dormant
  // beside it: every one not stirred if j is stirred, those at rest if j moves (a moving row
  // beside it tests its own whole list). Rows whose last scan woke none are skipped while
  // may_wake_ says nothing has changed. The lists of owned pairs are symmetric, so this equals
  // each row reading its owned neighbours.
  void wake_listed_neighbours(Rates& r, const std::uint8_t* only);
  // The gather of the dormancy tests, for a dormant candidate i: not stirred, and if moving,
  // every listed row moves with it; if at rest, every listed row is at rest, of the whole
  // list (whole_list) or of its ghost neighbours only (which sort last), when the scatter has
  // covered the owned ones.
  bool stays_dormant(const View& w, std::size_t i, bool whole_list) const {
    if (quiet_rows_[i] == kStirred) return false;
    const auto list = nl_.of(i);
    if (quiet_rows_[i] == kMoving)
      return std::all_of(list.begin(), list.end(),
                         [&](std::uint32_t j) { return moves_with(w, i, j); });
    for (auto j = list.rbegin(); j != list.rend() && (whole_list || *j >= n_owned_); ++j)
      if (quiet_rows_[*j] != kAtRest) return false;
    return true;
  }
  void prepare_neighbours();
  void make_ghosts(double reach);
  void refresh_ghosts();
  bool in_contact(std::size_t i, const Plane<D>& pl, const View& w) const;
  // A pair (i, j) takes part in the sums unless j is the ghost, across a rigid wall, of a
  // particle not in contact with it, or i itself is not in contact with that wall: a wall acts
  // only between particles that both press on it (or approach it).
  bool inactive_pair(std::size_t i, std::size_t j, const View& w) const {
    if (j < n_owned_) return false;
    const std::size_t g = j - n_owned_;
    if (!ghost_active_[g]) return true;
    const auto& pl = planes_[std::size_t(ghost_plane_[g])];
    return pl.unilateral && !in_contact(i, pl, w);
  }
  // A pair (i, j) of the kernel sums: within the support of h_ij, not i itself, not cut by a
  // wall. The one acceptance rule of sums() and forces(); fills the pair's geometry.
  struct Pair {
    Vec xij, grad;                             // x_i - x_j, and grad_i W_ij
    double r2 = 0.0, hij = 0.0, factor = 0.0;  // |x_ij|^2, mean h, grad W = factor x_ij
    // q = |x_ij| / h_ij where the walk had it (ListedBlock::accept), else negative.
    double known_q = -1.0;
    // |x_ij| and q, recomputed where needed (the same operations as in interacting() and the
    // blocks' acceptance, so the same bits): the force loop needs them only for the rare
    // artificial-stress and contact pairs.
    double r() const { return std::sqrt(r2); }
    double q() const { return known_q >= 0.0 ? known_q : Kernel::q(r(), hij); }
  };
  // K: the kernel profile (KernelProfile), chosen once per loop.
  template <class K>
  bool interacting(std::size_t i, std::uint32_t j, const Eigen::Map<const Vec>& xi, double hi,
                   const View& w, Pair& pair) const {
    if (inactive_pair(i, j, w)) return false;
    pair.xij = xi - Eigen::Map<const Vec>(w.x + j * D);
    pair.r2 = pair.xij.squaredNorm();
    pair.hij = 0.5 * (hi + w.h[j]);
    const double support = kKernelSupport * pair.hij;
    if (pair.r2 >= support * support || pair.r2 == 0.0) return false;
    pair.factor = K::gradient_factor(pair.r(), pair.hij);
    pair.grad = pair.factor * pair.xij;
    return true;
  }

  // Interacting pairs kept by sums() for forces() of the same stage (G::keeps_pair_kernels):
  // positions, h and the wall contact flags do not change between the two loops, so the pairs
  // and their kernel gradients are the same. Row i's pairs fill the slots of its neighbour-list
  // range from the start, in list order; kept_count_[i] of them.
  std::vector<std::uint32_t> kept_j_, kept_count_;
  std::vector<double> kept_factor_;
  std::size_t kept_slot(std::size_t i) const {
    return std::size_t(nl_.of(i).data() - nl_.of(0).data());
  }
  void size_kept_pairs() {
    if constexpr (!G::keeps_pair_kernels) return;
    if (n_owned_ == 0) return;
    const std::size_t slots = kept_slot(n_owned_ - 1) + nl_.count(n_owned_ - 1);
    // Grown with 1/16 headroom and without copying: a rebuilt list lays its rows out anew, so
    // the kept pairs of the old layout are of no use (sums() writes every slot forces() reads),
    // and growing by resize() copied them and doubled the buffers (memmove and memset were 5%
    // of a 20-step 3D run at 1e5 particles).
    if (kept_j_.size() < slots) {
      const std::size_t room = slots + slots / 16;
      std::vector<std::uint32_t>().swap(kept_j_);
      std::vector<double>().swap(kept_factor_);
      kept_j_.resize(room);
      kept_factor_.resize(room);
    }
    kept_count_.resize(n_owned_);
  }
  // Walks the interacting pairs of active row i in list order: the pairs sums() kept when
  // G::keeps_pair_kernels (x_ij recomputed by the same operations, so the same bits), else the
  // listed pairs, taken in blocks accepted by interacting()'s rule in one vectorised loop
  // (ListedBlock, the same bits). A cursor rather than a callback, so the force loop's body
  // stays inline in its loop (as a lambda it was not inlined: ~170 instructions per call).
  template <class K>
  class PairWalk {
   public:
    PairWalk(const GeometrySolver& s, std::size_t i, const Eigen::Map<const Vec>& xi, double hi,
             const View& w)
        : s_(s), w_(w), xi_(xi), hi_(hi), i_(i) {
      if constexpr (G::keeps_pair_kernels) {
        k_ = s.kept_slot(i);
        end_ = k_ + s.kept_count_[i];
      } else {
        list_ = s.nl_.of(i).data();
        end_ = s.nl_.count(i);
      }
    }
    [[gnu::always_inline]] bool next(std::uint32_t& j, Pair& pair) {
      if constexpr (G::keeps_pair_kernels) {
        if (k_ == end_) return false;
        j = s_.kept_j_[k_];
        pair.xij = xi_ - Eigen::Map<const Vec>(w_.x + j * D);
        pair.r2 = pair.xij.squaredNorm();
        pair.hij = 0.5 * (hi_ + w_.h[j]);
        pair.factor = s_.kept_factor_[k_++];
        pair.grad = pair.factor * pair.xij;
        return true;
      } else {
        for (;;) {
          for (; b_ < block_.n; ++b_) {
            if (block_.live[b_] == 0.0) continue;
            j = block_.j[b_];
            for (int d = 0; d < D; ++d)
              pair.xij[d] = block_.x[d][b_];
            pair.r2 = block_.r2[b_];
            pair.hij = block_.h[b_];
            pair.factor = block_.factor[b_];
            pair.known_q = block_.q[b_];
            pair.grad = pair.factor * pair.xij;
            ++b_;
            return true;
          }
          if (k_ == end_) return false;
          refill();
        }
      }
    }

   private:
    // The next block of listed pairs, gathered and accepted.
    void refill() {
      const std::size_t listed = std::min(kPairBlock, end_ - k_);
      block_.gather(list_ + k_, listed, w_.x, w_.h,
                    [&](std::uint32_t j) { return s_.inactive_pair(i_, j, w_); });
      k_ += listed;
      block_.pad(hi_);
      block_.template accept<K>(xi_, hi_);
      b_ = 0;
    }

    const GeometrySolver& s_;
    const View& w_;
    const Eigen::Map<const Vec>& xi_;
    double hi_;
    std::size_t i_, k_ = 0, end_ = 0, b_ = 0;
    const std::uint32_t* list_ = nullptr;
    struct NoBlock {};
    std::conditional_t<G::keeps_pair_kernels, NoBlock, ListedBlock<D>> block_;
  };

  // The quadratic (MLS) gradient of a row: grad v = sum_j (v_j - v_i) (x) V_j g_ij, and
  // g_ij = W_ij Q B P(Q^T d / h) / h for the offset d = x_j - x_i of neighbour j. B: the first D
  // rows of the inverse moment matrix of the row (of its source for a ghost); Q: I for owned
  // rows, the product of the mirrors for ghosts (the mirror image of the source's operator).
  static constexpr int kTaylor = G::kTaylorTerms;
  using TaylorVec = typename G::TaylorVec;
  using TaylorMat = Eigen::Matrix<double, kTaylor, kTaylor>;
  using GradientRows = Eigen::Matrix<double, D, kTaylor>;
  struct QuadraticRow {
    GradientRows B = GradientRows::Zero();
    Mat frame = Mat::Identity();
    double h = 1.0;
    bool valid = false;  // false: the row uses the linear correction (correction_)
  };
  // g_ij of a row for the neighbour offset d = x_nb - x_row, kernel value w = W(|d|, h_ij).
  Vec quadratic_weight(const QuadraticRow& q, const Vec& d, double w) const {
    const double inv_h = 1.0 / q.h;
    const Vec local = q.frame.transpose() * d * inv_h;
    return (w * inv_h) * (q.frame * (q.B * G::taylor_basis(local)));
  }
  bool quadratic_gradient() const {
    return setup_.numerics.kernel_gradient_correction &&
           setup_.numerics.gradient_order == GradientOrder::kQuadratic;
  }
  // The force loop weighs pairs with the rows' corrected kernel gradients.
  bool corrected_forces() const {
    return setup_.numerics.corrected_momentum && setup_.numerics.kernel_gradient_correction;
  }

  void sums(Rates& r);
  template <class K>
  void sum_rows(Rates& r, const View& w);
  void forces(Rates& r);
  // What the force loop adds besides the stress and viscosity terms, decided once per stage.
  struct ForceTerms {
    bool art_stress, corrected, quadratic, switched_viscosity, several_bodies, stiff_hourglass;
    double inv_shape_dp;     // 1 / shape(dx / h): the artificial stress weight's reference
    int n_whole;             // whole_exponent(artificial_stress_n)
    double art_stress_cap;   // 1 / artificial_stress: the weight's cap
    double off_axis_radius;  // RZ: rows beyond it have all pairs off the axis (geometry.hpp)
  };
  // Which rare terms a force loop instantiation tests for per pair, chosen once per stage:
  // none (kPlain: one body, no artificial stress, no corrected gradients or hourglass control),
  // the artificial stress and contact only (kTensileContact: the brittle impact scenes), or all.
  enum class ForcePath { kPlain, kTensileContact, kFull };
  template <class K, ForcePath Path>
  void force_rows(Rates& r, const View& w, const ForceTerms& terms);
  void density_by_summation();
  void advance(const Particles& start, const Rates& r, double tau,
               const std::vector<std::uint32_t>& rows);
  void material_update(const Particles& start, const Rates& r, double tau);
  void keep_start_state(const Particles& start, const Rates& r);
  void health_check(const Rates& r, const std::vector<std::uint32_t>& changed);
  // The owned rows either stage of this step wrote (the predictor's rows and the evaluation's
  // active list, ascending): every other row is dormant in both and keeps its start state.
  void list_changed_rows(const std::vector<std::uint32_t>& predictor_rows);
  std::vector<DtVote> votes(const Rates& r) const;

  double h_max() const;
  double ring_weight(const double* x) const { return G::ring_weight(Eigen::Map<const Vec>(x)); }
  std::string who(std::size_t i) const;

  SolverSetup setup_;
  Particles p_;
  Kernel kernel_;
  NeighbourList<D> nl_;
  // Of the owned rows' lists, counted when they change (prepare_neighbours) rather than at
  // every evaluation and step: the longest (first such row) and the empty ones.
  struct ListCounts {
    std::size_t most = 0, most_at = 0, empty = 0;
  } list_counts_;
  std::vector<Plane<D>> planes_;
  std::vector<std::uint32_t> ghost_source_;
  std::vector<int> ghost_plane_;
  std::vector<char> ghost_active_;  // per ghost row: 0 = wall ghost of a particle not in contact
  // The ghost rows lag the owned rows: a step's last writes (the corrector, the final kick) are
  // mirrored by the next evaluation's refresh, or when a caller reads the particles. Nothing in
  // between reads a ghost row (the votes, the start copy's use and the health check take owned
  // rows), and a refresh per step was 0.5% of the glass run's first microseconds.
  bool ghosts_behind_ = false;
  std::vector<std::vector<std::size_t>> members_;  // owned particles of each material
  // The rows per thread of the row loops whose rows cost unequal time (for_balanced_rows).
  BalancedSlices sum_slices_, force_slices_, material_slices_;
  Solver::Clock clock_;
  std::map<std::string, double> timers_;
  Rates rates_n_, rates_h_;  // lagged-midpoint: rates_h_ only (rates_n_ stays empty)
  // Midpoint: rates_n_ belong to the present state. Lagged-midpoint: rates_h_ may drive the
  // next predictor (of the last step's half state, or of the present state if rates_at_start_).
  bool rates_valid_ = false;
  bool rates_at_start_ = false;
  bool lagged() const { return setup_.numerics.integrator == Integrator::kLaggedMidpoint; }
  bool leapfrog() const { return setup_.numerics.integrator == Integrator::kLeapfrog; }
  // Leapfrog (sph/leapfrog.cpp): rates_n_ hold the last evaluation's a, de/dt and boundary
  // power (the next step's first kick); rates_h_ are the evaluation's scratch.
  StepReport step_leapfrog(double dt_cap);
  void leapfrog_drift(const Particles& start, double dt);
  void leapfrog_evaluation(const Particles& start, double dt);
  // rows: the rows either evaluation of the step computed (changed_rows_).
  void leapfrog_kick(const Particles& start, double dt, const std::vector<std::uint32_t>& rows);
  void keep_xsph_term(Rates& r);
  void wake_for_forces(Rates& r);
  // eta = rho w, m / eta and 1 / eta of every row from its present density (sums(); again
  // before the leapfrog's forces, after the material update changed rho).
  void update_row_weights();
  // The start-of-step copy (the integrator's state_n, also the rollback copy), timed as
  // "integrate", kept from step to step. The leapfrog copies again only the rows the last step
  // changed (changed_rows_; a dormant row is not written) and the ghost rows: the whole copy
  // was ~4% of the glass run's first microseconds, where most rows sleep. The midpoint schemes
  // (every_row) copy every row, into the kept arrays: a fresh copy each step faulted in ~80 MB
  // of new pages a step at 1e5 particles, on one thread per field. start_current_ false (at
  // first, after mutable_particles()): a new copy.
  Particles start_;
  bool start_current_ = false;
  const Particles& kept_start_copy(bool every_row = false);
  // Lagged-midpoint: the quiet flags of the step's start state, which find_dormant needs for
  // the evaluation at the half state (the midpoint scheme has them in rates_n_.quiet).
  std::vector<std::uint8_t> start_quiet_;
  void list_start_quiet();
  // The corrector's material update: the rows the predictor wrote (keep_start_state).
  const std::vector<std::uint32_t>* predictor_rows_ = nullptr;
  void restore_carried(const Solver::Carried& carried);
  StepReport step_lagged(double dt_cap);
  // Shared by step() and step_lagged(): the report with the limiting vote or the caller's cap;
  // the error of a dt below dt_min (thrown after the rollback); the bookkeeping of an accepted
  // step.
  StepReport limited_by(const DtVote& vote, double dt_cap) const;
  RunError collapse_error(double dt, const StepReport& report) const;
  // The health check of the end state and the step-rejection test: why the step is rejected
  // (empty when accepted); throws once the step was halved kMaxStepRejections times.
  std::string checked_end_state(const Particles& start, double dt, const StepReport& report);
  // `boundary_power`: the power of the ghost pairs and fixed particles over the step, summed.
  void finish_step(StepReport& report, double dt, double boundary_power);
  double summed_boundary_power(const Rates& r) const;
  std::size_t n_owned_ = 0;
  unsigned needs_ = 0;
  // Per-row scratch of the force stage (ghosts included).
  std::vector<Mat> stress_;  // in-plane block of sigma; the pair weighs it (G::pair_stress)
  std::vector<Mat> planar_art_stress_;
  std::vector<std::uint8_t> tensile_rows_;  // per row: planar_art_stress_ is not zero
  // C = M^-T of the kernel-gradient correction (I where not used); empty unless the force loop
  // reads it (corrected_forces).
  std::vector<Mat> correction_;
  std::vector<Mat> reference_gradient_;  // corrected grad_x X per row (stiffness hourglass)
  std::vector<QuadraticRow> quadratic_;  // per row, with Numerics::gradient_order quadratic
  std::vector<double> eta_;
  std::vector<double> volume_, inv_eta_, ring_w_;  // per row: m / eta, 1 / eta, ring weight
  std::vector<double> balsara_rows_;               // per row; ghosts take their source's
  std::vector<std::uint8_t> quiet_rows_;           // per row (find_dormant)
  // Per owned row, for the dormancy scatter: 0 when the row's last scan found no listed row it
  // could wake and nothing since can have changed that (set_quiet_class); empty: scan all.
  std::vector<std::uint8_t> may_wake_;
  std::size_t last_dormant_ = 0;             // dormant owned particles, last evaluation
  std::vector<std::uint32_t> changed_rows_;  // list_changed_rows()
  std::vector<std::uint32_t> drifted_rows_;  // leapfrog: active and moving rows of rates_n_
  // Every owned row has passed the health check in its present state (set by a full check;
  // cleared when the caller may have changed particles): later checks need only the rows a
  // step changed.
  bool all_rows_healthy_ = false;
  // Per owned row: written (advance(), the material law, a rollback or the caller) since the
  // last rate evaluation. Rows not written keep their quiet flag and force-stage terms, so a
  // dormant row costs a byte test there; empty: every row counts as written.
  std::vector<std::uint8_t> rows_written_;

  // ---- Step acceptance (stress suite, issue #7) ----
  // After the corrector a step is checked against what one explicit step can carry; if it
  // overshot, the start state is restored, dt halved and the step retried. The CFL vote of
  // the start state bounds every normal step, so normal steps are rejected only when the
  // signal speed rose by kMaxCflOvershoot within the step; a step forced past the CFL limit
  // (Solver::step_forced) is caught by the same test.
  // dt may exceed the CFL vote of the end state by this factor: cfl = 0.3 keeps a margin of
  // about 2 to the midpoint scheme's limit, so 1.5 is still stable, 2 is not trusted. The
  // lagged-midpoint scheme's limit is about half the midpoint's on weakly damped modes
  // (docs/solver.md), so this test does not protect it: its growth is slow, not a jump in a step.
  static constexpr double kMaxCflOvershoot = 1.5;
  // |rho_n+1 / rho_n - 1| per step: a shock spreads over 3-4 particles, so even a 5 km/s
  // impact compresses a particle by a few percent per CFL step; 10% means the step outran it.
  static constexpr double kMaxDensityChange = 0.1;
  // |v_n+1 - v_n| over the largest signal speed c + |v| of the start state.
  static constexpr double kMaxVelocityChangeOfSignal = 0.5;
  static constexpr int kMaxStepRejections = 8;  // halvings of one step: dt / 256 at most
  // A negative dt_cap passed to step() by Solver::step_forced(): take -dt_cap, ignore votes.
  static constexpr double kForcedStepSign = -1.0;

  // The CFL limit cfl h / (c + |v|) and the signal speed c + |v| of row i, from h, c and v.
  double cfl_limit(const double* h, const double* cs, const double* v, std::size_t i) const {
    return setup_.numerics.cfl * h[i] / (cs[i] + Eigen::Map<const Vec>(v + i * D).norm());
  }
  static double signal_speed(const double* cs, const double* v, std::size_t i) {
    return cs[i] + Eigen::Map<const Vec>(v + i * D).norm();
  }
  // The leapfrog with dormant rows writes only changed_rows_ in a step (a dormant row is not
  // written at all), so the reductions over every row that the step acceptance and the next
  // dt take (4-5% of the glass run's first microseconds as full passes) are kept per row
  // (RowExtremum) and only the changed rows visited: cfl_limits_ holds cfl_limit() of the
  // present state (after an accepted step: of its end state), signal_speeds_ signal_speed() of
  // the state at the start of the last step checked, except for the rows in signal_stale_rows_
  // (the rows that step changed; brought up to date from the next step's start copy).
  // extrema_kept_ false (at first, after a rollback, mutable_particles() or a step that
  // changed most rows): step_rejection() takes the full pass and sets them anew, and votes()
  // takes the full pass.
  mutable RowExtremum cfl_limits_{false}, signal_speeds_{true};
  mutable std::vector<std::uint32_t> signal_stale_rows_;
  mutable bool extrema_kept_ = false;
  // More rows changed than 1 in this many: the full pass, which then costs less.
  static constexpr std::size_t kKeptExtremaRowsShare = 2;
  bool keeps_extrema() const { return leapfrog() && dormancy_applies(); }

  // Why the step just taken over dt from `start` is rejected; empty when it is accepted.
  std::string step_rejection(const Particles& start, double dt) const {
    const double* v0 = start.real("velocity").data();
    const double* rho0 = start.real("rho").data();
    const double* cs0 = start.real("cs").data();
    const double* v = p_.real("velocity").data();
    const double* rho = p_.real("rho").data();
    const double* cs = p_.real("cs").data();
    const double* h = p_.real("h").data();
    const bool threads = n_owned_ >= kMinParallelParticles;
    // The end state's CFL limit (smallest), the start state's signal speed, the density change
    // and the velocity change (largest); the last two are 0 in the rows the step did not change.
    Extremum cfl_end, signal0_at, drho, dv;
    const bool kept = keeps_extrema() && changed_rows_.size() * kKeptExtremaRowsShare <= n_owned_;
    if (!kept) extrema_kept_ = false;
    if (kept && extrema_kept_) {
      for (const std::uint32_t i : signal_stale_rows_)
        signal_speeds_.set(i, signal_speed(cs0, v0, i));
      for (const std::uint32_t i : changed_rows_)
        cfl_limits_.set(i, cfl_limit(h, cs, v, i));
      cfl_end = cfl_limits_.best(1e300);
      signal0_at = signal_speeds_.best(0.0);
      const auto [d_rho, d_v] = extrema<2>(
          changed_rows_.size(), {0.0, 0.0}, {true, true}, threads,
          [&](std::size_t k, std::array<double, 2>& out) {
            const std::size_t i = changed_rows_[k];
            out[0] = std::abs(rho[i] / rho0[i] - 1.0);
            out[1] = (Eigen::Map<const Vec>(v + i * D) - Eigen::Map<const Vec>(v0 + i * D)).norm();
          });
      // Row 0 when no row beats the initial 0, as the full pass gives.
      drho = {d_rho.value, d_rho.value > 0.0 ? changed_rows_[d_rho.at] : 0};
      dv = {d_v.value, d_v.value > 0.0 ? changed_rows_[d_v.at] : 0};
    } else {
      // One pass.
      const auto all = extrema<4>(
          n_owned_, {1e300, 0.0, 0.0, 0.0}, {false, true, true, true}, threads,
          [&](std::size_t i, std::array<double, 4>& out) {
            out[0] = cfl_limit(h, cs, v, i);
            out[1] = signal_speed(cs0, v0, i);
            out[2] = std::abs(rho[i] / rho0[i] - 1.0);
            out[3] = (Eigen::Map<const Vec>(v + i * D) - Eigen::Map<const Vec>(v0 + i * D)).norm();
          });
      cfl_end = all[0], signal0_at = all[1], drho = all[2], dv = all[3];
      if (kept) {
        cfl_limits_.assign(n_owned_, [&](std::size_t i) { return cfl_limit(h, cs, v, i); });
        signal_speeds_.assign(n_owned_, [&](std::size_t i) { return signal_speed(cs0, v0, i); });
        extrema_kept_ = true;
      }
    }
    std::string rejected = rejection_reason(dt, cfl_end, signal0_at.value, drho, dv);
    // Accepted: the next step brings the signal speeds of the rows changed here up to date.
    // Rejected: the rollback makes the changed rows of cfl_limits_ wrong.
    if (kept && extrema_kept_) {
      if (rejected.empty())
        signal_stale_rows_ = changed_rows_;
      else
        extrema_kept_ = false;
    }
    return rejected;
  }
  std::string rejection_reason(double dt, const Extremum& cfl_end, double signal0,
                               const Extremum& drho, const Extremum& dv) const {
    if (dt > kMaxCflOvershoot * cfl_end.value)
      return fmt::format("dt is {:.3g} x the CFL limit of the end state ({})", dt / cfl_end.value,
                         who(cfl_end.at));
    // Summation density is no time integral: its change at a contact or the first step (the
    // given rho against the sum) does not shrink with dt, so only continuity is checked.
    const bool continuity = setup_.numerics.density == DensityMode::kContinuity;
    if (continuity && drho.value > kMaxDensityChange)
      return fmt::format("density changed by {:.3g} ({})", drho.value, who(drho.at));
    if (dv.value > kMaxVelocityChangeOfSignal * signal0)
      return fmt::format("velocity changed by {:.4g} m/s ({})", dv.value, who(dv.at));
    return {};
  }

  // Puts the particles back to `start` (owned rows); neighbours and ghosts are rebuilt. `start`
  // holds the fields a step writes; the others are unchanged in the owned rows.
  void roll_back(const Particles& start) {
    for (const auto& f : start.real_fields())
      p_.real(f.desc.name) = f.data;
    for (const auto& f : start.int_fields())
      p_.integer(f.desc.name) = f.data;
    rows_written_.clear();
    nl_.invalidate();
    may_wake_.clear();
    ghost_source_.clear();
    ghost_plane_.clear();
    p_.resize(n_owned_);
  }
};

}  // namespace sphimpact::sph

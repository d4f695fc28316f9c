// The SPH solver's stages for a geometry traits type; explicit instantiation for the four
// geometries at the end, and the run-time factory make_solver_core(). See
// geometry_solver.hpp for the formulation.
#include "sph/geometry_solver.hpp"

#include <atomic>
#include <iterator>
#include <limits>
#include <stdexcept>

#include "sph/row_loops.hpp"

namespace sphimpact::sph {

namespace {
template <int D>
using VecT = Eigen::Matrix<double, D, 1>;

bool finite(double v) {
  return std::isfinite(v);
}

}  // namespace

// 40 B per particle, 4% of the 2D peak memory; roll_back() has nothing of them to restore.
bool constant_in_a_step(const FieldDesc& d) {
  static constexpr std::string_view kConstant[] = {"mass", "material", "body",
                                                   "id",   "kind",     "reference_position"};
  return std::find(std::begin(kConstant), std::end(kConstant), d.name) != std::end(kConstant);
}

// What `Particles copy = p` gives for the fields a step writes, with the fields' vectors copied
// on the threads, a field per thread at a time: the start-of-step copy was the largest serial
// part of a 2-thread step (~170 of ~290 serial instructions per particle-step at 1e5 in RZ).
Particles copy_on_threads(const Particles& p, bool parallel) {
  Particles out;
  std::vector<const std::vector<double>*> reals;
  std::vector<const std::vector<std::int64_t>*> ints;
  for (const auto& f : p.real_fields())
    if (!constant_in_a_step(f.desc)) {
      out.add_real(f.desc);  // empty: out has no particles yet
      reals.push_back(&f.data);
    }
  for (const auto& f : p.int_fields())
    if (!constant_in_a_step(f.desc)) {
      out.add_int(f.desc);
      ints.push_back(&f.data);
    }
  const std::size_t n_real = reals.size();
  const std::size_t n_fields = n_real + ints.size();
#pragma omp parallel for schedule(dynamic, 1) if (parallel)
  for (std::size_t k = 0; k < n_fields; ++k) {
    if (k < n_real)
      out.real_fields()[k].data = *reals[k];
    else
      out.int_fields()[k - n_real].data = *ints[k - n_real];
  }
  out.resize(p.size());  // the count only: every field has its size already
  out.set_owned(p.owned());
  return out;
}

// ---------------------------------------------------------------------------------------------
// Construction

template <class G>
GeometrySolver<G>::GeometrySolver(SolverSetup setup, Particles particles,
                                  const Solver::Clock* restoring, const Solver::Carried* carried)
    : setup_(std::move(setup)), p_(std::move(particles)), kernel_(setup_.numerics.kernel, D) {
  for (Rates* r : {&rates_n_, &rates_h_}) {
    r->with_dhdt = setup_.numerics.adaptive_h;
    r->with_balsara = setup_.numerics.balsara || setup_.numerics.viscosity_compression_switch;
  }
  check_and_register_fields();
  set_up_planes();
  if (restoring) {
    clock_ = *restoring;
    if (carried && !carried->empty() && (lagged() || leapfrog())) restore_carried(*carried);
  } else {
    initialise_material_state();
  }
}

template <class G>
void GeometrySolver<G>::check_and_register_fields() {
  const Geometry g = G::geometry();
  auto require_real = [&](const FieldDesc& d) {
    if (!p_.has(d.name) || p_.real(d.name).size() != p_.size() * d.components.size())
      throw InputError("", 0, "particles." + d.name,
                       "the solver needs the field '" + d.name + "' with " +
                           std::to_string(d.components.size()) + " component(s)");
    p_.add_real(d);  // checks the description matches
  };
  auto require_int = [&](const FieldDesc& d) {
    if (!p_.has(d.name) || p_.integer(d.name).size() != p_.size())
      throw InputError("", 0, "particles." + d.name,
                       "the solver needs the integer field '" + d.name + "'");
    p_.add_int(d);
  };
  require_real(fields::position(g));
  require_real(fields::velocity(g));
  require_real(fields::mass());
  require_real(fields::rho());
  require_real(fields::h());
  require_int(fields::material());
  require_int(fields::body());
  require_int(fields::id());
  require_int(fields::kind());

  // Ghost rows of a previous run are dropped; they are regenerated from the owned particles.
  {
    const auto& kind = p_.integer("kind");
    std::size_t n = 0;
    while (n < p_.size() && kind[n] != std::int64_t(ParticleKind::kGhost))
      ++n;
    for (std::size_t i = n; i < p_.size(); ++i)
      if (kind[i] != std::int64_t(ParticleKind::kGhost))
        throw InputError("", 0, "particles.kind", "ghost particles must come after all others");
    p_.resize(n);
    p_.set_owned(n);
    n_owned_ = n;
  }

  for (const auto& m : setup_.materials)
    needs_ |= m.needs();
  p_.add_real(fields::p());
  p_.add_real(fields::e());
  p_.add_real(fields::sound_speed());
  p_.add_real(fields::temperature());
  if (needs_ & material::kNeedsDeviator) p_.add_real(fields::deviator(g));
  if (needs_ & material::kNeedsDamage) {
    p_.add_real(fields::damage());
    p_.add_real(fields::damage_rate());
    p_.add_real(fields::structural_stress());
  }
  if (needs_ & material::kNeedsEntropy) p_.add_real(fields::entropy());
  if (needs_ & material::kNeedsPlasticStrain) p_.add_real(fields::plastic_strain());
  // The hourglass control's reference configuration: where the particles are when the solver
  // first sees them (a checkpoint or the caller may bring their own).
  if (setup_.numerics.hourglass_stiffness > 0.0 && !p_.has("reference_position")) {
    p_.add_real(fields::reference_position(g)) = p_.real("position");
  }

  members_.assign(setup_.materials.size(), {});
  const auto& mat = p_.integer("material");
  for (std::size_t i = 0; i < n_owned_; ++i) {
    if (mat[i] < 0 || std::size_t(mat[i]) >= setup_.materials.size())
      throw InputError("", 0, "particles.material",
                       fmt::format("particle {} has material index {}, but the scene has {} "
                                   "material(s)",
                                   p_.integer("id")[i], mat[i], setup_.materials.size()));
    members_[std::size_t(mat[i])].push_back(i);
  }
  const auto& rho = p_.real("rho");
  const auto& h = p_.real("h");
  const auto& m = p_.real("mass");
  for (std::size_t i = 0; i < n_owned_; ++i)
    if (!(rho[i] > 0.0) || !(h[i] > 0.0) || !(m[i] > 0.0))
      throw InputError(
          "", 0, "particles",
          fmt::format("particle {} needs positive mass, rho and h", p_.integer("id")[i]));
}

template <class G>
void GeometrySolver<G>::set_up_planes() {
  planes_.clear();
  if constexpr (G::axisymmetric) {
    Plane<D> axis{Vec::Zero(), Vec::Unit(0), "RZ axis"};
    planes_.push_back(axis);
  }
  for (std::size_t k = 0; k < setup_.boundaries.size(); ++k) {
    const auto& b = setup_.boundaries[k];
    Plane<D> pl;
    for (int a = 0; a < D; ++a) {
      pl.point[a] = b.point[std::size_t(a)];
      pl.normal[a] = b.normal[std::size_t(a)];
    }
    const double len = pl.normal.norm();
    if (!(len > 0.0) || !finite(len))
      throw InputError("", 0, "boundaries[" + std::to_string(k) + "].normal",
                       "the normal of boundary '" + b.name + "' is zero or not finite");
    pl.normal /= len;
    pl.name = b.name.empty() ? "boundary " + std::to_string(k) : b.name;
    pl.unilateral = b.kind == BoundaryKind::kRigidWall;
    planes_.push_back(pl);
  }
  // The neighbour list's staleness bound needs the mirror images of the displacements.
  std::vector<typename NeighbourList<D>::Mirror> mirrors;
  for (const auto& pl : planes_) {
    const Mat R = Mat::Identity() - 2.0 * pl.normal * pl.normal.transpose();
    auto& m = mirrors.emplace_back();
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b)
        m[std::size_t(a * D + b)] = R(a, b);
  }
  nl_.set_mirrors(mirrors);
}

template <class G>
void GeometrySolver<G>::initialise_material_state() {
  const bool has_p = p_.has("p");
  View w = view();
  for (std::size_t k = 0; k < setup_.materials.size(); ++k) {
    const auto& mat = setup_.materials[k];
    for (std::size_t i : members_[k]) {
      material::PointState st;
      try {
        st = mat.initial_state(w.rho[i], has_p ? w.p[i] : 0.0);
      } catch (const StateError& err) {
        throw InputError("", 0, "particles.p",
                         who(i) + ", material '" + mat.name + "': " + err.what());
      }
      w.store(i, st);
    }
  }
}

template <class G>
typename GeometrySolver<G>::View GeometrySolver<G>::view() {
  View w;
  w.x = p_.real("position").data();
  w.v = p_.real("velocity").data();
  w.m = p_.real("mass").data();
  w.rho = p_.real("rho").data();
  w.h = p_.real("h").data();
  w.e = p_.real("e").data();
  w.p = p_.real("p").data();
  w.cs = p_.real("cs").data();
  w.T = p_.real("T").data();
  if (p_.has("s")) w.s = p_.real("s").data();
  if (p_.has("c")) {
    w.c = p_.real("c").data();
    w.dc = p_.real("damage_rate").data();
    w.q = p_.real("q").data();
  }
  if (p_.has("S")) w.S = p_.real("S").data();
  if (p_.has("eps_p")) w.eps_p = p_.real("eps_p").data();
  if (p_.has("reference_position")) w.X = p_.real("reference_position").data();
  w.material = p_.integer("material").data();
  w.kind = p_.integer("kind").data();
  w.body = p_.integer("body").data();
  w.id = p_.integer("id").data();
  return w;
}

template <class G>
std::string GeometrySolver<G>::who(std::size_t i) const {
  return fmt::format("particle id {} (index {})", p_.integer("id")[i], i);
}

template <class G>
double GeometrySolver<G>::h_max() const {
  const auto& h = p_.real("h");
  double hm = 0.0;
  for (std::size_t i = 0; i < n_owned_; ++i)
    hm = std::max(hm, h[i]);
  return hm;
}

// ---------------------------------------------------------------------------------------------
// Neighbours and ghosts

template <class G>
void GeometrySolver<G>::prepare_neighbours() {
  StageTimer t(timers_, "neighbours");
  const double interaction = kernel_.support(h_max());
  if (!nl_.stale(p_.real("position"), n_owned_, interaction)) {
    refresh_ghosts();
    return;
  }
  const double skin = setup_.numerics.neighbour_skin * h_max();
  make_ghosts(interaction + skin);
  // Only the rows whose list can have changed are searched again (NeighbourList::update).
  nl_.update(p_.real("position"), p_.size(), n_owned_, interaction + skin, ghost_source_);
  may_wake_.clear();  // the scatter's flags are of the old lists
  const bool threads = n_owned_ >= kMinParallelParticles;
  const Extremum most = largest(n_owned_, 0.0, threads, [&](std::size_t i) {
    return double(nl_.count(i));  // exact: counts are far below 2^53
  });
  std::size_t empty = 0;
#pragma omp parallel for schedule(static) reduction(+ : empty) if (threads)
  for (std::size_t i = 0; i < n_owned_; ++i)
    empty += nl_.count(i) == 0;
  list_counts_ = {std::size_t(most.value), most.at, empty};
}

// Ghosts of every particle (owned or ghost already made, so corners get ghosts of ghosts)
// within `reach` of each plane, plane by plane.
template <class G>
void GeometrySolver<G>::make_ghosts(double reach) {
  p_.resize(n_owned_);
  ghost_source_.clear();
  ghost_plane_.clear();
  for (std::size_t k = 0; k < planes_.size(); ++k) {
    const auto& x = p_.real("position");
    const std::size_t n_now = n_owned_ + ghost_source_.size();
    for (std::size_t i = 0; i < n_now; ++i) {
      const double d = (Eigen::Map<const Vec>(&x[i * D]) - planes_[k].point).dot(planes_[k].normal);
      if (d >= 0.0 && d < reach) {
        ghost_source_.push_back(std::uint32_t(i));
        ghost_plane_.push_back(int(k));
      }
    }
    p_.resize(n_owned_ + ghost_source_.size());
    refresh_ghosts();  // sources of the next plane's ghosts must be current
  }
  p_.set_owned(n_owned_);
}

// Copies every field from each ghost's source, then mirrors position, velocity and deviator.
template <class G>
void GeometrySolver<G>::refresh_ghosts() {
  ghosts_behind_ = false;
  const std::size_t ng = std::min(ghost_source_.size(), p_.size() - n_owned_);
  ghost_active_.assign(ng, 1);
  if (ng == 0) return;
  // Field by field, each a loop over the ghosts: row by row, the walk over ~30 fields cost
  // ~500 ns a ghost, 4% of the glass run's first microseconds.
  const auto copy_rows = [&](auto& field, std::size_t g0, std::size_t g1) {
    const std::size_t nc = field.components();
    auto* data = field.data.data();
    for (std::size_t g = g0; g < g1; ++g) {
      const std::size_t dst = n_owned_ + g, src = ghost_source_[g];
      for (std::size_t c = 0; c < nc; ++c)
        data[dst * nc + c] = data[src * nc + c];
    }
  };
  // Plane by plane in creation order: a ghost of a ghost (a corner, e.g. the RZ axis and a
  // wall) reads a finished, already mirrored row of an earlier plane.
  // Ghosts of one plane only read rows made before that plane's, so each plane's block of ghost
  // rows is filled in parallel.
  View w = view();  // no resize below: the pointers stay valid
  auto& reals = p_.real_fields();
  auto& ints = p_.int_fields();
  const std::size_t n_fields = reals.size() + ints.size();
  for (std::size_t g0 = 0; g0 < ng;) {
    std::size_t g1 = g0;
    while (g1 < ng && ghost_plane_[g1] == ghost_plane_[g0])
      ++g1;
    const bool threads = g1 - g0 >= kMinParallelGhosts;
#pragma omp parallel for schedule(dynamic, 1) if (threads)
    for (std::size_t f = 0; f < n_fields; ++f) {
      if (f < reals.size())
        copy_rows(reals[f], g0, g1);
      else
        copy_rows(ints[f - reals.size()], g0, g1);
    }
#pragma omp parallel for schedule(static) if (threads)
    for (std::size_t g = g0; g < g1; ++g) {
      const std::size_t i = n_owned_ + g, src = ghost_source_[g];
      const auto& pl = planes_[std::size_t(ghost_plane_[g])];
      // Judged on the source row before mirroring; a ghost of an inactive ghost is inactive.
      const bool parent_active = src < n_owned_ || ghost_active_[src - n_owned_];
      ghost_active_[g] = parent_active && (!pl.unilateral || in_contact(src, pl, w));
      Eigen::Map<Vec> x(w.x + i * D), v(w.v + i * D);
      x -= 2.0 * (x - pl.point).dot(pl.normal) * pl.normal;
      v -= 2.0 * v.dot(pl.normal) * pl.normal;
      if (w.X) {
        Eigen::Map<Vec> X(w.X + i * D);
        X -= 2.0 * (X - pl.point).dot(pl.normal) * pl.normal;
      }
      if (w.s) {
        Eigen::Vector3d n3 = Eigen::Vector3d::Zero();
        n3.template head<D>() = pl.normal;
        const Mat3 R = Mat3::Identity() - 2.0 * n3 * n3.transpose();
        tensor_to6(R * tensor_from6(w.s + 6 * i) * R, w.s + 6 * i);
      }
      w.kind[i] = std::int64_t(ParticleKind::kGhost);
    }
    g0 = g1;
  }
}

// Particle i is in contact with a wall while it moves toward it or presses on it.
template <class G>
bool GeometrySolver<G>::in_contact(std::size_t i, const Plane<D>& pl, const View& w) const {
  if (Eigen::Map<const Vec>(w.v + i * D).dot(pl.normal) < 0.0) return true;
  Eigen::Vector3d n3 = Eigen::Vector3d::Zero();
  n3.template head<D>() = pl.normal;
  double sigma_nn = -w.p[i];
  if (w.s) sigma_nn += n3.dot(tensor_from6(w.s + 6 * i) * n3);
  return sigma_nn < 0.0;
}

// ---------------------------------------------------------------------------------------------
// Rates of one stage state

template <class G>
void GeometrySolver<G>::compute_rates(Rates& r, const std::uint8_t* start_quiet) {
  if (rows_written_.size() != n_owned_) rows_written_.assign(n_owned_, 1);
  prepare_neighbours();
  r.written.swap(r.active);  // the rows the previous evaluation into r wrote
  find_dormant(r, start_quiet);
  r.reset(n_owned_);
  sums(r);
  forces(r);
  std::fill(rows_written_.begin(), rows_written_.end(), std::uint8_t(0));
}

// Summation density makes rho depend on neighbour positions, which move without stirring (XSPH
// of a quiet neighbour's neighbour): dormancy is used with the continuity equation only.
template <class G>
bool GeometrySolver<G>::dormancy_applies() const {
  // The hourglass control acts on displaced particles at rest and unstressed: not quiet.
  return setup_.numerics.dormant_particles && setup_.numerics.density == DensityMode::kContinuity &&
         !(setup_.numerics.hourglass_stiffness > 0.0);
}

// Dormant particles. A quiet row has |v|, |p|, |s_ij| below kQuietFraction of its own scales
// (c, rho c^2) and dc/dt = 0. If a particle and all its listed neighbours are quiet, every pair
// term of the sums and forces is a product with a (near) zero velocity difference or stress,
// the viscosity needs v_ij . x_ij < 0 from such velocities, and the hoop terms are products
// with sigma_tt and v_r: the rates are zero with kQuietFraction = 0 (up to the sign of zero) and
// of relative size kQuietFraction otherwise. The particle then keeps its start state: the
// integrator adds zero rates (computed, for all), and the material law is replaced by copying
// the start state back. With exact rest that copy is what the law returns: its outputs are
// functions of (rho, e, s, c, eps_p) after the update (each law's finish()), and the evolution
// at zero strain rate and stress (deviator, relaxation, damage below sigma_crit) is the
// identity; requiring quiet also at the start of the step makes the start state that fixed
// point. With kQuietFraction > 0 the skipped particle's tiny values are frozen instead of
// evolving (differences ~1e-20 of the scales, lost in round-off when the wave arrives; the
// test measures them). A dormant particle still votes CFL with its unchanged sound speed;
// ghost rows are quiet by their own (mirrored) fields. Summation density is excluded.
// Rigid motion (kMoving, the leapfrog): a body in uniform motion ahead of its own wave, such as
// the rod of the glass scene before the impact's wave climbs it, has the same zero pair terms
// as rows at rest when every listed row moves with the same velocity (moves_with): dv/dt,
// drho/dt, de/dt and the strain rate are zero (to the same 1e-20), dx/dt = v. Such a row is
// drifted by the leapfrog (x + dt v, its v kept by the kicks' zero rates: the operations of
// the full computation, so the same bits) and otherwise skipped. In RZ the radial velocity
// must be quiet: v_r / r is the hoop strain rate.
template <class G>
std::uint8_t GeometrySolver<G>::quiet_row(const View& w, std::size_t j) const {
  const double v_tol = kQuietFraction * w.cs[j];
  const double s_tol = kQuietFraction * w.rho[j] * w.cs[j] * w.cs[j];
  bool unstressed = std::abs(w.p[j]) <= s_tol && (!w.dc || w.dc[j] == 0.0);
  for (int k = 0; k < 6 && unstressed && w.s; ++k)
    unstressed = std::abs(w.s[j * 6 + std::size_t(k)]) <= s_tol;
  if (!unstressed) return kStirred;
  bool at_rest = true, rigid = true;
  for (int k = 0; k < D; ++k) {
    const bool slow = std::abs(w.v[j * D + std::size_t(k)]) <= v_tol;
    at_rest = at_rest && slow;
    if (G::axisymmetric && k == 0) rigid = slow;
  }
  if (at_rest) return kAtRest;
  return moving_dormancy() && rigid ? kMoving : kStirred;
}

template <class G>
void GeometrySolver<G>::set_quiet_class(std::size_t j, std::uint8_t c) {
  const std::uint8_t was = quiet_rows_[j];
  quiet_rows_[j] = c;
  if (c == was || j >= n_owned_ || may_wake_.size() != n_owned_) return;
  // Relaxed atomic stores of 1: other threads mark the same flags.
  const auto mark = [&](std::size_t i) {
    std::atomic_ref<std::uint8_t>(may_wake_[i]).store(1, std::memory_order_relaxed);
  };
  mark(j);
  if (was != kStirred && c != kAtRest) return;  // away from rest: no neighbour gains a wake
  for (const std::uint32_t i : nl_.of(j))
    if (i < n_owned_) mark(i);
}

template <class G>
void GeometrySolver<G>::list_active_and_moving(Rates& r) {
  r.active.clear();
  r.moving.clear();
  r.active.reserve(n_owned_);
  r.n_dormant = 0;
  for (std::size_t i = 0; i < n_owned_; ++i) {
    if (!r.dormant[i]) {
      r.active.push_back(std::uint32_t(i));
      continue;
    }
    ++r.n_dormant;
    if (quiet_rows_[i] == kMoving) r.moving.push_back(std::uint32_t(i));
  }
  last_dormant_ = r.n_dormant;
}

template <class G>
void GeometrySolver<G>::wake_listed_neighbours(Rates& r, const std::uint8_t* only) {
  // A stirred row wakes the listed rows not stirred (the candidates among them), a moving row
  // those at rest. A row whose scan finds none is skipped until set_quiet_class marks it again
  // (most stirred rows lie inside the stirred zone, most moving ones inside the projectile).
  // Dynamic: the rows that scatter cluster in index ranges (the rod, the contact zone), so
  // equal halves of the rows are unequal work (static at 1e5: 7 and 58 instructions per
  // particle and step on the two threads).
  if (may_wake_.size() != n_owned_) may_wake_.assign(n_owned_, 1);
  const bool threads = n_owned_ >= kMinParallelParticles;
#pragma omp parallel for schedule(dynamic, kDormantScatterChunk) if (threads)
  for (std::size_t j = 0; j < n_owned_; ++j) {
    if ((only && !only[j]) || quiet_rows_[j] == kAtRest || !may_wake_[j]) continue;
    const bool stirred = quiet_rows_[j] == kStirred;
    bool woke = false;
    for (const std::uint32_t i : nl_.of(j)) {
      if (i >= n_owned_) continue;
      const std::uint8_t c = quiet_rows_[i];
      if (c != kAtRest && !(stirred && c == kMoving)) continue;
      std::atomic_ref<std::uint8_t>(r.dormant[i]).store(0, std::memory_order_relaxed);
      woke = true;
    }
    may_wake_[j] = woke;
  }
}

template <class G>
void GeometrySolver<G>::find_dormant(Rates& r, const std::uint8_t* start_quiet) {
  StageTimer t(timers_, "dormancy");
  if (!dormancy_applies()) {
    r.set_all_active(n_owned_);
    last_dormant_ = 0;
    return;
  }
  r.quiet.assign(n_owned_, 0);
  r.dormant.assign(n_owned_, 0);
  View w = view();
  const std::size_t n_rows = p_.size();
  quiet_rows_.resize(n_rows);
  // Dynamic: the rows to test (written ones and ghosts) cluster in index ranges.
#pragma omp parallel for schedule(dynamic, kRowChunk) if (n_rows >= kMinParallelParticles)
  for (std::size_t j = 0; j < n_rows; ++j) {
    if (j < n_owned_ && !rows_written_[j]) continue;  // the state, so the flag, is unchanged
    set_quiet_class(j, quiet_row(w, j));
  }
  // A candidate (quiet now and at the start) is dormant if no listed row is stirred. Either
  // each candidate reads its whole list (gather), or, as the lists of owned pairs are
  // symmetric (one radius, the same squared distance both ways), each stirred owned row wakes
  // its listed neighbours (scatter) and candidates read only their ghost neighbours, which
  // sort last: the same flags, from whichever set is smaller (early on few rows are stirred,
  // later few are candidates).
  const bool threads = n_owned_ >= kMinParallelParticles;
  std::size_t candidates = 0;
#pragma omp parallel for schedule(static) reduction(+ : candidates) if (threads)
  for (std::size_t i = 0; i < n_owned_; ++i) {
    r.quiet[i] = quiet_rows_[i];
    r.dormant[i] = quiet_rows_[i] && (!start_quiet || start_quiet[i]);
    candidates += r.dormant[i];
  }
  const std::size_t stirred = std::size_t(
      std::count(quiet_rows_.begin(), quiet_rows_.begin() + std::ptrdiff_t(n_owned_), kStirred));
  const bool scatter = stirred < candidates;
  if (scatter) {
    wake_listed_neighbours(r, nullptr);
  }
  // A candidate at rest reads its ghost neighbours (all with the gather); a moving one its
  // whole list, which must move with it.
#pragma omp parallel for schedule(static) if (threads)
  for (std::size_t i = 0; i < n_owned_; ++i)
    if (r.dormant[i] && !stays_dormant(w, i, !scatter)) r.dormant[i] = 0;
  list_active_and_moving(r);
}

// Velocity gradient (raw for continuity, corrected for the material), XSPH and Balsara.
template <class G>
void GeometrySolver<G>::update_row_weights() {
  const View w = view();
  const std::size_t n_rows = p_.size();
  // Owned rows not written since the last evaluation keep x and rho, so their weights (as the
  // force stage keeps their stress terms); every row when the flags are not kept.
  const bool all = rows_written_.size() != n_owned_ || eta_.size() < n_owned_;
  eta_.resize(n_rows);
  volume_.resize(n_rows);
  inv_eta_.resize(n_rows);
  ring_w_.resize(n_rows);
  for_rows(n_rows, all || last_dormant_ == 0, kRowChunk, n_rows >= kMinParallelParticles,
           [&](std::size_t j) {
             if (!all && j < n_owned_ && !rows_written_[j]) return;
             ring_w_[j] = ring_weight(w.x + j * D);
             eta_[j] = w.rho[j] * ring_w_[j];
             volume_[j] = w.m[j] / eta_[j];
             inv_eta_[j] = 1.0 / eta_[j];
           });
}

template <class G>
void GeometrySolver<G>::sums(Rates& r) {
  StageTimer t(timers_, "sums");
  View w = view();
  const auto& num = setup_.numerics;
  const std::size_t n_rows = p_.size();
  update_row_weights();
  // Only the corrected force loop reads the correction of a pair's rows: otherwise it is not
  // kept (its fill and the ghosts' R C R were 2% of the glass run's first microseconds).
  const bool correction = corrected_forces();
  correction_.assign(correction ? n_rows : 0, Mat::Identity());
  const bool quadratic = quadratic_gradient();
  quadratic_.assign(quadratic ? n_rows : 0, QuadraticRow{});
  // Hourglass control: A = grad_x X of the reference map, by the same corrected operator as the
  // velocity gradient (so A is exact for the maps grad v is exact for). Rows without a valid
  // correction keep A = I.
  const bool reference = w.X != nullptr && num.hourglass_stiffness > 0.0;
  reference_gradient_.assign(reference ? n_rows : 0, Mat::Identity());
  size_kept_pairs();
  with_kernel_profile<D>(num.kernel, [&](auto profile) { sum_rows<decltype(profile)>(r, w); });
  // Dormant particles: zero rates (Rates::reset), and the viscosity factor of a zero velocity
  // gradient, which their active neighbours' viscosity reads. Their correction stays I: it only
  // ever multiplies their zero stress.
  const bool threads = n_owned_ >= kMinParallelParticles;
  if ((num.balsara || num.viscosity_compression_switch) && r.n_dormant > 0) {
#pragma omp parallel for schedule(static) if (threads)
    for (std::size_t i = 0; i < n_owned_; ++i)
      if (r.dormant[i])
        r.balsara[i] = viscosity_factor(num.balsara, num.viscosity_compression_switch, 0.0, 0.0,
                                        w.cs[i], w.h[i]);
  }
  r.max_neighbours = list_counts_.most;
  r.max_neighbours_at = list_counts_.most_at;
  // Ghost rows: the mirror image R C R of the source's correction (creation order, so a ghost
  // of a ghost reads a finished row).
  const bool mirrored = correction || reference || quadratic;
  for (std::size_t g = 0; mirrored && g + n_owned_ < n_rows && g < ghost_source_.size(); ++g) {
    const Vec& n = planes_[std::size_t(ghost_plane_[g])].normal;
    const Mat R = Mat::Identity() - 2.0 * n * n.transpose();
    if (correction) correction_[n_owned_ + g] = R * correction_[ghost_source_[g]] * R;
    if (reference)
      reference_gradient_[n_owned_ + g] = R * reference_gradient_[ghost_source_[g]] * R;
    if (quadratic) {
      QuadraticRow& q = quadratic_[n_owned_ + g];
      q = quadratic_[ghost_source_[g]];
      q.frame = R * q.frame;
    }
  }
}

// The pair sums of sums() for the active rows, with kernel profile K (one instantiation per
// kernel kind: no per-pair branch on the kind). Each row's list is taken in blocks gathered into
// arrays (sph/pair_block.hpp) and accepted; the interacting pairs are gathered again into blocks
// of their own for the sums, and the rare sums that need the kernel value (quadratic fit, XSPH,
// hourglass reference gradient) run over each such block afterwards.
template <class G>
template <class K>
void GeometrySolver<G>::sum_rows(Rates& r, const View& w) {
  const auto& num = setup_.numerics;
  const bool quadratic = quadratic_gradient();
  const bool xsph_on = num.xsph != 0.0;
  const bool reference = w.X != nullptr && num.hourglass_stiffness > 0.0;
  const bool correction = corrected_forces();
  const bool rare_sums = quadratic || xsph_on || reference;  // the sums that need W_ij
  const std::size_t n_active = r.active.size();
  // Rows of unequal cost (materials, neighbours, terms): slices balanced on the measured time.
  for_balanced_rows(n_active, sum_slices_, n_active >= kMinParallelParticles, [&](std::size_t k) {
    const std::size_t i = r.active[k];
    const Eigen::Map<const Vec> xi(w.x + i * D), vi(w.v + i * D);
    const double hi = w.h[i];
    Mat L = Mat::Zero(), M = Mat::Zero();
    TaylorMat moments = TaylorMat::Zero();  // quadratic: sum V_j W_ij P P^T
    Eigen::Matrix<double, kTaylor, D> fit = Eigen::Matrix<double, kTaylor, D>::Zero();
    Vec xsph = Vec::Zero();
    Mat LX = Mat::Zero();  // hourglass control: sum V_j (X_j - X_i) (x) grad W
    Eigen::Matrix<double, kTaylor, D> fitX = Eigen::Matrix<double, kTaylor, D>::Zero();
    std::size_t kept = G::keeps_pair_kernels ? kept_slot(i) : 0;
    const auto list = nl_.of(i);
    // Sums over a block of interacting pairs; `live` holds only those (see PairBlock::append).
    const auto add_sums = [&](PairBlock<D>& live) {
      const std::size_t interacting = live.n;
      live.pad();
      live.add_gradient_sums(L, M);
      live.n = 0;  // emptied: the entries below stay readable until the next append
      if (!rare_sums) return;
      for (std::size_t b = 0; b < interacting; ++b) {
        const std::uint32_t j = live.j[b];
        Vec xij, dv;
        for (int d = 0; d < D; ++d)
          xij[d] = live.x[d][b], dv[d] = live.v[d][b];
        Vec dX = Vec::Zero();
        if (reference) {
          dX = Eigen::Map<const Vec>(w.X + j * D) - Eigen::Map<const Vec>(w.X + i * D);
          LX += (live.weighted[b] * dX) * xij.transpose();
        }
        if (!quadratic && !xsph_on) continue;
        const double wk = K::W(std::sqrt(live.r2[b]), live.h[b]);
        if (quadratic) {
          const TaylorVec P = G::taylor_basis(-xij / hi);
          const TaylorVec wP = (live.volume[b] * wk) * P;
          moments.noalias() += wP * P.transpose();
          fit.noalias() += wP * dv.transpose();
          if (reference) fitX.noalias() += wP * dX.transpose();
        }
        if (xsph_on) xsph += (2.0 * w.m[j] / (eta_[i] + eta_[j]) * wk) * dv;
      }
    };
    ListedBlock<D> blk;
    PairBlock<D> live;
    for (std::size_t first = 0; first < list.size(); first += kPairBlock) {
      const std::size_t listed = std::min(kPairBlock, list.size() - first);
      blk.gather(list.data() + first, listed, w.x, w.h,
                 [&](std::uint32_t j) { return inactive_pair(i, j, w); });
      blk.pad(hi);
      blk.template accept<K, false>(xi, hi);
      if constexpr (G::keeps_pair_kernels) {
        // Compacted without branches: each listed pair writes the next slot, only live ones
        // advance (so no write leaves the row's range).
        for (std::size_t b = 0; b < listed; ++b) {
          kept_j_[kept] = blk.j[b];
          kept_factor_[kept] = blk.factor[b];
          kept += blk.live[b] != 0.0;
        }
      }
      for (std::size_t b = 0; b < listed; ++b) {
        if (blk.live[b] == 0.0) continue;
        const std::uint32_t j = blk.j[b];
        live.append(blk, b, w.v + j * D, vi, volume_[j], rare_sums);
        if (live.n == kPairBlock) add_sums(live);
      }
    }
    if (live.n > 0) add_sums(live);
    if constexpr (G::keeps_pair_kernels) kept_count_[i] = std::uint32_t(kept - kept_slot(i));
    const Mat3 raw = G::velocity_gradient(L, xi, vi);
    r.drhodt[i] = -w.rho[i] * raw.trace();
    if (num.adaptive_h) r.dhdt[i] = -hi / (D * w.rho[i]) * r.drhodt[i];
    Mat Lc = L;
    if (num.kernel_gradient_correction) {
      Mat Minv;
      bool invertible = false;
      double det = 0.0;
      M.computeInverseAndDetWithCheck(Minv, det, invertible, kMinCorrectionDeterminant);
      if (invertible && std::abs(det) > kMinCorrectionDeterminant) {
        Lc.noalias() = L * Minv;
        if (reference) reference_gradient_[i] = LX * Minv;
        if (correction) correction_[i] = Minv.transpose();
      }
    }
    if (quadratic) {
      const Eigen::LDLT<TaylorMat> ldlt(moments);
      // Pivoted LDL^T: the spread of D bounds the conditioning (Eigen's rcond() estimator trips
      // GCC 12's maybe-uninitialized warning).
      const auto pivots = ldlt.vectorD();
      if (ldlt.info() == Eigen::Success &&
          pivots.minCoeff() > kMinQuadraticPivotRatio * pivots.maxCoeff()) {
        QuadraticRow& q = quadratic_[i];
        q.B = ldlt.solve(TaylorMat::Identity()).template topRows<D>();
        q.h = hi;
        q.valid = true;
        Lc = (q.B * fit).transpose() / hi;  // rows: velocity components; columns: d/dx_b
        if (reference) reference_gradient_[i] = (q.B * fitX).transpose() / hi;
      }
    }
    const Mat3 grad_v = G::velocity_gradient(Lc, xi, vi);
    r.set_velocity_gradient(i, grad_v);
    if (num.balsara || num.viscosity_compression_switch) {
      const Mat3 spin = 0.5 * (grad_v - grad_v.transpose());
      r.balsara[i] = viscosity_factor(num.balsara, num.viscosity_compression_switch, grad_v.trace(),
                                      std::sqrt(2.0) * spin.norm(), w.cs[i], hi);
    }
    const bool fixed = w.kind[i] == std::int64_t(ParticleKind::kFixed);
    for (int a = 0; a < D; ++a)
      r.dxdt[i * D + a] = vi[a] + (fixed ? 0.0 : num.xsph * xsph[a]);
  });
}

// Momentum and energy: stress, artificial viscosity, artificial stress, hoop terms.
template <class G>
void GeometrySolver<G>::forces(Rates& r) {
  StageTimer t(timers_, "forces");
  View w = view();
  const auto& num = setup_.numerics;
  const std::size_t n_rows = p_.size();
  const bool art_stress = num.artificial_stress > 0.0 && w.s != nullptr;
  const bool corrected = corrected_forces();
  const bool quadratic = corrected && quadratic_gradient();
  // The in-plane block of a row's artificial stress: in 2D the third direction is principal
  // (the row's stress has no out-of-plane shear), so the plane's closed form; else the 3x3 solve.
  const auto plane_artificial_stress = [&](const Mat3& s, double rho) -> Mat {
    if constexpr (D == 2)
      if (s(0, 2) == 0.0 && s(1, 2) == 0.0)
        return planar_artificial_stress(s, rho, num.artificial_stress);
    return G::in_plane(artificial_stress(s, rho, num.artificial_stress));
  };
  stress_.resize(n_rows);
  planar_art_stress_.resize(art_stress ? n_rows : 0);
  tensile_rows_.resize(art_stress ? n_rows : 0);
  // Owned rows not written since the last evaluation keep their terms (functions of p, s, rho
  // and r only); with dormant rows the rows computed cluster in index ranges (for_rows).
  for_rows(n_rows, r.n_dormant == 0, kRowChunk, n_rows >= kMinParallelParticles,
           [&](std::size_t j) {
             if (j < n_owned_ && !rows_written_[j]) return;
             Mat3 s = -w.p[j] * Mat3::Identity();
             if (w.s) s += tensor_from6(w.s + 6 * j);
             stress_[j] = G::in_plane(s);
             if (art_stress) {
               planar_art_stress_[j] = plane_artificial_stress(s, w.rho[j]) / ring_w_[j];
               tensile_rows_[j] = (planar_art_stress_[j].array() != 0.0).any();
             }
           });
  const bool switched_viscosity = num.balsara || num.viscosity_compression_switch;
  if (switched_viscosity) {  // ghosts take their source's factor
    balsara_rows_.resize(n_rows);
    for (std::size_t i = 0; i < n_owned_; ++i)
      balsara_rows_[i] = r.balsara[i];
    for (std::size_t g = 0; g + n_owned_ < n_rows; ++g) {
      std::size_t s = ghost_source_[g];
      while (s >= n_owned_)
        s = ghost_source_[s - n_owned_];
      balsara_rows_[n_owned_ + g] = balsara_rows_[s];
    }
  }
  const bool stiff_hourglass = w.X != nullptr && num.hourglass_stiffness > 0.0;
  // The artificial stress weight (W(r) / W(dp))^n with dp = h / h_over_dx: the ratio of the
  // kernel's shape at q and at 1 / h_over_dx, the same for every h.
  const double inv_shape_dp = 1.0 / kernel_.shape(1.0 / num.h_over_dx);
  const int n_whole = whole_exponent(num.artificial_stress_n);

  // One body: no pair can be a contact pair (a test per row here saves one per pair below).
  const bool several_bodies =
      std::any_of(w.body, w.body + n_rows, [&](std::int64_t b) { return b != w.body[0]; });

  const ForceTerms terms{art_stress,
                         corrected,
                         quadratic,
                         switched_viscosity,
                         several_bodies,
                         stiff_hourglass,
                         inv_shape_dp,
                         n_whole,
                         art_stress ? 1.0 / num.artificial_stress : 0.0,
                         G::off_axis_radius(h_max())};
  // The instantiation without tests for the terms the stage does not have (ForcePath).
  const bool plain = !corrected && !art_stress && !several_bodies && !stiff_hourglass;
  const bool tensile_contact = !corrected && !stiff_hourglass;
  with_kernel_profile<D>(num.kernel, [&](auto profile) {
    using K = decltype(profile);
    if (plain)
      force_rows<K, ForcePath::kPlain>(r, w, terms);
    else if (tensile_contact)
      force_rows<K, ForcePath::kTensileContact>(r, w, terms);
    else
      force_rows<K, ForcePath::kFull>(r, w, terms);
  });
}

// The pair loop of forces() for the active rows, with kernel profile K; Path: the rare terms
// the stage may have (ForceTerms' flags for the others are false).
template <class G>
template <class K, typename GeometrySolver<G>::ForcePath Path>
void GeometrySolver<G>::force_rows(Rates& r, const View& w, const ForceTerms& terms) {
  const auto& num = setup_.numerics;
  constexpr bool kTensileContact = Path != ForcePath::kPlain;
  constexpr bool kFull = Path == ForcePath::kFull;
  const bool art_stress = kTensileContact && terms.art_stress;
  const bool corrected = kFull && terms.corrected, quadratic = kFull && terms.quadratic;
  const bool switched_viscosity = terms.switched_viscosity;
  const bool several_bodies = kTensileContact && terms.several_bodies;
  const bool stiff_hourglass = kFull && terms.stiff_hourglass;
  const double inv_shape_dp = terms.inv_shape_dp;
  const int n_whole = terms.n_whole;
  const std::size_t n_active = r.active.size();
  // Rows of unequal cost (materials, neighbours, terms): slices balanced on the measured time.
  for_balanced_rows(n_active, force_slices_, n_active >= kMinParallelParticles, [&](std::size_t k) {
    const std::size_t i = r.active[k];
    const Eigen::Map<const Vec> xi(w.x + i * D), vi(w.v + i * D);
    const double wi = ring_w_[i], hi = w.h[i];
    const Mat Si = stress_[i];
    // Row i's values, read once (the stores to the rates could alias them).
    const double inv_eta_i = inv_eta_[i], cs_i = w.cs[i], rho_i = w.rho[i];
    const double balsara_i = switched_viscosity ? balsara_rows_[i] : 1.0;
    const bool tensile_i = art_stress && tensile_rows_[i];
    const std::int64_t body_i = w.body[i];
    const bool off_axis = G::axisymmetric && xi[0] >= terms.off_axis_radius;
    Vec a = Vec::Zero(), a_ghost = Vec::Zero();
    double de = 0.0, de_ghost = 0.0;
    PairWalk<K> pairs(*this, i, xi, hi, w);
    std::uint32_t j = 0;
    Pair pair;
    while (pairs.next(j, pair)) {
      const Eigen::Map<const Vec> vj(w.v + j * D);
      const Vec& xij = pair.xij;
      const Vec& grad = pair.grad;
      const double r2 = pair.r2, hij = pair.hij;
      const Vec vij = vi - vj;
      const double mj_eta = w.m[j] * inv_eta_i * inv_eta_[j];
      const Eigen::Map<const Vec> xj(w.x + j * D);
      const double reach = kKernelSupport * hij;
      typename G::PairStress stress;
      if (corrected) {
        // g_ij and -g_ji (see the formulation): linear correction, or the quadratic fit's.
        Vec gi = correction_[i] * grad, gj = correction_[j] * grad;
        if (quadratic) {
          const double wk = K::W(pair.r(), hij);
          if (quadratic_[i].valid) gi = quadratic_weight(quadratic_[i], -xij, wk);
          if (quadratic_[j].valid) gj = -quadratic_weight(quadratic_[j], xij, wk);
        }
        stress = G::pair_stress(mj_eta, Si, stress_[j], gi, gj, xi, xj, reach);
      } else if (off_axis) {
        stress = G::pair_stress_off_axis(mj_eta, Si, stress_[j], grad, xi, xj);
      } else {
        stress = G::pair_stress(mj_eta, Si, stress_[j], grad, xi, xj, reach);
      }
      Vec da = stress.force;
      double dde = -mj_eta * vij.dot(stress.own);
      // Artificial viscosity (planar: divided by the mean ring weight); approaching pairs only.
      const double vr = vij.dot(xij);
      if (vr < 0.0) {
        double Pi = monaghan_viscosity(vr, r2, hij, 0.5 * (cs_i + w.cs[j]),
                                       0.5 * (rho_i + w.rho[j]), num.av_alpha, num.av_beta);
        if constexpr (G::axisymmetric) Pi /= 0.5 * (wi + ring_w_[j]);  // else the weight is 1
        if (switched_viscosity) Pi *= 0.5 * (balsara_i + balsara_rows_[j]);
        if (Pi != 0.0) {
          da -= (w.m[j] * Pi) * grad;
          dde += 0.5 * w.m[j] * Pi * vij.dot(grad);
        }
      }
      // Artificial stress, weighted by (W(r)/W(dp))^n (capped); a pair of two rows without it
      // adds zero.
      if (art_stress && (tensile_i || tensile_rows_[j])) {
        const double f = artificial_stress_weight(shape_within<K>(pair.q()) * inv_shape_dp, n_whole,
                                                  num.artificial_stress_n, terms.art_stress_cap);
        const Vec fa = (w.m[j] * f) * ((planar_art_stress_[i] + planar_art_stress_[j]) * grad);
        da += fa;
        dde -= 0.5 * vij.dot(fa);
      }
      // Hourglass control (Numerics::hourglass_stiffness): the force of the pair energy
      // (alpha / 2) m_i m_j c^2 W |Delta|^2 / (rho r^2) with A, W, c, rho held fixed, Delta =
      // X_ji - A x_ji (A the pair's mean grad_x X); antisymmetric, its work into e as above.
      if (stiff_hourglass) {
        const Mat A = 0.5 * (reference_gradient_[i] + reference_gradient_[j]);
        const Vec Xji = Eigen::Map<const Vec>(w.X + j * D) - Eigen::Map<const Vec>(w.X + i * D);
        const Vec Delta = Xji + A * xij;  // X_ji - A x_ji
        const double rho_ij = 0.5 * (w.rho[i] + w.rho[j]), c_ij = 0.5 * (w.cs[i] + w.cs[j]);
        double k = num.hourglass_stiffness * c_ij * c_ij * K::W(pair.r(), hij) / (rho_ij * r2);
        if constexpr (G::axisymmetric) k /= 0.5 * (wi + ring_w_[j]);
        const Vec fh = -(w.m[j] * k) * (A.transpose() * Delta);
        da += fh;
        dde -= 0.5 * vij.dot(fh);
      }
      // Contact between bodies (sph/contact.hpp): repulsion of close pairs of different bodies.
      if (several_bodies && w.body[j] != body_i) {
        const double g =
            contact_factor(pair.r(), hij / num.h_over_dx, w.p[i], w.p[j], K::W(0.0, hij));
        if (g != 0.0) {
          const Vec fc = (g * w.m[j] * (wi + ring_w_[j]) * inv_eta_[i] * inv_eta_[j]) * xij;
          da += fc;
          dde -= 0.5 * vij.dot(fc);
        }
      }
      a += da;
      de += dde;
      if (j >= n_owned_) a_ghost += da, de_ghost += dde;
    }
    if constexpr (G::axisymmetric) {
      // Hoop force -sigma_tt / (rho r) and its work sigma_tt v_r / (rho r).
      const double sigma_tt = -w.p[i] + (w.s ? w.s[6 * i + 2] : 0.0);
      a[0] -= sigma_tt / (w.rho[i] * xi[0]);
      de += sigma_tt * vi[0] / (w.rho[i] * xi[0]);
    }
    const bool fixed = w.kind[i] == std::int64_t(ParticleKind::kFixed);
    double power_b = w.m[i] * (de_ghost + vi.dot(a_ghost));
    if (fixed) power_b -= w.m[i] * vi.dot(a);  // the clamp holds v: its force is -m a
    r.boundary_power[i] = power_b;
    for (int c = 0; c < D; ++c)
      r.dvdt[i * D + c] = fixed ? 0.0 : a[c];
    r.dedt[i] = de;
  });
}

template <class G>
void GeometrySolver<G>::density_by_summation() {
  prepare_neighbours();
  StageTimer t(timers_, "sums");
  View w = view();
#pragma omp parallel for schedule(static) if (n_owned_ >= kMinParallelParticles)
  for (std::size_t i = 0; i < n_owned_; ++i) {
    const Eigen::Map<const Vec> xi(w.x + i * D);
    double eta = w.m[i] * kernel_.W(0.0, w.h[i]);
    for (std::uint32_t j : nl_.of(i)) {
      if (inactive_pair(i, j, w)) continue;
      const double rr = (xi - Eigen::Map<const Vec>(w.x + j * D)).norm();
      const double hij = 0.5 * (w.h[i] + w.h[j]);
      if (rr >= kernel_.support(hij)) continue;
      eta += w.m[j] * kernel_.W(rr, hij);
    }
    w.rho[i] = eta / ring_weight(w.x + i * D);
  }
}

// ---------------------------------------------------------------------------------------------
// Integration

// this state = start + tau * rates, then the material update over tau from `start`.
// Only `rows` are written: every other owned row is dormant in this stage and still holds its
// start state, which start + tau * 0 would give again (the predictor writes its active rows,
// the corrector the rows either stage wrote: list_changed_rows()).
template <class G>
void GeometrySolver<G>::advance(const Particles& start, const Rates& r, double tau,
                                const std::vector<std::uint32_t>& rows) {
  {
    StageTimer t(timers_, "integrate");
    View w = view();
    const double* x0 = start.real("position").data();
    const double* v0 = start.real("velocity").data();
    const double* rho0 = start.real("rho").data();
    const double* e0 = start.real("e").data();
    const double* h0 = start.real("h").data();
    const bool continuity = setup_.numerics.density == DensityMode::kContinuity;
    const std::size_t n_rows = rows.size();
#pragma omp parallel for schedule(static) if (n_rows >= kMinParallelParticles)
    for (std::size_t n = 0; n < n_rows; ++n) {
      const std::size_t i = rows[n];
      rows_written_[i] = 1;
      for (int k = 0; k < D; ++k) {
        const std::size_t a = i * D + std::size_t(k);
        w.x[a] = x0[a] + tau * r.dxdt[a];
        w.v[a] = v0[a] + tau * r.dvdt[a];  // dvdt is 0 for fixed particles
      }
      if (continuity) w.rho[i] = rho0[i] + tau * r.drhodt[i];
      w.e[i] = e0[i] + tau * r.dedt[i];
      if (r.with_dhdt) w.h[i] = h0[i] + tau * r.dhdt[i];
    }
  }
  if (setup_.numerics.density == DensityMode::kSummation) density_by_summation();
  material_update(start, r, tau);
}

// One call of each particle's law, dispatched once per material (std::visit outside the loop).
template <class G>
void GeometrySolver<G>::material_update(const Particles& start, const Rates& r, double tau) {
  StageTimer t(timers_, "material");
  View w = view();
  const double* s0 = start.has("s") ? start.real("s").data() : nullptr;
  const double* c0 = start.has("c") ? start.real("c").data() : nullptr;
  const double* S0 = start.has("S") ? start.real("S").data() : nullptr;
  const double* ep0 = start.has("eps_p") ? start.real("eps_p").data() : nullptr;
  keep_start_state(start, r);
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::size_t failed = kNone, failed_material = kNone;
  std::string failure;
  // The law of material k on its owned row i; a failure keeps the lowest row's message.
  const auto update_row = [&](const auto& law, std::size_t k, std::size_t i) {
    if (r.dormant[i]) return;
    material::PointState st;
    st.rho = w.rho[i];
    st.e = w.e[i];
    if (s0) st.s = tensor_from6(s0 + 6 * i);
    if (c0) st.c = c0[i];
    if (S0) st.S = S0[i];
    if (ep0) st.eps_p = ep0[i];
    material::StepKinematics kin;
    r.strain_rate_and_spin(i, kin.D, kin.W);
    kin.dt = tau;
    try {
      law.update(st, kin);
    } catch (const std::exception& err) {
#pragma omp critical(sph_material_failure)
      if (i < failed) failed = i, failed_material = k, failure = err.what();
      return;
    }
    w.store(i, st);
  };
  const auto member_rows = [&](std::size_t k, std::size_t first, std::size_t last) {
    std::visit(
        [&](const auto& law) {
          for (std::size_t n = first; n < last; ++n)
            update_row(law, k, members_[k][n]);
        },
        setup_.materials[k].law);
  };
  const bool threads = n_owned_ >= kMinParallelParticles;
  if (r.n_dormant == 0 && threads) {
    // Every row computed: contiguous slices balanced on the measured time (the rows of the
    // materials cost unequal time), one region for all materials.
    for_member_slices(members_, n_owned_, material_slices_, member_rows);
  } else {
    // With dormant rows (skipped) the rows computed cluster in index ranges: dynamic chunks of
    // each material's members (for_rows).
    for (std::size_t k = 0; k < setup_.materials.size(); ++k)
      std::visit(
          [&](const auto& law) {
            for_rows(members_[k].size(), false, kMaterialChunk, threads,
                     [&](std::size_t n) { update_row(law, k, members_[k][n]); });
          },
          setup_.materials[k].law);
  }
  if (failed != kNone)
    throw RunError(fmt::format("stage 'material', {}, material '{}': {}", who(failed),
                               setup_.materials[failed_material].name, failure));
}

// A dormant particle's stage state is its start state (find_dormant): the law's outputs are
// copied back instead of recomputed. Each step begins with the particles equal to `start`
// (step() copies them, roll_back() restores them) and the law writes only active rows, so a
// row dormant now holds its start state unless the predictor's law wrote it: only rows
// dormant in the corrector but active in the predictor are copied (rarely any). The energy is
// start + tau * 0 (advance()).
template <class G>
void GeometrySolver<G>::keep_start_state(const Particles& start, const Rates& r) {
  if (r.n_dormant == 0 || !predictor_rows_) return;  // not the corrector
  std::vector<std::size_t> rows;
  for (const std::uint32_t i : *predictor_rows_)
    if (r.dormant[i]) rows.push_back(i);
  if (rows.empty()) return;
  static const char* const kLawOutputs[] = {"e", "p",           "cs", "T", "s",
                                            "c", "damage_rate", "q",  "S", "eps_p"};
  for (const char* name : kLawOutputs) {
    if (!p_.has(name)) continue;
    auto& now = p_.real(name);
    const auto& then = start.real(name);
    const std::size_t nc = now.size() / std::max<std::size_t>(p_.size(), 1);
    for (std::size_t i : rows)
      std::copy_n(then.begin() + std::ptrdiff_t(i * nc), nc, now.begin() + std::ptrdiff_t(i * nc));
  }
}

// ---------------------------------------------------------------------------------------------
// Time step, health, totals

template <class G>
std::vector<DtVote> GeometrySolver<G>::votes(const Rates& r) const {
  const auto& num = setup_.numerics;
  const auto& v = p_.real("velocity");
  const auto& h = p_.real("h");
  const auto& cs = p_.real("cs");
  const double* dc = p_.has("damage_rate") ? p_.real("damage_rate").data() : nullptr;
  const bool threads = n_owned_ >= kMinParallelParticles;
  constexpr double kNone = std::numeric_limits<double>::infinity();  // never beats 1e300
  const auto acceleration_vote = [&](std::size_t i) {
    const double amag = Eigen::Map<const Vec>(&r.dvdt[i * D]).norm();
    return amag > 0.0 ? kAccelerationFactor * std::sqrt(h[i] / amag) : kNone;
  };
  const auto damage_vote = [&](std::size_t i) {
    return dc && std::abs(dc[i]) > 0.0 ? kMaxDamageIncrement / std::abs(dc[i]) : kNone;
  };
  std::array<Extremum, 3> found;
  if (keeps_extrema() && extrema_kept_) {
    // The CFL limits of the present state are in cfl_limits_ (step_rejection()); a row with an
    // acceleration or a damage rate is an active one (a dormant row has zero rates and is
    // quiet, so dc/dt = 0), so those two votes need only the active rows.
    found[0] = cfl_limits_.best(1e300);
    const auto [acc, dmg] = extrema<2>(r.active.size(), {1e300, 1e300}, {false, false}, threads,
                                       [&](std::size_t k, std::array<double, 2>& out) {
                                         out[0] = acceleration_vote(r.active[k]);
                                         out[1] = damage_vote(r.active[k]);
                                       });
    // Row 0 when no row beats the initial 1e300, as the full pass gives.
    found[1] = {acc.value, acc.value < 1e300 ? std::size_t(r.active[acc.at]) : 0};
    found[2] = {dmg.value, dmg.value < 1e300 ? std::size_t(r.active[dmg.at]) : 0};
  } else {
    // One pass for the three votes over the particles (CFL, acceleration, damage).
    found = extrema<3>(n_owned_, {1e300, 1e300, 1e300}, {false, false, false}, threads,
                       [&](std::size_t i, std::array<double, 3>& out) {
                         out[0] = cfl_limit(h.data(), cs.data(), v.data(), i);
                         out[1] = acceleration_vote(i);
                         out[2] = damage_vote(i);
                       });
  }
  const auto [cfl, cfl_at] = found[0];
  const auto [acc, acc_at] = found[1];
  auto [dmg, dmg_at] = found[2];
  std::vector<DtVote> out;
  if (n_owned_ > 0)
    out.push_back({cfl, fmt::format("CFL ({}, c={:.4g} m/s, h={:.4g} m)", who(cfl_at), cs[cfl_at],
                                    h[cfl_at])});
  if (acc < 1e300) out.push_back({acc, fmt::format("acceleration ({})", who(acc_at))});
  // The damage update is unconditionally stable and monotone (material/ tests), so the damage
  // vote asks for accuracy only where that is affordable: glass crushes in femtoseconds above
  // sigma_*, and following that in time would collapse dt. It never votes below a fraction of the
  // CFL step; the implicit update carries faster kinetics.
  dmg = std::max(dmg, kDamageVoteFloorOfCfl * cfl);
  if (dmg < 1e300)
    out.push_back(
        {dmg, fmt::format("damage rate ({}, dc/dt={:.4g} 1/s)", who(dmg_at), dc[dmg_at])});
  if (clock_.last_dt > 0.0)
    out.push_back({kMaxDtGrowth * clock_.last_dt, "growth limit on the previous step"});
  out.push_back({num.dt_max, "dt_max"});
  return out;
}

template <class G>
DtVote GeometrySolver<G>::next_dt() const {
  auto* self = const_cast<GeometrySolver*>(this);  // rates of the current state are a cache
  if (!rates_valid_) {
    // Lagged-midpoint without usable carried rates: the start state's, as the midpoint takes.
    // Leapfrog: the start state's a and de/dt are the first kick.
    self->compute_rates(lagged() ? self->rates_h_ : self->rates_n_, nullptr);
    self->rates_valid_ = true;
    self->rates_at_start_ = true;
  }
  DtVote best;
  for (const auto& v : votes(lagged() ? rates_h_ : rates_n_))
    if (v.value < best.value) best = v;
  return best;
}

// One pass over the rows (one parallel region): per checked field the first row with a
// non-finite value, and the first row in an impossible state; the messages report them in the
// order of the fields, as a pass per field would. Rows the step did not change hold values an
// earlier check passed, so after one full check only `changed` is read.
template <class G>
void GeometrySolver<G>::health_check(const Rates& r, const std::vector<std::uint32_t>& changed) {
  if (r.max_neighbours > kMaxNeighbours)
    throw RunError(
        fmt::format("stage 'neighbours', {}, field 'position': {} neighbours (more "
                    "than {}): the particles have collapsed",
                    who(r.max_neighbours_at), r.max_neighbours, kMaxNeighbours));
  const bool all = !all_rows_healthy_;
  const std::size_t n_rows = all ? n_owned_ : changed.size();
  const std::pair<const char*, int> checked[] = {
      {"position", D}, {"velocity", D}, {"rho", 1}, {"e", 1}, {"p", 1}, {"h", 1}, {"s", 6}};
  constexpr std::size_t kChecked = std::size(checked);
  const double* field[kChecked];
  for (std::size_t k = 0; k < kChecked; ++k)
    field[k] = p_.has(checked[k].first) ? p_.real(checked[k].first).data() : nullptr;
  const double* rho = p_.real("rho").data();
  const double* h = p_.real("h").data();
  const double* x = p_.real("position").data();
  const auto outside = [&](std::size_t i, int k) {
    const double xk = x[i * D + std::size_t(k)];
    return xk < setup_.domain_lo[std::size_t(k)] || xk > setup_.domain_hi[std::size_t(k)];
  };
  const auto crossed_axis = [&](std::size_t i) { return G::axisymmetric && !(x[i * D] > 0.0); };
  std::size_t first[kChecked + 1];  // per field, then the state test; n_owned_: none
  std::fill_n(first, kChecked + 1, n_owned_);
#pragma omp parallel for schedule(static) \
    reduction(min                         \
              : first[:kChecked + 1]) if (n_rows >= kMinParallelParticles)
  for (std::size_t n = 0; n < n_rows; ++n) {
    const std::size_t i = all ? n : std::size_t(changed[n]);
    for (std::size_t k = 0; k < kChecked; ++k) {
      if (!field[k]) continue;
      const std::size_t nc = std::size_t(checked[k].second);
      for (std::size_t c = 0; c < nc; ++c)
        if (!finite(field[k][i * nc + c])) {
          first[k] = std::min(first[k], i);
          break;
        }
    }
    bool bad = !(rho[i] > 0.0) || !(h[i] > 0.0) || crossed_axis(i);
    for (int k = 0; k < D; ++k)
      bad = bad || outside(i, k);
    if (bad) first[kChecked] = std::min(first[kChecked], i);
  }
  for (std::size_t k = 0; k < kChecked; ++k)
    if (first[k] < n_owned_)
      throw RunError(fmt::format("stage 'health', {}, field '{}': not finite", who(first[k]),
                                 checked[k].first));
  const std::size_t i = first[kChecked];
  if (i == n_owned_) {
    all_rows_healthy_ = true;
    return;
  }
  if (!(rho[i] > 0.0))
    throw RunError(
        fmt::format("stage 'health', {}, field 'rho': {} is not positive", who(i), rho[i]));
  if (!(h[i] > 0.0))
    throw RunError(fmt::format("stage 'health', {}, field 'h': {} is not positive", who(i), h[i]));
  for (int k = 0; k < D; ++k)
    if (outside(i, k))
      throw RunError(
          fmt::format("stage 'health', {}, field 'position': component {} = {} m "
                      "left the domain",
                      who(i), k, x[i * D + std::size_t(k)]));
  throw RunError(
      fmt::format("stage 'health', {}, field 'position': r = {} m crossed the "
                  "axis",
                  who(i), x[i * D]));
}

// The union of the two stages' active lists (both ascending), serial: its cost follows the
// active rows.
template <class G>
void GeometrySolver<G>::list_changed_rows(const std::vector<std::uint32_t>& predictor_rows) {
  changed_rows_.clear();
  std::set_union(predictor_rows.begin(), predictor_rows.end(), rates_h_.active.begin(),
                 rates_h_.active.end(), std::back_inserter(changed_rows_));
}

template <class G>
StepReport GeometrySolver<G>::step(double dt_cap) {
  if (lagged()) return step_lagged(dt_cap);
  if (leapfrog()) return step_leapfrog(dt_cap);
  const DtVote vote = next_dt();                    // also computes rates_n_
  const bool healthy_at_start = all_rows_healthy_;  // a rolled-back attempt may not keep it
  StepReport report = limited_by(vote, dt_cap);
  double dt = report.limiting.value;
  // state_n (the fields a step writes), also the rollback copy.
  const Particles& start = kept_start_copy(true);
  for (;;) {
    if (!(dt >= setup_.numerics.dt_min)) {
      roll_back(start);
      all_rows_healthy_ = healthy_at_start;
      rates_valid_ = false;
      throw collapse_error(dt, report);
    }
    std::string rejected;
    try {
      advance(start, rates_n_, 0.5 * dt, rates_n_.active);
      // The corrector's rates need the quiet flags of the start state, which the predictor's
      // rates (rates_n_, always of the start state of the step) carry.
      compute_rates(rates_h_, rates_n_.quiet.data());
      list_changed_rows(rates_n_.active);
      predictor_rows_ = &rates_n_.active;
      advance(start, rates_h_, dt, changed_rows_);
      predictor_rows_ = nullptr;
      rejected = checked_end_state(start, dt, report);
    } catch (...) {
      predictor_rows_ = nullptr;
      roll_back(start);
      all_rows_healthy_ = healthy_at_start;
      rates_valid_ = false;
      throw;
    }
    if (rejected.empty()) break;
    roll_back(start);  // rates_n_ still belong to the start state
    all_rows_healthy_ = healthy_at_start;
    ++report.rejections;
    report.limiting.reason +=
        fmt::format("; step rejected at {:.4g} s: {}; reduced to {:.4g} s", dt, rejected, 0.5 * dt);
    dt *= 0.5;
  }
  finish_step(report, dt, summed_boundary_power(rates_h_));
  rates_valid_ = false;  // rates_n_ belong to the start state: the next step evaluates anew
  return report;
}

template <class G>
std::string GeometrySolver<G>::checked_end_state(const Particles& start, double dt,
                                                 const StepReport& report) {
  StageTimer t(timers_, "health");
  health_check(rates_h_, changed_rows_);
  std::string rejected = step_rejection(start, dt);
  if (!rejected.empty() && report.rejections == kMaxStepRejections)
    throw RunError(fmt::format("stage 'dt', step rejected {} times, last at dt = {} s: {}",
                               report.rejections + 1, dt, rejected));
  return rejected;
}

template <class G>
StepReport GeometrySolver<G>::limited_by(const DtVote& vote, double dt_cap) const {
  StepReport report;
  report.limiting = vote;
  if (dt_cap < 0.0)
    report.limiting = {kForcedStepSign * dt_cap, "forced step"};
  else if (dt_cap < vote.value)
    report.limiting = {dt_cap, "caller's cap"};
  return report;
}

template <class G>
RunError GeometrySolver<G>::collapse_error(double dt, const StepReport& report) const {
  return RunError(fmt::format("stage 'dt', time step collapse: {} s below dt_min = {} s, set by {}",
                              dt, setup_.numerics.dt_min, report.limiting.reason));
}

template <class G>
double GeometrySolver<G>::summed_boundary_power(const Rates& r) const {
  // Over the active rows, in the order of all rows: a dormant row's power is +0, which leaves
  // any sum as it is (a sum begun at +0 is never -0), so the same bits.
  double power = 0.0;
  for (const std::uint32_t i : r.active)
    power += r.boundary_power[i];
  return power;
}

template <class G>
void GeometrySolver<G>::finish_step(StepReport& report, double dt, double boundary_power) {
  report.limiting.value = dt;
  ghosts_behind_ = true;  // refreshed when next read (the ghosts_behind_ comment)
  // Isolated particles (fragments that flew off) are not an error: counted for the log.
  report.isolated = list_counts_.empty;
  clock_.boundary_work += dt * boundary_power;
  clock_.time += dt;
  clock_.steps += 1;
  clock_.last_dt = dt;
  report.dt = dt;
}

// Lagged-midpoint (numerics.integrator): one evaluation per step, at the half state predicted
// from the previous step's half-step rates (geometry_solver.hpp). Everything else is as in
// step(): dormant rows, the changed rows, the health check, the rejection and rollback.
template <class G>
void GeometrySolver<G>::list_start_quiet() {
  if (!dormancy_applies()) return;  // find_dormant ignores the flags then
  if (rates_at_start_) {
    // The rates are of this state: their flags are the start state's. A copy, since the
    // evaluation at the half state writes rates_h_.quiet while it reads these.
    start_quiet_ = rates_h_.quiet;
    return;
  }
  // Rows not written since the last evaluation hold the state it flagged; the others (the
  // last step's changed rows) are tested again, as find_dormant would.
  const View w = view();
  const bool all = rows_written_.size() != n_owned_ || rates_h_.quiet.size() != n_owned_;
  start_quiet_.resize(n_owned_);
#pragma omp parallel for schedule(static) if (n_owned_ >= kMinParallelParticles)
  for (std::size_t i = 0; i < n_owned_; ++i)
    start_quiet_[i] = (all || rows_written_[i]) ? quiet_row(w, i) : rates_h_.quiet[i];
}

template <class G>
StepReport GeometrySolver<G>::step_lagged(double dt_cap) {
  const DtVote vote = next_dt();  // the latest rates: of the last half state, or of this state
  const bool healthy_at_start = all_rows_healthy_;
  StepReport report = limited_by(vote, dt_cap);
  double dt = report.limiting.value;
  const Particles& start = kept_start_copy(true);
  const auto fail = [&] {
    predictor_rows_ = nullptr;
    roll_back(start);
    all_rows_healthy_ = healthy_at_start;
    rates_valid_ = false;  // rates_h_ now belong to an abandoned half state
  };
  for (;;) {
    if (!(dt >= setup_.numerics.dt_min)) {
      fail();
      throw collapse_error(dt, report);
    }
    std::string rejected;
    try {
      if (!rates_valid_) {
        // A rejected attempt's evaluation replaced the carried rates: start afresh from the
        // rates of the start state (one more evaluation, rare).
        compute_rates(rates_h_, nullptr);
        rates_valid_ = rates_at_start_ = true;
      }
      list_start_quiet();
      // After a restore the predictor comes before any evaluation: every row counts as written.
      if (rows_written_.size() != n_owned_) rows_written_.assign(n_owned_, 1);
      // The predictor writes the rows active in the rates it takes: a row dormant there has
      // zero rates and its start state.
      advance(start, rates_h_, 0.5 * dt, rates_h_.active);
      compute_rates(rates_h_, start_quiet_.empty() ? nullptr : start_quiet_.data());
      rates_at_start_ = false;
      // rates_h_.written is now the active list the predictor took.
      list_changed_rows(rates_h_.written);
      predictor_rows_ = &rates_h_.written;
      advance(start, rates_h_, dt, changed_rows_);
      predictor_rows_ = nullptr;
      rejected = checked_end_state(start, dt, report);
    } catch (...) {
      fail();
      throw;
    }
    if (rejected.empty()) break;
    fail();
    ++report.rejections;
    report.limiting.reason +=
        fmt::format("; step rejected at {:.4g} s: {}; reduced to {:.4g} s", dt, rejected, 0.5 * dt);
    dt *= 0.5;
  }
  finish_step(report, dt, summed_boundary_power(rates_h_));
  rates_valid_ = true;  // rates_h_ drive the next step's predictor
  return report;
}

// The carried rates, by name; all the predictor and the votes read (dormant as 0 / 1), plus
// balsara, which forces() reads for dormant rows too.
template <class G>
Solver::Carried GeometrySolver<G>::carried() const {
  if (leapfrog()) {
    if (!rates_valid_) return {};
    // The first kick of the next step: dvdt, dedt and the boundary power of the last
    // evaluation (the votes read dvdt too).
    Solver::Carried out = {{"dvdt", rates_n_.dvdt},
                           {"dedt", rates_n_.dedt},
                           {"boundary_power", rates_n_.boundary_power}};
    if (setup_.numerics.xsph != 0.0) out.emplace_back("dxdt", rates_n_.dxdt);  // XSPH term
    return out;
  }
  if (!lagged() || !rates_valid_ || rates_at_start_) return {};  // nothing carried
  const Rates& r = rates_h_;
  Solver::Carried out;
  out.emplace_back("dxdt", r.dxdt);
  out.emplace_back("dvdt", r.dvdt);
  out.emplace_back("drhodt", r.drhodt);
  out.emplace_back("dedt", r.dedt);
  out.emplace_back("dhdt", r.dhdt);
  out.emplace_back("grad_v", r.grad_v);
  out.emplace_back("balsara", r.balsara);
  out.emplace_back("dormant", std::vector<double>(r.dormant.begin(), r.dormant.end()));
  return out;
}

template <class G>
void GeometrySolver<G>::restore_carried(const Solver::Carried& carried) {
  Rates& r = leapfrog() ? rates_n_ : rates_h_;
  r.resize(n_owned_);
  std::vector<double> dormant;
  const auto take = [&](const std::string& name, std::vector<double>& into, std::size_t per) {
    for (const auto& [n, data] : carried)
      if (n == name) {
        if (data.size() != per * n_owned_)
          throw InputError("", 0, "carried/" + name,
                           fmt::format("{} values for {} particles", data.size(), n_owned_));
        into = data;
        return;
      }
    throw InputError("", 0, "carried/" + name, "missing from the checkpoint");
  };
  if (leapfrog()) {
    take("dvdt", r.dvdt, D);
    take("dedt", r.dedt, 1);
    take("boundary_power", r.boundary_power, 1);
    if (setup_.numerics.xsph != 0.0) take("dxdt", r.dxdt, D);  // else 0: no XSPH term
    // Every row counts as active and written: the next reset of these rates clears whatever
    // the next evaluation finds dormant.
    r.set_all_active(n_owned_);
    rates_valid_ = true;
    rates_at_start_ = false;
    return;
  }
  take("dxdt", r.dxdt, D);
  take("dvdt", r.dvdt, D);
  take("drhodt", r.drhodt, 1);
  take("dedt", r.dedt, 1);
  take("dhdt", r.dhdt, r.with_dhdt ? 1 : 0);
  take("grad_v", r.grad_v, Rates::kGradSize);
  take("balsara", r.balsara, r.with_balsara ? 1 : 0);
  take("dormant", dormant, 1);
  r.quiet.assign(n_owned_, 0);  // not read: every row counts as written after a restore
  r.dormant.resize(n_owned_);
  // The quiet classes of the restored state, which list_active_and_moving reads.
  const View w = view();
  quiet_rows_.resize(p_.size());
  may_wake_.clear();
  for (std::size_t i = 0; i < n_owned_; ++i) {
    r.dormant[i] = dormant[i] != 0.0;
    quiet_rows_[i] = quiet_row(w, i);
  }
  list_active_and_moving(r);
  rates_valid_ = true;
  rates_at_start_ = false;
}

template <class G>
Totals GeometrySolver<G>::totals() const {
  Totals t;
  const auto& m = p_.real("mass");
  const auto& v = p_.real("velocity");
  const auto& e = p_.real("e");
  const auto& rho = p_.real("rho");
  const double* c = p_.has("c") ? p_.real("c").data() : nullptr;
  for (std::size_t i = 0; i < n_owned_; ++i) {
    t.mass += m[i];
    const Eigen::Map<const Vec> vi(&v[i * D]);
    // RZ: the radial momentum of a ring is zero by symmetry; only the axial one is reported.
    for (int k = G::axisymmetric ? 1 : 0; k < D; ++k)
      t.momentum[std::size_t(k)] += m[i] * vi[k];
    t.kinetic_energy += 0.5 * m[i] * vi.squaredNorm();
    t.internal_energy += m[i] * e[i];
    if (c) t.damaged_volume += c[i] * m[i] / rho[i];
  }
  t.boundary_work = clock_.boundary_work;
  return t;
}

template class GeometrySolver<Line1D>;
template class GeometrySolver<PlaneStrain>;
template class GeometrySolver<Axisymmetric>;
template class GeometrySolver<Cartesian3D>;

std::unique_ptr<SolverCore> make_solver_core(SolverSetup setup, Particles particles,
                                             const Solver::Clock* restoring,
                                             const Solver::Carried* carried) {
  switch (setup.geometry) {
    case Geometry::kLine1D:
      return std::make_unique<GeometrySolver<Line1D>>(std::move(setup), std::move(particles),
                                                      restoring, carried);
    case Geometry::kPlane2D:
      return std::make_unique<GeometrySolver<PlaneStrain>>(std::move(setup), std::move(particles),
                                                           restoring, carried);
    case Geometry::kAxisymmetric2D:
      return std::make_unique<GeometrySolver<Axisymmetric>>(std::move(setup), std::move(particles),
                                                            restoring, carried);
    case Geometry::kCartesian3D:
      return std::make_unique<GeometrySolver<Cartesian3D>>(std::move(setup), std::move(particles),
                                                           restoring, carried);
  }
  throw std::logic_error("unknown geometry");
}

}  // namespace sphimpact::sph

// The public face of the SPH solver: construct from a setup and initial particles, then step.
// Geometry is chosen at run time here and is a compile-time traits type inside (solver.cpp
// instantiates one implementation per geometry); nothing outside sph/ sees the traits.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sph/particles.hpp"
#include "sph/setup.hpp"

namespace sphimpact::sph {

// One vote on the time step and why. The smallest vote wins and its reason is logged.
struct DtVote {
  double value = 1e30;  // s
  std::string reason;   // e.g. "CFL (particle 1234, c=5600 m/s)"
};

// Conserved totals, for summary.json and the conservation tests.
struct Totals {
  double mass = 0.0;                        // kg (per radian nowhere: RZ totals are full 2*pi)
  std::array<double, 3> momentum{0, 0, 0};  // kg m/s
  double kinetic_energy = 0.0;              // J
  double internal_energy = 0.0;             // J
  double boundary_work = 0.0;               // J done on the system by walls and fixed particles
  double damaged_volume = 0.0;              // m^3, volume weighted by c
};

struct StepReport {
  double dt = 0.0;  // the step just taken, s
  DtVote limiting;  // the vote that set it; its reason lists any rejected attempts
  // Attempts rejected by the step acceptance check (state restored, dt halved, retried):
  // dt outran the CFL limit of the end state, or rho / v changed too much in one step.
  int rejections = 0;
  // Owned particles without any neighbour (not even a ghost): fragments that flew off. Not
  // an error; reported so that the run log can say when matter separates.
  std::size_t isolated = 0;
};

class Solver {
 public:
  // Required initial fields in `initial` (components per geometry dimension D):
  //   "position" (D, m), "velocity" (D, m/s), "mass" (1, kg; RZ: full ring mass),
  //   "rho" (1, kg/m^3), "h" (1, m), int "material", "body", "id", "kind" (ParticleKind).
  // Optional: "p" (1, Pa) initial pressure, default 0.
  // The solver registers every other field its materials need (stress deviator, damage,
  // entropy, ...) and computes the initial material state.
  Solver(SolverSetup setup, Particles initial);
  ~Solver();
  Solver(Solver&&) noexcept;
  Solver& operator=(Solver&&) noexcept;

  // Advance one step; dt = min(all votes, dt_cap). Throws RunError on a health failure with
  // the state left as it was before the step.
  StepReport step(double dt_cap);
  // Tries exactly dt, ignoring the votes (tests: a step forced past the CFL limit). The step
  // acceptance check still applies: the step taken may be dt / 2^k (see StepReport).
  StepReport step_forced(double dt);

  DtVote next_dt() const;  // the votes for the next step, without taking it
  double time() const;
  long steps() const;
  const Particles& particles() const;
  Particles& particles();
  const SolverSetup& setup() const;
  Totals totals() const;
  // Frees what the solver keeps between steps only to save time (the leapfrog's start copy,
  // ~160 B per particle in 2D), so that writing output does not add its buffers on top; the
  // next step rebuilds it. Results do not change.
  void release_scratch();
  // Accumulated wall time per stage name ("neighbours", "sums", "material", "forces", ...), s.
  std::map<std::string, double> stage_seconds() const;

  // For checkpoints: the solver's own scalars besides the particle fields.
  struct Clock {
    double time = 0.0;
    long steps = 0;
    double last_dt = 0.0;
    double boundary_work = 0.0;
  };
  Clock clock() const;
  // For checkpoints: what the integrator carries from one step to the next besides the
  // particles, as named per-particle arrays (numerics.integrator = "lagged-midpoint": the
  // rates of the last step's half state; "leapfrog": the last evaluation's dv/dt, de/dt and
  // boundary power); empty for the midpoint scheme.
  using Carried = std::vector<std::pair<std::string, std::vector<double>>>;
  Carried carried() const;
  // Rebuilds from checkpointed particles, clock and carried arrays; gives bit-identical
  // continuation. Without the carried arrays a lagged-midpoint run starts its scheme afresh.
  static Solver restore(SolverSetup setup, Particles state, Clock clock, Carried carried = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  explicit Solver(std::unique_ptr<Impl> impl);
};

}  // namespace sphimpact::sph

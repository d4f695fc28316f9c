// The geometry-independent interface behind the Solver facade. One implementation per geometry
// traits type (geometry_solver.hpp), chosen at run time by make_solver_core().
#pragma once

#include <map>
#include <memory>
#include <string>

#include "sph/solver.hpp"

namespace sphimpact::sph {

class SolverCore {
 public:
  virtual ~SolverCore() = default;
  virtual StepReport step(double dt_cap) = 0;
  virtual DtVote next_dt() const = 0;
  virtual const Particles& particles() const = 0;
  virtual Particles& mutable_particles() = 0;  // invalidates cached rates
  virtual void release_scratch() = 0;          // Solver::release_scratch
  virtual const SolverSetup& setup() const = 0;
  virtual Totals totals() const = 0;
  virtual std::map<std::string, double> stage_seconds() const = 0;
  virtual Solver::Clock clock() const = 0;
  virtual Solver::Carried carried() const = 0;
  // Owned particles that were dormant (skipped, see Numerics::dormant_particles) in the last
  // rate evaluation.
  virtual std::size_t dormant_particles() const = 0;
};

// restoring == nullptr: a new run (initial material state computed from rho and p).
// Otherwise the particles are a checkpointed state continued from *restoring, with the
// integrator's carried arrays *carried (may be null or empty).
std::unique_ptr<SolverCore> make_solver_core(SolverSetup setup, Particles particles,
                                             const Solver::Clock* restoring,
                                             const Solver::Carried* carried = nullptr);

}  // namespace sphimpact::sph

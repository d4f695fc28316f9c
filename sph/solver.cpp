// The Solver facade: forwards to the geometry-specific core.
#include "sph/solver.hpp"

#include <stdexcept>

#include "sph/solver_core.hpp"

namespace sphimpact::sph {

struct Solver::Impl {
  std::unique_ptr<SolverCore> core;
};

Solver::Solver(SolverSetup setup, Particles initial)
    : impl_(std::make_unique<Impl>(
          Impl{make_solver_core(std::move(setup), std::move(initial), nullptr, nullptr)})) {}
Solver::Solver(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

StepReport Solver::step(double dt_cap) {
  if (!(dt_cap > 0.0)) throw std::invalid_argument("Solver::step: dt_cap must be positive");
  return impl_->core->step(dt_cap);
}
StepReport Solver::step_forced(double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("Solver::step_forced: dt must be positive");
  return impl_->core->step(-dt);  // the core reads a negative cap as a forced step
}
DtVote Solver::next_dt() const {
  return impl_->core->next_dt();
}
double Solver::time() const {
  return impl_->core->clock().time;
}
long Solver::steps() const {
  return impl_->core->clock().steps;
}
const Particles& Solver::particles() const {
  return impl_->core->particles();
}
Particles& Solver::particles() {
  return impl_->core->mutable_particles();
}
const SolverSetup& Solver::setup() const {
  return impl_->core->setup();
}
Totals Solver::totals() const {
  return impl_->core->totals();
}
void Solver::release_scratch() {
  impl_->core->release_scratch();
}
std::map<std::string, double> Solver::stage_seconds() const {
  return impl_->core->stage_seconds();
}
Solver::Clock Solver::clock() const {
  return impl_->core->clock();
}

Solver::Carried Solver::carried() const {
  return impl_->core->carried();
}

Solver Solver::restore(SolverSetup setup, Particles state, Clock clock, Carried carried) {
  return Solver(std::make_unique<Impl>(
      Impl{make_solver_core(std::move(setup), std::move(state), &clock, &carried)}));
}

}  // namespace sphimpact::sph

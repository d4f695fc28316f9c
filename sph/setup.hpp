// What the solver is given: geometry, numerical options, materials, boundaries. Filled by the
// scene parser (app/) or directly by tests. All SI.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "material/material.hpp"

namespace sphimpact::sph {

enum class Geometry { kLine1D, kPlane2D, kAxisymmetric2D, kCartesian3D };

enum class KernelKind { kCubicSpline, kWendlandC2, kWendlandC4 };
enum class DensityMode { kContinuity, kSummation };
// Consistency order of the corrected velocity gradient (with kernel_gradient_correction).
enum class GradientOrder { kLinear, kQuadratic };
// Time integrator (GeometrySolver::step). kMidpoint: predictor-corrector with two rate
// evaluations a step, the predictor from the rates of the start state. kLaggedMidpoint: the same
// corrector (state_n+1 = state_n + dt rates(state_h)), with the half state predicted from the
// previous step's half-step rates, so one evaluation a step; second order, but on an undamped
// oscillator it is Adams-Bashforth 2 (docs/solver.md, Time step), less stable than the midpoint.
// kLeapfrog: kick-drift-kick with the material update between the two pair loops of its one
// evaluation (sph/leapfrog.cpp); on an undamped oscillator it is the Stoermer-Verlet scheme
// (stable to omega dt = 2, no growth). The default: one evaluation a step at the midpoint's
// accuracy and CFL (docs/solver.md, "Kick-drift-kick").
enum class Integrator { kMidpoint, kLaggedMidpoint, kLeapfrog };

struct Numerics {
  KernelKind kernel = KernelKind::kWendlandC2;
  double h_over_dx = 1.3;  // smoothing length over particle spacing
  double cfl = 0.3;        // Courant number on the longitudinal sound speed
  double av_alpha = 1.0;   // Monaghan artificial viscosity, linear term
  double av_beta = 2.0;    // quadratic term
  bool balsara = false;    // Balsara switch on the viscosity
  // Compression switch: the viscosity acts only on particles whose velocity divergence is
  // negative (a pair gets the mean of its two factors, as with Balsara). Isochoric plastic flow
  // (Taylor bar foot) has pairs approaching along the compression axis without any volume
  // change; the pair viscosity would dissipate part of the plastic flow's energy there.
  bool viscosity_compression_switch = false;
  double artificial_stress = 0.3;    // Monaghan/Gray epsilon; 0 switches it off
  double artificial_stress_n = 4.0;  // exponent of the kernel ratio
  // Stiffness-form hourglass control (0 switches it off; the coefficient alpha_hg, in
  // [0, 1]): a pair force against Delta_ij = X_ji - A_ij x_ji, the part of the pair's offset in
  // the reference (initial) configuration X that the corrected gradient A = grad_x X of the
  // reference map, averaged over the pair, does not explain. Zero for any reference map the
  // gradient reproduces (linear with the linear correction; quadratic with the quadratic one,
  // which includes pure bending), so a smooth deformation feels it only at third order; the
  // odd-even (zero-energy) modes that no collocation gradient sees get a stiffness. The pair
  // force is that of the energy (alpha_hg / 4) sum_i V_i sum_j V_j W_ij rho c^2 |Delta_ij /
  // r_ij|^2 with A, W, c and rho held fixed (after Ganzenmueller 2015, whose total-Lagrangian
  // form is here a reference map fitted in the current configuration): antisymmetric (momentum
  // to round-off), its work paired with the internal energy. The particles get a state field
  // `reference_position` (their position when the solver starts without it). In place of the
  // artificial stress the oscillating plate's period is +0.14% (alpha_hg 1) and +0.50% (0.1)
  // at 6 particles through the thickness, -0.09% (1) at 8, against +4.85% and +5.25% with
  // artificial stress 0.3 and +23% (first quarter period) with neither (docs/solver.md).
  // Off by default: the reference configuration means little once a body fragments.
  double hourglass_stiffness = 0.0;
  double xsph = 0.0;  // XSPH epsilon; 0 switches it off
  bool kernel_gradient_correction = true;
  DensityMode density = DensityMode::kContinuity;
  Integrator integrator = Integrator::kLeapfrog;
  double neighbour_skin = 0.2;    // skin as a fraction of h; lists reused within skin/2
  double dt_max = 1e30;           // s
  double dt_min = 1e-15;          // s; a vote below this is a dt collapse and stops the run
  bool dormant_particles = true;  // skip particles no wave has reached (at rest or moving rigidly)
  // Added by the SPH engineer: evolve h with density, dh/dt = -h/(D rho) drho/dt, so that h
  // stays h_over_dx times the local spacing (gas problems with large density ratios, e.g. Sod).
  bool adaptive_h = false;
  // Added by the second SPH engineer: use the adjoint of the kernel-gradient-corrected velocity
  // gradient (the one the material laws get) in momentum and energy, Bonet & Lok (1999):
  // a_i = sum_j m_j (S_i C_i + S_j C_j) grad W_ij / (eta_i eta_j), C = M^-T, and
  // de_i/dt = sigma_i : (corrected grad v_i) / rho_i. Momentum stays exactly conserved, and the
  // stress power the laws see equals the work of the forces. Without it the force on a particle
  // near a free surface comes from a truncated kernel sum (M_xx ~ 0.76 on the surface row of a
  // lattice at h/dx 1.3), so the outer fibres of a bent solid push back too weakly: the
  // oscillating plate's period is 24.6% long at 6 particles through the thickness (16.2% with
  // this on) and 15.4% at 10 (8.3%). Requires kernel_gradient_correction. Off by default until
  // the other problems are re-measured with it (Taylor bar RZ: 17.92 mm against 17.73 mm).
  // Continuity keeps the raw gradient: the corrected divergence there lengthened the plate's
  // period (6 particles, no artificial stress: 14.1% against 11.5%).
  bool corrected_momentum = false;
  // Order of the corrected velocity gradient. kLinear: Randles-Libersky, grad v = L M^-1, exact
  // for linear fields. kQuadratic: a moving-least-squares fit of v_j - v_i over the Taylor
  // monomials up to second order (GeometryTraits::taylor_basis; 5 terms in 2D, 9 in 3D) with
  // the kernel as weight, exact for quadratic fields also at free surfaces, where the one-sided
  // support biases the linear one by O(h) for the curvature terms (a bending plate's outer
  // fibres read the strain of a point O(h) inside). With corrected_momentum the force is the
  // adjoint of this gradient: momentum and energy stay exactly conserved. Rows whose moment
  // matrix is singular (fewer than ~6 neighbours in 2D) fall back to the linear correction.
  GradientOrder gradient_order = GradientOrder::kLinear;
};

enum class BoundaryKind {
  kRigidWall,      // frictionless wall: particles on the open side, reflected ghosts behind
  kSymmetryPlane,  // mirror symmetry: reflected ghosts, no flux across
};

struct BoundarySpec {
  BoundaryKind kind = BoundaryKind::kRigidWall;
  std::array<double, 3> point{0, 0, 0};   // a point on the plane (first D entries used)
  std::array<double, 3> normal{1, 0, 0};  // unit normal into the material
  std::string name;                       // for messages
};

struct SolverSetup {
  Geometry geometry = Geometry::kCartesian3D;
  Numerics numerics;
  std::vector<material::Material> materials;  // particle field "material" indexes this
  std::vector<BoundarySpec> boundaries;       // the RZ axis is implicit in kAxisymmetric2D
  std::array<double, 3> domain_lo{-1e30, -1e30, -1e30};  // particles leaving it stop the run
  std::array<double, 3> domain_hi{1e30, 1e30, 1e30};
};

constexpr int dimension(Geometry g) {
  switch (g) {
    case Geometry::kLine1D:
      return 1;
    case Geometry::kPlane2D:
    case Geometry::kAxisymmetric2D:
      return 2;
    case Geometry::kCartesian3D:
      return 3;
  }
  return 3;
}

}  // namespace sphimpact::sph

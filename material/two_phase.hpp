// The two-phase (virgin / crushed) damage model of the seed report, as read cleanly in
// docs/model.md: exact homogenisation of the phase moduli, the thermodynamic potential
// e(rho, e_ij, c, S), rate-sensitive Maxwell relaxation and the damage kinetics dc/dt = -psi.
//
// The state carried per point is (rho, e, s_ij, c, S); the elastic strain deviator is
// e_ij = s_ij / (2 G(c) rho0), so damage at fixed e_ij softens s_ij at once.
#pragma once

#include "material/point_state.hpp"

namespace sphimpact::material {

// All SI, after the one conversion at input (library.cpp).
struct TwoPhaseParameters {
  struct Phase {
    double K = 0.0;      // bulk modulus, Pa
    double G = 0.0;      // shear modulus, Pa
    double cv = 0.0;     // specific heat, J/(kg K)
    double gamma = 0.0;  // Grueneisen parameter, 1
    double Y1 = 0.0;     // yield (effective stress) at strain rate 10^L1, Pa
    double Y2 = 0.0;     // yield at strain rate 10^L2, Pa
  };
  double rho0 = 0.0;  // reference density of both phases, kg/m^3
  Phase virgin, crushed;
  double L1 = 0.0, L2 = 0.0;    // log10 of the two calibration strain rates in 1/s
  double c_eps = 0.0;           // seed c_eps, 1
  double A_S = 0.0, A_P = 0.0;  // damage mode weights (shear, pressure), 1
  double sigma_p = 0.0;         // shear-mode threshold on sigma_max - sigma_min, Pa
  double sigma_crit = 0.0;      // below it the kinetics are frozen, Pa
  double n = 1.0;               // exponent of the virgin-phase kinetics, 1
  double sigma_star = 1.0;      // sigma_* of the virgin-phase kinetics, Pa
  double sigma_0 = 1.0;         // sigma_0 of the crushed-phase kinetics, Pa
  double A_c0 = 0.0;            // kinetic coefficient, s/m^2 (q in J/kg)
  double p_initial = 0.0;       // seed PRS0: initial pressure, Pa
  double tensile_limit = 0.0;   // seed YST: tensile mean stress at which c -> 1, Pa (inf: none)
  double T0 = 293.0;            // reference temperature, K
  double tau_min = 1e-10;       // bounds on the relaxation times, s
  double tau_max = 1e10;
};

// Mixture moduli at c and their c-derivatives. P = -M12 (K), Omega = M22 (K^2 m^3/J).
struct TwoPhaseModuli {
  double K, G, P, Omega;
};

class TwoPhase {
 public:
  static constexpr unsigned needs = kNeedsDeviator | kNeedsDamage | kNeedsEntropy;
  static constexpr int kMaxRelaxationIterations = 40;

  TwoPhase() = default;
  explicit TwoPhase(const TwoPhaseParameters& parameters);  // precomputes derived constants

  const TwoPhaseParameters& parameters() const { return par_; }
  double reference_density() const { return par_.rho0; }
  double initial_pressure() const { return par_.p_initial; }

  // --- mixture (model.md section 2) ---
  TwoPhaseModuli moduli(double c) const;
  TwoPhaseModuli moduli_derivative(double c) const;

  // --- equation of state (section 3). Je = e_ij e_ij, e_ij = s_ij / (2 G rho0). ---
  double energy(double rho, double Je, double c, double S) const;
  double pressure(double rho, double c, double S) const;
  double temperature(double rho, double c, double S) const;
  double structural_stress(double rho, double Je, double c, double S) const;  // q = de/dc
  // The root of the quadratic with T > 0; throws StateError if there is none.
  double entropy_from_energy(double rho, double e, double Je, double c) const;
  double bulk_sound_speed(double rho, double c, double S) const;
  double longitudinal_sound_speed(double rho, double c, double S) const;
  // State at rho and temperature T with no deviator (for drivers and set-ups).
  PointState state_at_temperature(double rho, double T, double c = 0.0) const;

  // --- relaxation (section 4) ---
  double relaxation_time(int phase, double sigma_e) const;  // phase 1 or 2, bounded
  // Solves sigma + dt F(sigma) sigma = sigma_trial (Newton in ln(dt F), safeguarded by
  // bisection; docs/model.md D7). Returns the relaxed effective stress; *iterations (if
  // given) the iterations used, or -1 if not converged.
  double relax(double sigma_trial, double c, double dt, int* iterations = nullptr) const;
  double rate_coefficient_a(int phase) const { return phase == 1 ? a_[0] : a_[1]; }
  double rate_coefficient_b(int phase) const { return phase == 1 ? b_[0] : b_[1]; }

  // --- damage (section 5) ---
  // The kinetics' driving stress sigma = A_S H(smax - smin - sigma_p) sigma_e + A_P H(p) p.
  double damage_driver(const Mat3& s, double p) const;
  // Coefficient r = A_c0 max(-q, 0) psi_0 of dc/dt = r (c + c_eps)(1 - c), with rho, e_ij, S
  // frozen and the stress taken at c. spread_e = eig_max - eig_min of e_ij; x = ln(rho/rho0),
  // given by the caller so that the kinetics' substeps do not take the logarithm again.
  struct FrozenMechanics {
    double rho, x, Je, spread_e, S;
  };
  double damage_coefficient(const FrozenMechanics& m, double c) const;
  double damage_rate(const FrozenMechanics& m, double c) const;  // dc/dt
  // Advances c over dt with the mechanics frozen; bounded in [0, 1] and monotone for any dt.
  double advance_damage(const FrozenMechanics& m, double c, double dt) const;

  // --- the law ---
  PointState initial_state(double rho, double p) const;
  void update(PointState& st, const StepKinematics& k) const;

 private:
  // S_known: the entropy at st.c, x, e and Je if the caller has it (update() at unchanged c).
  void finish(PointState& st, double Je, double x, const double* S_known = nullptr) const;
  TwoPhaseModuli moduli_derivative(const TwoPhaseModuli& m) const;
  TwoPhaseModuli mixture_moduli_(double c) const;  // what moduli(c) returns, evaluated
  double log_density_ratio(double rho) const;      // x = ln(rho/rho0); StateError if rho <= 0
  // EOS kernels at given moduli and x (update() evaluates the moduli once per c).
  double energy_(const TwoPhaseModuli& m, double x, double Je, double S) const;
  double pressure_(const TwoPhaseModuli& m, double rho, double x, double S) const;
  double temperature_(const TwoPhaseModuli& m, double x, double S) const;
  double structural_stress_(const TwoPhaseModuli& d, double x, double Je, double S) const;
  double entropy_(const TwoPhaseModuli& m, double rho, double x, double e, double Je,
                  double c) const;
  bool entropy_root_(const TwoPhaseModuli& m, double x, double e, double Je, double& S) const;
  double cavitated_log_density_(const TwoPhaseModuli& m, double x, double e) const;
  double bulk_sound_speed_(const TwoPhaseModuli& m, double x, double S) const;
  double longitudinal_sound_speed_(const TwoPhaseModuli& m, double rho, double x, double S) const;
  double spread_for_switch(const Mat3& s, double e_scale, double Je, double scale_low,
                           double scale_high) const;
  // damage_coefficient() from the moduli m = moduli(c) and the pressure p at c; q = de/dc there
  // if the caller has it (finish() has), else nullptr and it is evaluated when needed.
  double damage_coefficient_(const TwoPhaseModuli& m, double p, const double* q,
                             const FrozenMechanics& f, double c) const;
  // dc/dt = r (c + c_eps)(1 - c) from the coefficient r.
  double rate_from_coefficient_(double r, double c) const {
    return r * (c + par_.c_eps) * (1.0 - c);
  }

  TwoPhaseParameters par_;
  // Derived constants: phase compliances N_k = M_k^-1 (symmetric 2x2: n11, n12, n22).
  double n1_[3] = {0, 0, 0}, dn_[3] = {0, 0, 0};  // N_1 and N_2 - N_1
  double inv_G1_ = 0.0, d_inv_G_ = 0.0;           // 1/G_1 and 1/G_2 - 1/G_1
  double a_[2] = {0, 0}, b_[2] = {0, 0};          // tau_k = exp(a_k - b_k sigma_e)
  double log_inv_tau_min_ = 0.0, log_inv_tau_max_ = 0.0;
  // moduli(0), the virgin solid's, kept: most points are undamaged, and the mixture's four
  // divisions were taken three or four times per update.
  TwoPhaseModuli virgin_moduli_{};
};

}  // namespace sphimpact::material

// The two-phase damage model: mixture, EOS, relaxation, damage kinetics and the update.
// Equations and decisions: docs/model.md.
#include "material/two_phase.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "material/deviator.hpp"
#include "material/errors.hpp"

namespace sphimpact::material {
namespace {

constexpr double kLn10 = 2.302585092994046;

// Deep tension can make dp/drho|_S negative; the CFL vote still needs a speed. The floor is
// this fraction of K(c)/rho0 (documented in docs/model.md).
constexpr double kMinBulkSoundFraction = 1e-2;

// Relaxation Newton: converged when the step in ln(lambda) is below this (a relative error of
// 1e-13 in lambda, far below that in the relaxed stress).
constexpr double kRelaxLogTolerance = 1e-13;
// ln(1e-13): below it, relaxation over the step changes the stress by less than 1e-13.
constexpr double kNegligibleLogRelaxation = -29.933606208922594;

// Damage integration in z = ln((c + c_eps)/(1 - c)): local error tolerance on z (an error dz
// is a relative error (1 - c) dz in c), the first step's largest dz, the largest number of
// substeps, and the z beyond which c is 1 in double precision.
constexpr double kDamageTolerance = 1e-4;
constexpr double kDamageFirstStepDz = 0.5;
constexpr int kMaxDamageSubsteps = 2000;
constexpr double kZFullyCrushed = 40.0;
constexpr int kFreezeBisections = 60;
// Bisections for the cavitated matrix density: halves [x, 0] down to ~1e-18.
constexpr int kCavitationBisections = 60;

// Largest principal spread of a deviator over its effective stress (pure shear): 2/sqrt(3).
constexpr double kMaxSpreadOverSigmaE = 1.1547005383792517;

double concentration_from_z(double z, double c_eps) {
  if (z >= kZFullyCrushed) return 1.0;
  const double w = std::exp(z);
  return std::clamp((w - c_eps) / (1.0 + w), 0.0, 1.0);
}
double z_from_concentration(double c, double c_eps) {
  if (c >= 1.0) return kZFullyCrushed;
  return std::log((c + c_eps) / (1.0 - c));
}

}  // namespace

TwoPhase::TwoPhase(const TwoPhaseParameters& p) : par_(p) {
  const auto compliance = [&](const TwoPhaseParameters::Phase& ph, double* n) {
    const double pi = ph.gamma * p.T0;
    const double om = p.T0 / (p.rho0 * ph.cv);
    const double det = ph.K * om - pi * pi;
    n[0] = om / det;  // (M^-1)_11
    n[1] = pi / det;  // (M^-1)_12 (M_12 = -pi)
    n[2] = ph.K / det;
  };
  double n2[3];
  compliance(p.virgin, n1_);
  compliance(p.crushed, n2);
  for (int i = 0; i < 3; ++i)
    dn_[i] = n2[i] - n1_[i];
  inv_G1_ = 1.0 / p.virgin.G;
  d_inv_G_ = 1.0 / p.crushed.G - 1.0 / p.virgin.G;
  const auto calibrate = [&](const TwoPhaseParameters::Phase& ph, int k) {
    b_[k] = (std::log(ph.Y1 / ph.Y2) + (p.L2 - p.L1) * kLn10) / (ph.Y2 - ph.Y1);
    a_[k] = std::log(ph.Y1 / (3.0 * ph.G)) - p.L1 * kLn10 + b_[k] * ph.Y1;
  };
  calibrate(p.virgin, 0);
  calibrate(p.crushed, 1);
  log_inv_tau_min_ = -std::log(p.tau_max);  // smallest 1/tau
  log_inv_tau_max_ = -std::log(p.tau_min);  // largest 1/tau
  virgin_moduli_ = mixture_moduli_(0.0);
}

// ---------------------------------------------------------------- mixture
TwoPhaseModuli TwoPhase::moduli(double c) const {
  return c == 0.0 ? virgin_moduli_ : mixture_moduli_(c);
}

TwoPhaseModuli TwoPhase::mixture_moduli_(double c) const {
  const double n11 = n1_[0] + c * dn_[0], n12 = n1_[1] + c * dn_[1], n22 = n1_[2] + c * dn_[2];
  const double det = n11 * n22 - n12 * n12;
  return {n22 / det, 1.0 / (inv_G1_ + c * d_inv_G_), n12 / det, n11 / det};
}

// dM/dc = -M (N_2 - N_1) M, dG/dc = -G^2 (1/G_2 - 1/G_1).
TwoPhaseModuli TwoPhase::moduli_derivative(double c) const {
  return moduli_derivative(moduli(c));
}

TwoPhaseModuli TwoPhase::moduli_derivative(const TwoPhaseModuli& m) const {
  const double M11 = m.K, M12 = -m.P, M22 = m.Omega;
  const double A11 = dn_[0] * M11 + dn_[1] * M12, A12 = dn_[0] * M12 + dn_[1] * M22;  // dN M
  const double A21 = dn_[1] * M11 + dn_[2] * M12, A22 = dn_[1] * M12 + dn_[2] * M22;
  const double d11 = -(M11 * A11 + M12 * A21);
  const double d12 = -(M11 * A12 + M12 * A22);
  const double d22 = -(M12 * A12 + M22 * A22);
  return {d11, -m.G * m.G * d_inv_G_, -d12, d22};
}

// ---------------------------------------------------------------- EOS
// The kernels take the moduli at c and x = ln(rho/rho0), so that update() evaluates them once.
double TwoPhase::energy_(const TwoPhaseModuli& m, double x, double Je, double S) const {
  const double r0 = par_.rho0;
  return m.K * x * x / (2.0 * r0) + r0 * m.G * Je + m.P * x * S + r0 * m.Omega * S * S / 2.0 +
         par_.T0 * S;
}
double TwoPhase::pressure_(const TwoPhaseModuli& m, double rho, double x, double S) const {
  return m.K * (rho / par_.rho0) * x + m.P * rho * S;
}
double TwoPhase::temperature_(const TwoPhaseModuli& m, double x, double S) const {
  return par_.T0 + m.P * x + par_.rho0 * m.Omega * S;
}
double TwoPhase::structural_stress_(const TwoPhaseModuli& d, double x, double Je, double S) const {
  const double r0 = par_.rho0;
  return d.K * x * x / (2.0 * r0) + r0 * d.G * Je + d.P * x * S + r0 * d.Omega * S * S / 2.0;
}
double TwoPhase::entropy_(const TwoPhaseModuli& m, double rho, double x, double e, double Je,
                          double c) const {
  if (!std::isfinite(e)) throw StateError("two-phase EOS: energy is not a finite number");
  double S = 0.0;
  if (!entropy_root_(m, x, e, Je, S)) {
    throw StateError("two-phase EOS: energy " + std::to_string(e) +
                     " J/kg is below the cold energy at rho = " + std::to_string(rho) +
                     " kg/m^3, c = " + std::to_string(c) +
                     ": no entropy with a positive temperature exists");
  }
  return S;
}
double TwoPhase::log_density_ratio(double rho) const {
  if (!(rho > 0.0) || !std::isfinite(rho)) {
    throw StateError("two-phase EOS: density " + std::to_string(rho) +
                     " kg/m^3 is not a finite positive number");
  }
  return std::log(rho / par_.rho0);
}

double TwoPhase::energy(double rho, double Je, double c, double S) const {
  return energy_(moduli(c), log_density_ratio(rho), Je, S);
}
double TwoPhase::pressure(double rho, double c, double S) const {
  return pressure_(moduli(c), rho, log_density_ratio(rho), S);
}
double TwoPhase::temperature(double rho, double c, double S) const {
  return temperature_(moduli(c), log_density_ratio(rho), S);
}
double TwoPhase::structural_stress(double rho, double Je, double c, double S) const {
  return structural_stress_(moduli_derivative(c), log_density_ratio(rho), Je, S);
}
double TwoPhase::entropy_from_energy(double rho, double e, double Je, double c) const {
  return entropy_(moduli(c), rho, log_density_ratio(rho), e, Je, c);
}

double TwoPhase::bulk_sound_speed_(const TwoPhaseModuli& m, double x, double S) const {
  const double c2 = m.K / par_.rho0 * (1.0 + x) + m.P * S;  // dp/drho at fixed S, e_ij, c
  return std::sqrt(std::max(c2, kMinBulkSoundFraction * m.K / par_.rho0));
}
double TwoPhase::longitudinal_sound_speed_(const TwoPhaseModuli& m, double rho, double x,
                                           double S) const {
  const double cb = bulk_sound_speed_(m, x, S);
  return std::sqrt(cb * cb + 4.0 * m.G / (3.0 * rho));
}

double TwoPhase::bulk_sound_speed(double rho, double c, double S) const {
  return bulk_sound_speed_(moduli(c), log_density_ratio(rho), S);
}
double TwoPhase::longitudinal_sound_speed(double rho, double c, double S) const {
  return longitudinal_sound_speed_(moduli(c), rho, log_density_ratio(rho), S);
}

PointState TwoPhase::state_at_temperature(double rho, double T, double c) const {
  if (!(rho > 0.0) || !(T > 0.0)) throw StateError("two-phase: density and T must be positive");
  const TwoPhaseModuli m = moduli(c);
  PointState st;
  st.rho = rho;
  st.c = c;
  st.S = (T - par_.T0 - m.P * std::log(rho / par_.rho0)) / (par_.rho0 * m.Omega);
  st.e = energy(rho, 0.0, c, st.S);
  finish(st, 0.0, log_density_ratio(rho));
  return st;
}

// ---------------------------------------------------------------- relaxation
double TwoPhase::relaxation_time(int phase, double sigma_e) const {
  const int k = phase == 1 ? 0 : 1;
  const double log_inv_tau =
      std::clamp(b_[k] * sigma_e - a_[k], log_inv_tau_min_, log_inv_tau_max_);
  return std::exp(-log_inv_tau);
}

// With lambda = dt F(x) the relaxed stress is x = x* / (1 + lambda), and mu = ln(lambda)
// solves
//   phi(mu) = mu - ln(dt F(x* / (1 + e^mu))) = 0,
// phi increasing in mu, bracketed by [ln dt F(0), ln dt F(x*)]. Newton in mu starts from the
// upper end, which is already the root to first order when relaxation over the step is weak
// (the common case), and is guarded by bisection in mu. Working in ln(lambda) makes the
// iteration insensitive to the tens of orders of magnitude that tau spans, for any dt.
double TwoPhase::relax(double sigma_trial, double c, double dt, int* iterations) const {
  if (iterations) *iterations = 0;
  if (!(sigma_trial > 0.0) || !(dt > 0.0)) return sigma_trial;
  const TwoPhaseModuli m = moduli(c);
  const double w[2] = {m.G * (1.0 - c) / par_.virgin.G, m.G * c / par_.crushed.G};
  // ln F(x) and d ln F / dx.
  const auto log_rate = [&](double x, double& dlnF) {
    double F = 0.0, dF = 0.0;
    for (int k = 0; k < 2; ++k) {
      if (w[k] == 0.0) continue;
      const double arg = b_[k] * x - a_[k];
      const double clamped = std::clamp(arg, log_inv_tau_min_, log_inv_tau_max_);
      const double v = w[k] * std::exp(clamped);
      F += v;
      if (clamped == arg) dF += b_[k] * v;
    }
    dlnF = dF / F;
    return std::log(F);
  };
  const double log_dt = std::log(dt);
  double dlnF;
  double hi = log_dt + log_rate(sigma_trial, dlnF);  // phi(hi) >= 0
  if (hi < kNegligibleLogRelaxation) {  // lambda < 1e-13: the relaxed stress is x*, to 1e-13
    if (iterations) *iterations = 1;
    return sigma_trial / (1.0 + std::exp(hi));
  }
  double lo = log_dt + log_rate(0.0, dlnF);  // phi(lo) <= 0
  double mu = hi;
  double previous_phi = std::numeric_limits<double>::infinity();
  for (int it = 1; it <= kMaxRelaxationIterations; ++it) {
    const double lambda = std::exp(mu);
    const double x = sigma_trial / (1.0 + lambda);
    const double phi = mu - log_dt - log_rate(x, dlnF);
    if (phi < 0.0) {
      lo = mu;
    } else {
      hi = mu;
    }
    const double dphi = 1.0 + dlnF * sigma_trial * lambda / ((1.0 + lambda) * (1.0 + lambda));
    double next = mu - phi / dphi;
    // Bisect when Newton leaves the bracket or stalls (at the kink of the tau_min cap).
    const bool stalled = std::abs(phi) > 0.5 * previous_phi;
    previous_phi = std::abs(phi);
    if (!(next >= lo && next <= hi) || (stalled && it > 2)) next = 0.5 * (lo + hi);
    const bool converged =
        std::abs(next - mu) <= kRelaxLogTolerance || hi - lo <= kRelaxLogTolerance;
    mu = next;
    if (converged) {
      if (iterations) *iterations = it;
      return sigma_trial / (1.0 + std::exp(mu));
    }
  }
  if (iterations) *iterations = -1;
  return sigma_trial / (1.0 + std::exp(mu));
}

// ---------------------------------------------------------------- damage
double TwoPhase::damage_driver(const Mat3& s, double p) const {
  double sigma = 0.0;
  if (par_.A_S > 0.0) {
    Eigen::SelfAdjointEigenSolver<Mat3> eig;
    eig.computeDirect(s, Eigen::EigenvaluesOnly);
    const double spread = eig.eigenvalues()(2) - eig.eigenvalues()(0);  // = smax - smin
    if (spread > par_.sigma_p) sigma += par_.A_S * effective_stress(s);
  }
  if (p > 0.0) sigma += par_.A_P * p;
  return sigma;
}

double TwoPhase::damage_coefficient(const FrozenMechanics& f, double c) const {
  const TwoPhaseModuli m = moduli(c);
  return damage_coefficient_(m, pressure_(m, f.rho, f.x, f.S), nullptr, f, c);
}

double TwoPhase::damage_coefficient_(const TwoPhaseModuli& m, double p, const double* q,
                                     const FrozenMechanics& f, double c) const {
  const double scale = 2.0 * m.G * par_.rho0;  // s = scale * e_ij
  double sigma = 0.0;
  if (par_.A_S > 0.0 && scale * f.spread_e > par_.sigma_p) {
    sigma += par_.A_S * std::sqrt(1.5 * f.Je) * scale;
  }
  if (p > 0.0) sigma += par_.A_P * p;
  if (!(sigma >= par_.sigma_crit) || sigma <= 0.0) return 0.0;  // frozen below sigma_crit
  const double de_dc = q ? *q : structural_stress_(moduli_derivative(m), f.x, f.Je, f.S);
  if (de_dc >= 0.0) return 0.0;  // damage is irreversible: no healing (docs/model.md)
  const double psi0 =
      (1.0 - c) * std::pow(sigma / par_.sigma_star, par_.n) + c * (sigma / par_.sigma_0);
  return par_.A_c0 * (-de_dc) * psi0;
}

double TwoPhase::damage_rate(const FrozenMechanics& f, double c) const {
  return rate_from_coefficient_(damage_coefficient(f, c), c);
}

// dz/dt = (1 + c_eps) r(c) in z = ln((c + c_eps)/(1 - c)): the logistic factor, which makes
// the equation stiff, is integrated exactly; the remaining r(c) varies smoothly and is
// integrated by an adaptive Heun-Euler pair. r >= 0, so z (hence c) never decreases, and the
// map z -> c keeps c in [0, 1] for any dt.
double TwoPhase::advance_damage(const FrozenMechanics& f, double c, double dt) const {
  if (!(dt > 0.0) || c >= 1.0) return c;
  const double L = 1.0 + par_.c_eps;
  double k1 = L * damage_coefficient(f, c);
  if (k1 <= 0.0) return c;
  double z = z_from_concentration(c, par_.c_eps);
  double t = 0.0;
  double h = std::min(dt, kDamageFirstStepDz / k1);
  for (int substep = 0; substep < kMaxDamageSubsteps && t < dt; ++substep) {
    h = std::min(h, dt - t);
    const double z_euler = z + h * k1;
    const double k2 = L * damage_coefficient(f, concentration_from_z(z_euler, par_.c_eps));
    if (k2 <= 0.0) {
      // The kinetics switch off (sigma falls below sigma_crit or q turns non-negative) before
      // z_euler: locate that boundary z* by bisection and stop there. It is reached within
      // this step (z + h k1 > z*), and c stays frozen beyond it.
      double z_on = z, z_off = z_euler;
      for (int i = 0; i < kFreezeBisections; ++i) {
        const double mid = 0.5 * (z_on + z_off);
        (damage_coefficient(f, concentration_from_z(mid, par_.c_eps)) > 0.0 ? z_on : z_off) = mid;
      }
      return std::max(c, concentration_from_z(z_on, par_.c_eps));
    }
    const double error = 0.5 * h * std::abs(k2 - k1);
    const double grow = error > 0.0 ? 0.9 * std::sqrt(kDamageTolerance / error) : 4.0;
    if (error <= kDamageTolerance) {
      z += 0.5 * h * (k1 + k2);
      t += h;
      if (z >= kZFullyCrushed) return 1.0;
      k1 = L * damage_coefficient(f, concentration_from_z(z, par_.c_eps));
      if (k1 <= 0.0) break;
      h *= std::min(grow, 4.0);
    } else {
      h *= std::max(grow, 0.2);
    }
  }
  // Budget spent (a full crush at a very large coefficient can use it; c is then 1 to
  // round-off anyway): finish with the coefficient frozen, still exact logistic growth.
  if (t < dt && k1 > 0.0) z += (dt - t) * k1;
  return std::max(c, concentration_from_z(z, par_.c_eps));  // max: round-off of z -> c
}

// ---------------------------------------------------------------- the law
PointState TwoPhase::initial_state(double rho, double p) const {
  if (!(rho > 0.0)) throw StateError("two-phase: initial density must be positive");
  const TwoPhaseModuli m = moduli(0.0);
  const double x = std::log(rho / par_.rho0);
  const double p_cold = m.K * (rho / par_.rho0) * x;
  PointState st;
  st.rho = rho;
  if (m.P == 0.0) {
    if (std::abs(p - p_cold) > 1e-9 * m.K) {
      throw StateError(
          "two-phase: with a zero Grueneisen parameter the pressure is fixed by "
          "the density; the given pressure does not match it");
    }
  } else {
    st.S = (p - p_cold) / (m.P * rho);
  }
  st.e = energy(rho, 0.0, 0.0, st.S);
  finish(st, 0.0, x);
  return st;
}

// The principal spread smax - smin of e_ij, for the shear-mode switch scale * spread > sigma_p
// with scale = 2 G(c) rho0 between scale_low and scale_high. The spread of a deviator lies in
// [sigma_e, 2 sigma_e / sqrt(3)] (uniaxial to pure shear), so the eigenvalues are only needed
// when sigma_p falls inside that band for some c; otherwise a bound decides the switch alike.
double TwoPhase::spread_for_switch(const Mat3& s, double e_scale, double Je, double scale_low,
                                   double scale_high) const {
  const double lower = std::sqrt(1.5 * Je), upper = kMaxSpreadOverSigmaE * lower;
  if (par_.A_S == 0.0 || scale_low * lower > par_.sigma_p) return lower;
  if (scale_high * upper <= par_.sigma_p) return upper;
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(s, Eigen::EigenvaluesOnly);
  return (eig.eigenvalues()(2) - eig.eigenvalues()(0)) * e_scale;
}

void TwoPhase::update(PointState& st, const StepKinematics& k) const {
  if (!(st.c >= 0.0 && st.c <= 1.0)) {
    throw StateError("two-phase: concentration c = " + std::to_string(st.c) + " is outside [0, 1]");
  }
  const double c0 = st.c;
  const TwoPhaseModuli m0 = moduli(c0);
  const double sigma_trial = rotate_and_trial(st.s, k, m0.G);
  if (sigma_trial > 0.0) st.s *= relax(sigma_trial, c0, k.dt) / sigma_trial;

  // Damage with rho, e_ij and S frozen over the step (S from e at c0).
  const double x = log_density_ratio(st.rho);
  const double e_scale = 1.0 / (2.0 * m0.G * par_.rho0);  // e_ij = e_scale * s_ij
  const double Je = st.s.squaredNorm() * e_scale * e_scale;
  double c1 = c0;
  // S at c0, where the EOS has it (entropy_() below says why not, as finish() would).
  double S0 = 0.0;
  const bool has_root = entropy_root_(m0, x, st.e, Je, S0);
  const bool S0_known = has_root && std::isfinite(st.e);
  // Expanded beyond the cold curve: no kinetics, finish() fails the point in tension (D20).
  const bool beyond_tension = x < 0.0 && !has_root;
  if (par_.A_c0 > 0.0 && c0 < 1.0 && k.dt > 0.0 && !beyond_tension) {
    FrozenMechanics f{st.rho, x, Je, 0.0, S0_known ? S0 : entropy_(m0, st.rho, x, st.e, Je, c0)};
    // G(c) lies between G(c0) and G(1) for the c this step can reach.
    const double g_a = 2.0 * m0.G * par_.rho0, g_b = 2.0 * par_.crushed.G * par_.rho0;
    f.spread_e = spread_for_switch(st.s, e_scale, Je, std::min(g_a, g_b), std::max(g_a, g_b));
    c1 = advance_damage(f, c0, k.dt);
  }
  if (c1 != c0) st.s *= moduli(c1).G / m0.G;  // e_ij is the state: s follows G(c)
  st.c = c1;
  finish(st, Je, x, c1 == c0 && S0_known ? &S0 : nullptr);
}

bool TwoPhase::entropy_root_(const TwoPhaseModuli& m, double x, double e, double Je,
                             double& S) const {
  const double r0 = par_.rho0;
  const double a = r0 * m.Omega;
  const double b = m.P * x + par_.T0;
  const double de = e - (m.K * x * x / (2.0 * r0) + r0 * m.G * Je);  // thermal part
  const double D = b * b + 2.0 * a * de;
  if (!(D > 0.0)) return false;
  const double root = std::sqrt(D);
  // Two algebraically equal forms; each avoids the cancellation of the other.
  S = b > 0.0 ? 2.0 * de / (b + root) : (root - b) / a;
  return true;
}

// A fully crushed point carries no tension. Expanded beyond the density where its pressure
// vanishes, its matrix stays at that density and the rest of the volume is void (cavitation),
// so energy and density stay representable however far it expands. Returns the matrix's
// x_m = ln(rho_m / rho0) in [x, 0] where p(x_m, S(e, x_m)) = 0 (0 if even there p <= 0).
double TwoPhase::cavitated_log_density_(const TwoPhaseModuli& m, double x, double e) const {
  auto pressure_at = [&](double xm) {  // -1 where no entropy root exists (deeper in tension)
    double S = 0.0;
    if (!entropy_root_(m, xm, e, 0.0, S)) return -1.0;
    return pressure_(m, par_.rho0 * std::exp(xm), xm, S);
  };
  double lo = x, hi = 0.0;
  if (pressure_at(hi) <= 0.0) return hi;
  for (int it = 0; it < kCavitationBisections; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pressure_at(mid) < 0.0 ? lo : hi) = mid;
  }
  return hi;
}

// EOS at the final c: S from e, p, T, q, sound speed, damage rate. A tensile mean stress beyond
// the seed's YST, or an expansion beyond the EOS's reach at the point's energy, sets c = 1. A fully
// crushed point (c = 1) carries no tension: in tension its deviator is released (its elastic energy
// becomes heat, e fixed) and the matrix cavitates at p = 0 (see cavitated_log_density_).
void TwoPhase::finish(PointState& st, double Je, double x, const double* S_known) const {
  TwoPhaseModuli m = moduli(st.c);
  bool cavitated = false;
  if (st.c >= 1.0) {
    cavitated = !entropy_root_(m, x, st.e, Je, st.S) || pressure_(m, st.rho, x, st.S) < 0.0;
  } else {
    // Expanded below the cold curve (x < 0, no entropy root): the point has been stretched
    // beyond any tension the EOS can hold at its energy -- it fails in tension like a point past
    // YST (D20). Compressed below the cold curve is not a state at all and still throws.
    double S = 0.0;
    const bool has_root = S_known ? (S = *S_known, true) : entropy_root_(m, x, st.e, Je, S);
    const bool beyond_tension = x < 0.0 && !has_root;
    if (!beyond_tension) {
      st.S =
          S_known || (has_root && std::isfinite(st.e)) ? S : entropy_(m, st.rho, x, st.e, Je, st.c);
      st.p = pressure_(m, st.rho, x, st.S);
    }
    if (beyond_tension || -st.p > par_.tensile_limit) {
      const double G_before = m.G;
      st.c = 1.0;
      m = moduli(1.0);
      st.s *= m.G / G_before;
      cavitated = !entropy_root_(m, x, st.e, Je, st.S) || pressure_(m, st.rho, x, st.S) < 0.0;
    }
  }
  double rho_eos = st.rho;  // the matrix density: st.rho unless cavitated
  if (cavitated) {
    st.s.setZero();
    Je = 0.0;
    if (x < 0.0) x = cavitated_log_density_(m, x, st.e);
    rho_eos = par_.rho0 * std::exp(x);
    st.S = entropy_(m, rho_eos, x, st.e, Je, st.c);
  }
  st.p = pressure_(m, rho_eos, x, st.S);
  if (cavitated) st.p = std::max(st.p, 0.0);
  st.T = temperature_(m, x, st.S);
  st.q = structural_stress_(moduli_derivative(m), x, Je, st.S);
  st.sound_speed = longitudinal_sound_speed_(m, rho_eos, x, st.S);
  st.damage_rate = 0.0;
  if (par_.A_c0 > 0.0 && st.c < 1.0) {
    // Not cavitated (c < 1): st.p and st.q are the kinetics' p and q at this c.
    const double scale = 2.0 * m.G * par_.rho0;
    const FrozenMechanics f{st.rho, x, Je, spread_for_switch(st.s, 1.0 / scale, Je, scale, scale),
                            st.S};
    st.damage_rate = rate_from_coefficient_(damage_coefficient_(m, st.p, &st.q, f, st.c), st.c);
  }
}

}  // namespace sphimpact::material

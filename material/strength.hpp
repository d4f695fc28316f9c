// Strength models for the metals: none, von Mises elastic-perfectly-plastic, Johnson-Cook.
// Each does the deviatoric half of the update contract: Jaumann rotation, elastic trial, and
// radial return to the yield surface. The plastic work is not added to e: the caller's
// energy equation already contains s:D (point_state.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "material/deviator.hpp"
#include "material/point_state.hpp"

namespace sphimpact::material {

struct NoStrength {
  static constexpr unsigned needs = kNeedsNothing;
  double shear_modulus() const { return 0.0; }
  void apply(PointState&, const StepKinematics&, double) const {}
};

struct VonMisesPlastic {
  static constexpr unsigned needs = kNeedsDeviator | kNeedsPlasticStrain;
  double G = 0.0;  // shear modulus, Pa
  double Y = 0.0;  // yield stress (uniaxial), Pa

  double shear_modulus() const { return G; }
  void apply(PointState& st, const StepKinematics& k, double /*temperature*/) const {
    const double sigma_trial = rotate_and_trial(st.s, k, G);
    if (sigma_trial > Y) {
      st.s *= Y / sigma_trial;
      st.eps_p += (sigma_trial - Y) / (3.0 * G);
    }
  }
};

// Johnson and Cook (1983): Y = (A + B eps_p^n)(1 + C ln(max(edot_p/edot0, 1)))(1 - T*^m),
// T* = (T - T_room)/(T_melt - T_room) clamped to [0, 1]. The rate is the equivalent PLASTIC
// strain rate, as in the law's definition: edot_p = d / dt with d the plastic increment of the
// step, so the rate term is part of the return. (The total rate D' would rate-harden the
// elastic part of the loading too, and SPH's noisy velocity gradient with it.) The temperature
// is the EOS's at the start of the update. Radial return with hardening: solve
// sigma_trial - 3 G d = Y(eps_p + d, d / dt) for d by Newton safeguarded by bisection: the
// right side increases with d, so f(d) = sigma_trial - 3 G d - Y is decreasing, one root.
struct JohnsonCook {
  static constexpr unsigned needs = kNeedsDeviator | kNeedsPlasticStrain;
  double G = 0.0;         // shear modulus, Pa
  double A = 0.0;         // Pa
  double B = 0.0;         // Pa
  double n = 1.0;         // 1
  double C = 0.0;         // 1
  double m = 1.0;         // 1
  double T_room = 293.0;  // K
  double T_melt = 1e9;    // K
  double edot0 = 1.0;     // reference plastic strain rate, 1/s

  double shear_modulus() const { return G; }

  double hardening(double eps_p) const { return A + (eps_p > 0.0 ? B * std::pow(eps_p, n) : 0.0); }
  double rate_factor(double edot_p) const {
    return 1.0 + C * std::log(std::max(edot_p / edot0, 1.0));
  }
  double thermal_factor(double T) const {
    const double t_star = std::clamp((T - T_room) / (T_melt - T_room), 0.0, 1.0);
    return 1.0 - std::pow(t_star, m);
  }
  double yield(double eps_p, double edot_p, double T) const {
    return hardening(eps_p) * rate_factor(edot_p) * thermal_factor(T);
  }

  void apply(PointState& st, const StepKinematics& k, double T) const {
    const double sigma_trial = rotate_and_trial(st.s, k, G);
    const double thermal = thermal_factor(T);
    // At d = 0 the plastic rate is 0 and the rate factor 1: the elastic limit is the static one.
    const double excess0 = sigma_trial - thermal * hardening(st.eps_p);
    if (excess0 <= 0.0) return;
    if (thermal <= 0.0) {  // melted: no strength left
      st.eps_p += sigma_trial / (3.0 * G);
      st.s.setZero();
      return;
    }
    // d_rate: the increment at which the plastic rate reaches edot0 (rate factor 1 below it).
    const double d_rate = k.dt > 0.0 ? edot0 * k.dt : std::numeric_limits<double>::infinity();
    // f(d) = sigma_trial - 3 G d - thermal h(eps_p + d) r(d / dt): f(0) > 0 >= f(hi), since
    // h and r only grow with d. Newton from hi, kept inside the shrinking bracket by bisection.
    double lo = 0.0, hi = excess0 / (3.0 * G), d = hi;
    constexpr int kMaxIterations = 100;
    constexpr double kRelativeTolerance = 1e-13;
    for (int it = 0; it < kMaxIterations; ++it) {
      const double eps = st.eps_p + d;
      const double h = hardening(eps);
      const bool rate_active = d > d_rate;
      const double r = rate_active ? 1.0 + C * std::log(d / d_rate) : 1.0;
      const double f = sigma_trial - 3.0 * G * d - thermal * h * r;
      (f > 0.0 ? lo : hi) = d;
      const double dh = eps > 0.0 ? n * (h - A) / eps : 0.0;  // h - A = B eps^n
      const double dr = rate_active ? C / d : 0.0;
      const double slope = -3.0 * G - thermal * (dh * r + h * dr);
      double next = d - f / slope;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const bool converged = std::abs(next - d) <= kRelativeTolerance * hi;
      d = next;
      if (converged) break;
    }
    const double sigma_new = sigma_trial - 3.0 * G * d;
    st.s *= sigma_new / sigma_trial;
    st.eps_p += d;
  }
};

}  // namespace sphimpact::material

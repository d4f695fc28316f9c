// Geometry traits: the only place where 1D, 2D plane strain, 2D axisymmetric and 3D differ.
// Every pair loop is a template on one of these types; the hoop terms sit under
// `if constexpr (G::axisymmetric)`.
//
// Axes: the first D axes are the coordinates of the geometry; the stress and strain rate are
// always full symmetric 3x3 tensors. Line1D: uniaxial strain along x (D_yy = D_zz = 0).
// PlaneStrain: (x, y), D_zz = 0 so s_zz is real state. Axisymmetric: (r, z) = axes (0, 1),
// axis 2 is the hoop direction theta with D_tt = v_r / r.
//
// Axisymmetric formulation (documented choice). Particle mass is the full ring mass m. The
// SPH sums run in the RZ plane with the 2D kernel and the "planar" density eta = 2 pi r rho
// (mass per unit area of the half plane); ring_weight(x) = 2 pi |r| turns one into the other. So
// the volume element of a neighbour in a plane sum is m_j / (rho_j w_j) (an area), the momentum
// equation is the 2D one for the planar stress w sigma, plus the hoop force -sigma_tt / (rho r)
// on the radial component (cylindrical divergence of sigma), and the energy gets sigma_tt v_r/r
// / rho. The axis r = 0 is a mirror: ghosts reflected across it (v_r and s_rz change sign)
// complete the kernel support of particles near the axis (Brookshaw / Garcia-Senz type
// reflective ghosts); the pair's stress is weighted row by row (pair_stress): signed 2 pi r
// in the radial row, 2 pi |r| at the pair's midpoint in the axial row near the axis, so that
// axial momentum is conserved to round-off. Particles sit at r >= dx/2, never on the axis.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "material/point_state.hpp"
#include "sph/kernels.hpp"
#include "sph/setup.hpp"

namespace sphimpact::sph {

using Mat3 = material::Mat3;

template <int Dim, bool Axisymmetric, bool PlaneStrainFlag>
struct GeometryTraits {
  static constexpr int D = Dim;
  static constexpr bool axisymmetric = Axisymmetric;
  static constexpr bool plane_strain = PlaneStrainFlag;
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;

  static constexpr Geometry geometry() {
    if constexpr (D == 1) return Geometry::kLine1D;
    if constexpr (D == 3) return Geometry::kCartesian3D;
    return Axisymmetric ? Geometry::kAxisymmetric2D : Geometry::kPlane2D;
  }

  // Whether sums() keeps each stage's interacting pairs and kernel gradients for forces()
  // (one index and one double per listed pair): in 3D (80-90 listed pairs per particle) the
  // force loop then skips the acceptance test and the kernel evaluation, 27% of its
  // instructions (docs/benchmarks.md), for ~1 KB per particle; in 1D and 2D the ~12 B per
  // listed pair (~250 B per particle in 2D) would break the 1 KB-per-particle memory target,
  // and the RZ pair loops are a small part of the step.
  static constexpr bool keeps_pair_kernels = D == 3;

  // Factor from density to the density the plane sums see: 2 pi r in RZ, 1 otherwise.
  static double ring_weight(const Vec& x) {
    if constexpr (axisymmetric)
      return 2.0 * std::numbers::pi * std::abs(x[0]);
    else
      return 1.0;
  }

  // The stress term of a pair in the momentum equation, sum_j m_j / (eta_i eta_j) [...] . grad W,
  // from the in-plane blocks of the unweighted stresses sigma_i, sigma_j and the kernel gradients
  // g_i, g_j seen by each (equal unless the gradient is corrected): `force` is scale times the
  // bracket, `own` the unscaled part of particle i (the energy equation pairs with it). Plane
  // geometries: sigma_i g_i + sigma_j g_j. RZ: the planar stress 2 pi r sigma, weighted row by row:
  //  - radial row: w_i sigma_i g_i + w_j sigma_j g_j with w = 2 pi r signed, so that across the
  //    axis (ghosts at r < 0) r sigma_rr continues as the odd function of r and r sigma_rz
  //    (sigma_rz mirrored) as the even one they are. With |r| the row r = dx/2 sees the gradient
  //    of |r| sigma_rr: 0.46 of d(r sigma_rr)/dr against the exact hoop term, a net outward
  //    0.54 p / (rho r) under pressure p at rest (tests/sph/test_rz_axis.cpp).
  //  - axial row: w_ij (sigma_i g_i + sigma_j g_j)_z with w_ij = 2 pi |r_i + r_j| / 2, the ring
  //    weight at the pair's midpoint (the circumference of the face between the two rings).
  //    It is a function of the pair that a reflection of both across the axis leaves unchanged,
  //    so the axial forces of a real-ghost pair (i, j') and its mirror (j, i') cancel: axial
  //    momentum is conserved to round-off. With the signed own weights of the radial row they add
  //    instead (8.9e-4 of the momentum over 15 us in the glass block); with |r| own weights they
  //    cancel but the axis row sees the gradient of |r| sigma_zz, +42% axially. The midpoint
  //    weight is linear in the neighbour's r up to r_j = -r_i, where it vanishes (the axis row's
  //    own image), so the axis row's kernel sum sees a smooth weight: axial error -1.5% under an
  //    axial pressure gradient and +0.9% under a shear sigma_rz ~ r, against 2.6% on the lattice
  //    everywhere (Wendland C2, h = 1.3 dx; wider kernels reach the kink at the image: +5% / +9%
  //    at h = 1.6 dx, docs/solver.md). Away from the axis the midpoint and own weights agree to
  //    second order (both give d(r sigma_rz)/(r dr) + d sigma_zz/dz), and a smooth blend of the
  //    two is as consistent (axial_own_weight_share): the midpoint weight is used where the axis
  //    ghosts act (pairs across the axis, pairs with a particle within one kernel reach of it),
  //    the own weights, the form before, beyond two reaches. Why not the midpoint everywhere:
  //    in the 5 km/s glass impact (tests/stress/test_impact_speeds.cpp) it let a copper particle
  //    at -13.5 GPa in the splash at r = 9.5 dx pull a crushed glass particle to 0.16 dx (the
  //    contact pressure acts on compressed pairs only); with the blend 0.32 dx, before 0.36 dx.
  struct PairStress {
    Vec own, force;
  };
  static PairStress pair_stress(double scale, const Mat& si, const Mat& sj, const Vec& gi,
                                const Vec& gj, const Vec& xi, const Vec& xj, double reach) {
    const Vec a = si * gi, b = sj * gj;
    if constexpr (axisymmetric) {
      constexpr double two_pi = 2.0 * std::numbers::pi;
      const double wi = two_pi * xi[0], wj = two_pi * xj[0];
      const double own = axial_own_weight_share(xi[0], xj[0], reach);
      const double midpoint_part = (1.0 - own) * 0.5 * two_pi * std::abs(xi[0] + xj[0]);
      PairStress out;
      out.own << wi * a[0], (midpoint_part + own * std::abs(wi)) * a[1];
      out.force << scale * (out.own[0] + wj * b[0]),
          scale * (out.own[1] + (midpoint_part + own * std::abs(wj)) * b[1]);
      return out;
    } else {
      return {a, scale * (a + b)};
    }
  }
  // The same with one gradient for both. Plane geometries reuse sigma_i g for the force, so a
  // pair takes two matrix-vector products and no matrix sum (the sum (sigma_i + sigma_j) g of
  // the form before differs only by rounding).
  static PairStress pair_stress(double scale, const Mat& si, const Mat& sj, const Vec& g,
                                const Vec& xi, const Vec& xj, double reach) {
    if constexpr (axisymmetric) {
      return pair_stress(scale, si, sj, g, g, xi, xj, reach);
    } else {
      const Vec own = si * g;
      return {own, scale * (own + sj * g)};
    }
  }
  // pair_stress with one gradient for a pair that lies off the axis (RZ; both particles beyond
  // kOwnOnlyReaches reaches of it, where axial_own_weight_share is 1 and the midpoint part 0): the
  // own weights only, by the same operations on the terms that remain, so the same bits. Why:
  // the weight share is ~15 instructions per pair, and most pairs of an RZ scene are off the axis.
  static PairStress pair_stress_off_axis(double scale, const Mat& si, const Mat& sj, const Vec& g,
                                         const Vec& xi, const Vec& xj) {
    if constexpr (axisymmetric) {
      constexpr double two_pi = 2.0 * std::numbers::pi;
      const double wi = two_pi * xi[0], wj = two_pi * xj[0];
      const Vec a = si * g, b = sj * g;  // evaluated first: Eigen would fold wi into si
      const Vec own = wi * a;
      return {own, scale * (own + wj * b)};
    } else {
      return pair_stress(scale, si, sj, g, xi, xj, 0.0);
    }
  }
  // The radius beyond which every pair of a row is off the axis (pair_stress_off_axis), for
  // smoothing lengths up to h_max: a neighbour is within kKernelSupport h_ij <= kKernelSupport
  // h_max of the row, and the nearer particle must be kOwnOnlyReaches kernel reaches from the
  // axis; 1% more, so that no rounding of the share's formula can leave it below 1 there.
  static double off_axis_radius(double h_max) {
    constexpr double kMargin = 1.01;
    return kMargin * (kOwnOnlyReaches + 1.0) * kKernelSupport * h_max;
  }
  // RZ axial row: the share of the own weights 2 pi |r| against the midpoint weight in a pair
  // of particles at radii ri, rj (signed; a ghost across the axis has r < 0) whose kernel
  // reaches `reach`. 0 (midpoint only) for pairs across the axis and pairs with a particle
  // within one reach of it, 1 (own weights, the form away from the axis) beyond two reaches,
  // a smooth step between. A function of |ri|, |rj| and the sign of ri rj: unchanged by a
  // reflection of both, so the mirror pairs still cancel.
  // Where the step lies, in kernel reaches from the axis: a particle closer than one reach has
  // ghost neighbours; the step is one reach wide so that the weights vary on the kernel's scale.
  static constexpr double kMidpointOnlyReaches = 1.0, kOwnOnlyReaches = 2.0;
  static double axial_own_weight_share(double ri, double rj, double reach) {
    if (ri * rj <= 0.0) return 0.0;
    const double nearer = std::min(std::abs(ri), std::abs(rj));
    const double t = std::clamp((nearer - kMidpointOnlyReaches * reach) /
                                    ((kOwnOnlyReaches - kMidpointOnlyReaches) * reach),
                                0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
  }

  // The full 3x3 velocity gradient from the D x D in-plane one (RZ adds v_r / r as the hoop
  // component; the out-of-plane components are zero otherwise).
  static Mat3 velocity_gradient(const Mat& L, const Vec& x, const Vec& v) {
    Mat3 g = Mat3::Zero();
    g.template topLeftCorner<D, D>() = L;
    if constexpr (axisymmetric) g(2, 2) = v[0] / x[0];
    return g;
  }

  // The in-plane (D x D) block of a 3x3 tensor, which acts on the D-vector kernel gradient.
  static Mat in_plane(const Mat3& t) { return t.template topLeftCorner<D, D>(); }

  // Taylor monomials of an offset d up to second order, for the quadratically consistent
  // (MLS) velocity gradient (Numerics::gradient_order): the D linear terms d_a first, then the
  // D (D + 1) / 2 products d_a d_b, a <= b. 1D: 2 terms, 2D: 5, 3D: 9.
  static constexpr int kTaylorTerms = D + D * (D + 1) / 2;
  using TaylorVec = Eigen::Matrix<double, kTaylorTerms, 1>;
  static TaylorVec taylor_basis(const Vec& d) {
    TaylorVec p;
    p.template head<D>() = d;
    int k = D;
    for (int a = 0; a < D; ++a)
      for (int b = a; b < D; ++b)
        p[k++] = d[a] * d[b];
    return p;
  }
};

using Line1D = GeometryTraits<1, false, false>;
using PlaneStrain = GeometryTraits<2, false, true>;
using Axisymmetric = GeometryTraits<2, true, false>;
using Cartesian3D = GeometryTraits<3, false, false>;

}  // namespace sphimpact::sph

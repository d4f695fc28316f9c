// A block of the listed neighbours of one row, gathered into one array per component
// (structure of arrays), for the sums loop (GeometrySolver::sums). Why: with one pair at a time
// the 3D loop ran on 3-vectors and 3x3 blocks in scalar SSE2 code whose 18 accumulators spilled
// (~190 instructions per pair). Gathered, the acceptance test and the kernel gradient run as one
// loop over pairs that GCC vectorises (two pairs per instruction), and the gradient sums as
// explicit two-lane vectors, the accumulators kept in registers.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "sph/kernels.hpp"

namespace sphimpact::sph {

// Two doubles, one SSE2 register, in every build: four lanes in the build for this machine
// (SPHIMPACT_NATIVE, AVX2/AVX-512) measured +2% (glass RZ 1e5, session 10), not worth a second
// lane layout.
constexpr int kLanes = 2;
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));

[[gnu::always_inline]] inline Lanes load_lanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline double lane_sum(Lanes v) {
  double s = 0.0;
  for (int l = 0; l < kLanes; ++l)
    s += v[l];
  return s;
}

// Pairs per block: a 3D row lists 60-90 neighbours at h/dx 1.2-1.3, so one or two blocks;
// a block is ~6 KB in 3D and stays in L1.
constexpr std::size_t kPairBlock = 64;

// The acceptance rule of the pair loops (GeometrySolver::interacting) for a listed pair at
// squared distance d2 of rows with smoothing lengths hi, hj: it interacts if it is live (not cut
// by a wall), within the support of h_ij = (h_i + h_j) / 2 and not at distance 0. Without
// branches, for the vectorised loops over blocks: sets h_ij and mask (1 if it interacts, else
// 0) and returns the kernel-gradient factor of profile K (grad W = factor x_ij), 0 where mask
// is 0. The factor is computed for every pair and masked by a product: under a condition GCC
// would keep the sqrt and the division in a branch, which it cannot vectorise. It is finite for
// any pair (h_ij > 0), so 0 x factor is 0.
template <class K>
[[gnu::always_inline]] inline double accepted_factor(double d2, double hi, double hj, double live,
                                                     double& hij, double& mask) {
  hij = 0.5 * (hi + hj);
  const double support = kKernelSupport * hij;
  const bool in = (live != 0.0) & (d2 < support * support) & (d2 != 0.0);
  mask = in ? 1.0 : 0.0;
  return mask * K::gradient_factor(std::sqrt(d2), hij);
}

template <int D>
struct PairBlock {
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;

  std::size_t n = 0;                        // pairs, padded to a multiple of kLanes
  alignas(16) double x[D][kPairBlock];      // x_j, then x_ij = x_i - x_j (accept)
  alignas(16) double v[D][kPairBlock];      // v_j, then v_j - v_i
  alignas(16) double h[kPairBlock];         // h_j, then h_ij
  alignas(16) double r2[kPairBlock];        // |x_ij|^2
  alignas(16) double volume[kPairBlock];    // V_j = m_j / eta_j
  alignas(16) double live[kPairBlock];      // 1: the pair interacts; 0: it does not
  alignas(16) double factor[kPairBlock];    // grad W = factor x_ij; 0 where not live
  alignas(16) double weighted[kPairBlock];  // V_j factor; 0 where not live
  std::uint32_t j[kPairBlock];

  // Pads the block to a multiple of kLanes with pairs that add nothing, before or after accept():
  // not live, zero offsets, velocities and factors, h_j = hi (finite, for accept's division).
  void pad(double hi) {
    for (; n % kLanes != 0; ++n) {
      for (int d = 0; d < D; ++d)
        x[d][n] = v[d][n] = 0.0;
      h[n] = hi;
      r2[n] = volume[n] = live[n] = factor[n] = weighted[n] = 0.0;
      j[n] = 0;
    }
  }

  // Appends entry b of an accepted block `src` (x_ij, v_j - v_i, h_ij, r^2, V_j, V_j factor, j)
  // as the next entry of this one. The sums run over blocks of interacting pairs only, so which
  // pairs share a block and a lane depends on the interacting pairs alone, not on how many
  // non-interacting ones the list holds (a list rebuilt at another step, e.g. after a restart,
  // lists a different skin, and the sums must come out bit for bit the same).
  void append(const PairBlock& src, std::size_t b) {
    for (int d = 0; d < D; ++d) {
      x[d][n] = src.x[d][b];
      v[d][n] = src.v[d][b];
    }
    h[n] = src.h[b];
    r2[n] = src.r2[b];
    volume[n] = src.volume[b];
    live[n] = 1.0;
    factor[n] = src.factor[b];
    weighted[n] = src.weighted[b];
    j[n] = src.j[b];
    ++n;
  }

  // The acceptance rule of the pair loops (accepted_factor) and the kernel gradient of kernel
  // profile K, for row i at xi, vi, hi, in one loop over the block without branches, so that
  // GCC vectorises it (sqrt and the division by h_ij included).
  template <class K>
  void accept(const Vec& xi, const Vec& vi, double hi) {
    const std::size_t count = n;
#pragma omp simd
    for (std::size_t k = 0; k < count; ++k) {
      double d2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double dx = xi[d] - x[d][k];
        x[d][k] = dx;
        d2 += dx * dx;
        v[d][k] -= vi[d];
      }
      double hij, mask;
      const double f = accepted_factor<K>(d2, hi, h[k], live[k], hij, mask);
      h[k] = hij;
      r2[k] = d2;
      live[k] = mask;
      factor[k] = f;
      weighted[k] = volume[k] * f;
    }
  }

  // L += sum V_j (v_j - v_i) (x) grad W and M -= sum V_j x_ij (x) grad W over the block, the
  // raw velocity gradient and the correction's moment matrix (symmetric: grad W is parallel to
  // x_ij, so only its upper triangle is summed). Two passes, so each pass's accumulators fit the
  // 16 SSE registers.
  void add_gradient_sums(Mat& L, Mat& M) const {
    Lanes l[D][D] = {};
    for (std::size_t k = 0; k < n; k += kLanes) {
      const Lanes s = load_lanes(weighted + k);
      Lanes xk[D];
      for (int d = 0; d < D; ++d)
        xk[d] = load_lanes(x[d] + k);
      for (int a = 0; a < D; ++a) {
        const Lanes sv = s * load_lanes(v[a] + k);
        for (int b = 0; b < D; ++b)
          l[a][b] += sv * xk[b];
      }
    }
    Lanes m[D][D] = {};  // upper triangle used
    for (std::size_t k = 0; k < n; k += kLanes) {
      const Lanes s = load_lanes(weighted + k);
      Lanes xk[D];
      for (int d = 0; d < D; ++d)
        xk[d] = load_lanes(x[d] + k);
      for (int a = 0; a < D; ++a) {
        const Lanes sx = s * xk[a];
        for (int b = a; b < D; ++b)
          m[a][b] += sx * xk[b];
      }
    }
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b) {
        L(a, b) += lane_sum(l[a][b]);
        M(a, b) -= lane_sum(a <= b ? m[a][b] : m[b][a]);
      }
  }
};

// A block of listed pairs of one row for the force loop where sums() keeps no pair kernels
// (1D and 2D, GeometryTraits::keeps_pair_kernels): the pairs' geometry, accepted by the same
// rule in one vectorised loop, so that the force loop visits the interacting pairs without a
// square root, a division and an unpredictable branch per listed pair in scalar code (39% of
// the RZ force loop's time, measured as the saving of keeping the sums' kernels).
template <int D>
struct ListedBlock {
  using Vec = Eigen::Matrix<double, D, 1>;

  std::size_t n = 0;                      // pairs, padded to a multiple of kLanes
  alignas(16) double x[D][kPairBlock];    // x_j, then x_ij = x_i - x_j
  alignas(16) double h[kPairBlock];       // h_j, then h_ij
  alignas(16) double r2[kPairBlock];      // |x_ij|^2
  alignas(16) double live[kPairBlock];    // 1: not cut by a wall; then 1: interacts
  alignas(16) double factor[kPairBlock];  // grad W = factor x_ij; 0 where not live
  std::uint32_t j[kPairBlock];

  // Pads with pairs that do not interact (not live, h_j = hi: finite for the division).
  void pad(double hi) {
    for (; n % kLanes != 0; ++n) {
      for (int d = 0; d < D; ++d)
        x[d][n] = 0.0;
      h[n] = hi;
      live[n] = 0.0;
      j[n] = 0;
    }
  }

  template <class K>
  void accept(const Vec& xi, double hi) {
    const std::size_t count = n;
#pragma omp simd
    for (std::size_t k = 0; k < count; ++k) {
      double d2 = 0.0;
      for (int d = 0; d < D; ++d) {
        const double dx = xi[d] - x[d][k];
        x[d][k] = dx;
        d2 += dx * dx;
      }
      double hij, mask;
      factor[k] = accepted_factor<K>(d2, hi, h[k], live[k], hij, mask);
      h[k] = hij;
      r2[k] = d2;
      live[k] = mask;
    }
  }
};

}  // namespace sphimpact::sph

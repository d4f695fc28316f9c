// Blocks of the pairs of one row, one array per component (structure of arrays), for the pair
// loops (GeometrySolver::sums and forces): ListedBlock, the listed neighbours' geometry, accepted
// in one vectorised loop; PairBlock, the interacting pairs of the sums. Why: with one pair at a
// time the 3D loop ran on 3-vectors and 3x3 blocks in scalar SSE2 code whose 18 accumulators
// spilled (~190 instructions per pair). Gathered, the acceptance test and the kernel gradient run
// as one loop over pairs that GCC vectorises, and the gradient sums as explicit two-lane
// vectors, the accumulators kept in registers.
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

// The acceptance loops run over whole chunks of this many pairs (the widest vector of the
// native build: 8 doubles in AVX-512), the block padded to a multiple of it. Why: over a loop
// of unknown length GCC peeled up to 7 pairs in scalar code for alignment and left up to 7 in
// a scalar tail, and a 2D row lists only ~30 pairs, so most of the RZ acceptance ran scalar
// (25% of the sums loop against 5% vectorised, perf, glass RZ 1e5).
constexpr std::size_t kAcceptChunk = 8;
static_assert(kPairBlock % kAcceptChunk == 0);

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

// A block of listed pairs of one row: the pairs' geometry, accepted by the rule above in one
// vectorised loop, so that the pair loops visit the interacting pairs without a square root, a
// division and an unpredictable branch per listed pair in scalar code (39% of the RZ force
// loop's time, measured as the saving of keeping the sums' kernels).
template <int D>
struct alignas(64) ListedBlock {
  using Vec = Eigen::Matrix<double, D, 1>;

  std::size_t n = 0;                      // pairs, padded to a multiple of kAcceptChunk
  alignas(64) double x[D][kPairBlock];    // x_j, then x_ij = x_i - x_j
  alignas(64) double h[kPairBlock];       // h_j, then h_ij
  alignas(64) double r2[kPairBlock];      // |x_ij|^2
  alignas(64) double live[kPairBlock];    // 1: not cut by a wall; then 1: interacts
  alignas(64) double factor[kPairBlock];  // grad W = factor x_ij; 0 where not live
  alignas(64) double q[kPairBlock];       // |x_ij| / h_ij (Kernel::q)
  std::uint32_t j[kPairBlock];

  // Gathers the `count` listed neighbours list[0..count) of a row (positions x, smoothing
  // lengths h, D components per row in x); inactive(j): the pair is cut (not live).
  template <class Inactive>
  void gather(const std::uint32_t* list, std::size_t count, const double* xs, const double* hs,
              const Inactive& inactive) {
    n = count;
    for (std::size_t b = 0; b < count; ++b) {
      const std::uint32_t jb = list[b];
      j[b] = jb;
      for (int d = 0; d < D; ++d)
        x[d][b] = xs[jb * D + std::size_t(d)];
      h[b] = hs[jb];
      live[b] = inactive(jb) ? 0.0 : 1.0;
    }
  }

  // Pads to a multiple of kAcceptChunk with pairs that do not interact (not live, h_j = hi:
  // finite for the division).
  void pad(double hi) {
    for (; n % kAcceptChunk != 0; ++n) {
      for (int d = 0; d < D; ++d)
        x[d][n] = 0.0;
      h[n] = hi;
      live[n] = 0.0;
      j[n] = 0;
    }
  }

  // The acceptance rule (accepted_factor) and the kernel gradient of kernel profile K, for row
  // i at xi, hi, in one loop over the block without branches, so that GCC vectorises it (sqrt
  // and the division by h_ij included). The block is padded to a multiple of kAcceptChunk.
  // KeepQ: also q (the force loop's artificial stress reads it; the sums do not).
  template <class K, bool KeepQ = true>
  void accept(const Vec& xi, double hi) {
    for (std::size_t c = 0; c < n; c += kAcceptChunk)
#pragma omp simd
      for (std::size_t k = c; k < c + kAcceptChunk; ++k) {
        double d2 = 0.0;
        for (int d = 0; d < D; ++d) {
          const double dx = xi[d] - x[d][k];
          x[d][k] = dx;
          d2 += dx * dx;
        }
        double hij, mask;
        factor[k] = accepted_factor<K>(d2, hi, h[k], live[k], hij, mask);
        if constexpr (KeepQ) q[k] = Kernel::q(std::sqrt(d2), hij);  // the factor's sqrt, 1 / h
        h[k] = hij;
        r2[k] = d2;
        live[k] = mask;
      }
  }
};

// The interacting pairs of one row for the sums, appended from accepted ListedBlocks.
template <int D>
struct alignas(64) PairBlock {
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;

  std::size_t n = 0;                        // pairs, padded to a multiple of kLanes (pad)
  alignas(64) double x[D][kPairBlock];      // x_ij = x_i - x_j
  alignas(64) double v[D][kPairBlock];      // v_j - v_i
  alignas(64) double weighted[kPairBlock];  // V_j factor
  // Only for the rare sums (append's `all`):
  alignas(64) double h[kPairBlock];       // h_ij
  alignas(64) double r2[kPairBlock];      // |x_ij|^2
  alignas(64) double volume[kPairBlock];  // V_j = m_j / eta_j
  std::uint32_t j[kPairBlock];

  // Pads the block to a multiple of kLanes with pairs that add nothing: zero offsets,
  // velocities and weights.
  void pad() {
    for (; n % kLanes != 0; ++n) {
      for (int d = 0; d < D; ++d)
        x[d][n] = v[d][n] = 0.0;
      weighted[n] = 0.0;
    }
  }

  // Appends the interacting pair b of an accepted block `src`, of neighbour j with velocity vj
  // and volume V_j, for row i with velocity vi. The sums run over blocks of interacting pairs
  // only, so which pairs share a block and a lane depends on the interacting pairs alone, not
  // on how many non-interacting ones the list holds (a list rebuilt at another step, e.g. after
  // a restart, lists a different skin, and the sums must come out bit for bit the same). The
  // velocity and the volume are loaded here, for the interacting pairs only (not in the gather
  // of all listed pairs); `all`: also h_ij, r^2, V_j and j, which only the rare sums read.
  void append(const ListedBlock<D>& src, std::size_t b, const double* vj, const Vec& vi,
              double volume_j, bool all) {
    for (int d = 0; d < D; ++d) {
      x[d][n] = src.x[d][b];
      v[d][n] = vj[d] - vi[d];
    }
    weighted[n] = volume_j * src.factor[b];
    if (all) {
      h[n] = src.h[b];
      r2[n] = src.r2[b];
      volume[n] = volume_j;
      j[n] = src.j[b];
    }
    ++n;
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

}  // namespace sphimpact::sph

// Neighbour lists through nanoflann (see neighbours.hpp).
#include "sph/neighbours.hpp"

#include <omp.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sph/neighbour_slabs.hpp"

namespace sphimpact::sph {
namespace {

// nanoflann leaf size. Measured at 1e5 particles in RZ (instructions per particle and build,
// tree and queries): see docs/benchmarks.md; 16 is within a few percent of the best.
constexpr std::size_t kLeafSize = 16;
constexpr std::size_t kMinParallelQueries = 1024;  // fewer: one thread (as the solver)
constexpr double kSpareFactor = 1.05;  // buffer size over the previous list's mean length
// With more mirror planes the 2^P - 1 images make the displacement set symmetric anyway, so
// the centred bound would gain nothing: the bound about 0 alone is used.
constexpr std::size_t kMaxMirrorsForCentring = 4;

// Queries are searched in groups of nearby ones: one tree search per group, about the group's
// centre with the radius grown by the group's own radius, gives candidates that hold every
// group member's neighbours; a member's list is then its candidates within the radius, taken
// in one vectorisable pass. The tree is walked once per group instead of once per query, and
// the candidates are sorted once per group, which sorts every member's list. At most
// kGroupSize queries, all within kGroupSpan search radii of the group's first, so the
// candidates stay a few times the list length. Measured on the Taylor bar in 3D and the glass
// scene in RZ: docs/benchmarks.md, "Grouped neighbour search".
constexpr std::size_t kGroupSize = 16;
constexpr double kGroupSpan = 1.0;
// Widens the candidate radius so that rounding cannot drop a neighbour at the edge: a point
// within r of a member is within r + rho of the centre exactly, and the computed distances
// differ from the exact ones by a few ulp.
constexpr double kCandidateMargin = 1e-9;

// Rows searched on threads, each thread a contiguous run of groups into its own flat buffer
// (no per-particle vectors: the temporaries are one copy of the lists, not a heap block per
// particle, part of the 1 KB per particle budget). Query k's list is block_of[k]'s block from
// at[k], counts[k + 1] long.
struct SearchBlocks {
  std::vector<std::vector<std::uint32_t>> blocks;  // per thread
  std::vector<std::size_t> counts;                 // counts[k + 1]: query k's list length
  std::vector<std::size_t> at;
  std::vector<std::uint16_t> block_of;  // thread numbers: at most 65536 threads
  std::size_t threads = 1;
};

// The query numbers k (point rows[k], or k when rows is null) in the trees' leaf order.
template <int D>
std::vector<std::uint32_t> queries_in_tree_order(const detail::SlabTrees<D>& trees,
                                                 const std::uint32_t* rows, std::size_t n) {
  std::vector<std::uint32_t> order;
  order.reserve(n);
  if (!rows) {
    trees.for_each_in_tree_order([&](std::uint32_t p) {
      if (p < n) order.push_back(p);
    });
    return order;
  }
  std::vector<std::uint32_t> query_of(trees.size(), UINT32_MAX);
  for (std::size_t k = 0; k < n; ++k)
    query_of[rows[k]] = std::uint32_t(k);
  trees.for_each_in_tree_order([&](std::uint32_t p) {
    if (query_of[p] != UINT32_MAX) order.push_back(query_of[p]);
  });
  return order;
}

template <int D>
double squared_distance(const double* a, const double* b) {
  double d2 = 0.0;
  for (std::size_t c = 0; c < std::size_t(D); ++c) {
    const double d = a[c] - b[c];
    d2 += d * d;
  }
  return d2;
}

// One thread's scratch for the groups it searches.
struct GroupScratch {
  std::vector<std::uint32_t> candidates;
  std::vector<double> position;  // candidate coordinates, axis-major (SoA)
  std::vector<double> d2;
  std::vector<std::uint32_t> list;  // one member's list
};

// Makes room for `need` entries in a thread's buffer after `done` of its `total` queries: the
// room for all of them at the mean length so far, so that the buffer is not doubled near its
// end (a copy and twice the memory) when it was reserved short, or not at all (a first build).
void reserve_for(std::vector<std::uint32_t>& buf, std::size_t need, std::size_t done,
                 std::size_t total) {
  if (need <= buf.capacity()) return;
  const double mean = double(need) / double(done);
  buf.reserve(std::max(need, std::size_t(kSpareFactor * mean * double(total))));
}

// Searches rows[0, n) (rows == nullptr: the rows 0 .. n - 1) within sqrt(r2), each list sorted;
// the buffers are sized for per_query entries a row.
template <int D>
SearchBlocks search_rows(const detail::SlabTrees<D>& trees, const double* x,
                         const std::uint32_t* rows, std::size_t n, double r2, int n_threads,
                         double per_query) {
  if (n_threads > int(UINT16_MAX) + 1)
    throw std::length_error("neighbour search: at most 65536 threads");
  SearchBlocks out;
  out.blocks.resize(std::size_t(n_threads));
  out.counts.assign(n + 1, 0);
  out.at.resize(n);
  out.block_of.resize(n);
  const std::vector<std::uint32_t> order = queries_in_tree_order(trees, rows, n);
  const auto point = [&](std::uint32_t k) { return rows ? rows[k] : k; };
  const double r = std::sqrt(r2), span2 = kGroupSpan * kGroupSpan * r2;
#pragma omp parallel num_threads(n_threads)
  {
    const std::size_t t = std::size_t(omp_get_thread_num());
#pragma omp single
    out.threads = std::size_t(omp_get_num_threads());
    const std::size_t lo = n * t / out.threads, hi = n * (t + 1) / out.threads;
    auto& buf = out.blocks[t];
    buf.reserve(std::size_t(per_query * double(hi - lo)));
    GroupScratch g;
    for (std::size_t first = lo, end; first < hi; first = end) {
      const double* x0 = x + std::size_t(point(order[first])) * D;
      for (end = first + 1; end < hi && end - first < kGroupSize; ++end)
        if (squared_distance<D>(x + std::size_t(point(order[end])) * D, x0) > span2) break;
      // The group's centre (its bounding box's) and radius.
      double lo_c[D], hi_c[D], centre[D];
      std::copy_n(x0, D, lo_c);
      std::copy_n(x0, D, hi_c);
      for (std::size_t k = first + 1; k < end; ++k)
        for (std::size_t a = 0; a < std::size_t(D); ++a) {
          const double v = x[std::size_t(point(order[k])) * D + a];
          lo_c[a] = std::min(lo_c[a], v);
          hi_c[a] = std::max(hi_c[a], v);
        }
      for (std::size_t a = 0; a < std::size_t(D); ++a)
        centre[a] = 0.5 * (lo_c[a] + hi_c[a]);
      double rho2 = 0.0;
      for (std::size_t k = first; k < end; ++k)
        rho2 = std::max(rho2, squared_distance<D>(x + std::size_t(point(order[k])) * D, centre));
      const double reach = (r + std::sqrt(rho2)) * (1.0 + kCandidateMargin);
      g.candidates.clear();
      trees.query(centre, reach * reach, g.candidates);
      std::sort(g.candidates.begin(), g.candidates.end());
      const std::size_t m = g.candidates.size();
      g.position.resize(m * D);
      g.d2.resize(m);
      g.list.resize(m);
      for (std::size_t j = 0; j < m; ++j)
        for (std::size_t a = 0; a < std::size_t(D); ++a)
          g.position[a * m + j] = x[std::size_t(g.candidates[j]) * D + a];
      for (std::size_t k = first; k < end; ++k) {
        const std::uint32_t self = point(order[k]);
        const double* q = x + std::size_t(self) * D;
        // The same operations as nanoflann's L2 distance, so the same lists as its search.
        for (std::size_t j = 0; j < m; ++j) {
          double d2 = 0.0;
          for (std::size_t a = 0; a < std::size_t(D); ++a) {
            const double d = q[a] - g.position[a * m + j];
            d2 += d * d;
          }
          g.d2[j] = d2;
        }
        std::size_t count = 0;
        for (std::size_t j = 0; j < m; ++j) {
          g.list[count] = g.candidates[j];
          count += std::size_t(g.d2[j] < r2) & std::size_t(g.candidates[j] != self);
        }
        reserve_for(buf, buf.size() + count, k + 1 - lo, hi - lo);
        out.at[order[k]] = buf.size();
        buf.insert(buf.end(), g.list.begin(), g.list.begin() + std::ptrdiff_t(count));
        out.counts[order[k] + 1] = count;
        out.block_of[order[k]] = std::uint16_t(t);
      }
    }
  }
  return out;
}

// The searched lists as one CSR list: offsets (n + 1, prefix sums of the counts) and indices;
// the blocks are freed once copied.
void gather(SearchBlocks& s, std::vector<std::size_t>& offsets,
            UninitializedVector<std::uint32_t>& indices) {
  const std::size_t n = s.counts.size() - 1;
  offsets.resize(n + 1);
  offsets[0] = 0;
  for (std::size_t k = 0; k < n; ++k)
    offsets[k + 1] = offsets[k] + s.counts[k + 1];
  indices.resize(offsets[n]);
#pragma omp parallel for schedule(static) num_threads(int(s.threads)) if (s.threads > 1)
  for (std::size_t k = 0; k < n; ++k)
    std::copy_n(s.blocks[s.block_of[k]].data() + s.at[k], s.counts[k + 1],
                indices.data() + offsets[k]);
  for (auto& b : s.blocks)
    std::vector<std::uint32_t>().swap(b);
}

// A CSR list of some rows (ascending), as gather() leaves it.
struct RowLists {
  std::vector<std::uint32_t> rows;
  std::vector<std::size_t> offsets;
  UninitializedVector<std::uint32_t> indices;
};

template <int D>
RowLists search_and_gather(const detail::SlabTrees<D>& trees, const double* x,
                           std::vector<std::uint32_t> rows, double r2, int n_threads,
                           double per_query) {
  RowLists out;
  out.rows = std::move(rows);
  SearchBlocks s =
      search_rows<D>(trees, x, out.rows.data(), out.rows.size(), r2, n_threads, per_query);
  gather(s, out.offsets, out.indices);
  return out;
}

}  // namespace

template <int D>
void NeighbourList<D>::build(const std::vector<double>& positions, std::size_t n_points,
                             std::size_t n_query, double radius) {
  if (n_points > std::size_t(UINT32_MAX)) throw std::length_error("too many particles");
  // The list's storage is freed before the search rather than reused, and the trees before the
  // list is allocated: the peak is the search buffers plus the list. The previous list's mean
  // length sizes the buffers.
  const double per_query =
      indices_.empty() ? 0.0 : kSpareFactor * double(indices_.size()) / double(size());
  UninitializedVector<std::uint32_t>().swap(indices_);
  const int n_threads = n_query >= kMinParallelQueries ? omp_get_max_threads() : 1;
  const double* x = positions.data();
  SearchBlocks s;
  {
    const detail::SlabTrees<D> trees(x, n_points, n_threads, kLeafSize);
    s = search_rows<D>(trees, x, nullptr, n_query, radius * radius, n_threads, per_query);
  }
  gather(s, offsets_, indices_);
  built_at_.assign(x, x + n_query * D);
  n_points_ = n_points;
  radius_ = radius;
  searched_ = n_query;
  valid_ = true;
}

// Why the kept lists are complete: say row i keeps its list, searched at an earlier build or
// update t_a, and point j (a row or a ghost) is within the radius of i now. Row i is static (it
// has not moved at any update since t_a, or it would have been searched) and no point that moved
// is within the radius of it now, so j did not move at this update. Let t_m be the last update
// at which j moved (the first build if none): j has been where it is now at every update since
// t_m, and so has i since t_a. If t_m > t_a, i would have been within the radius of j, a point
// that moved, at t_m, and searched then; so t_m <= t_a, j was where it is now at t_a (a ghost
// under another number), and i's search found it. For a ghost j, i's list then holds a ghost
// and i is searched now: a kept row has no ghost within the radius.
template <int D>
void NeighbourList<D>::update(const std::vector<double>& positions, std::size_t n_points,
                              std::size_t n_query, double radius,
                              const std::vector<std::uint32_t>& ghost_source) {
  if (!valid_ || n_query != size() || radius != radius_ || ghost_source.size() < n_points - n_query)
    return build(positions, n_points, n_query, radius);
  if (n_points > std::size_t(UINT32_MAX)) throw std::length_error("too many particles");
  const double* x = positions.data();
  const bool threads = n_query >= kMinParallelQueries;
  // What each row takes: its kept list, or the first or second search's.
  enum : std::uint8_t { kKept, kFirst, kSecond };
  std::vector<std::uint8_t> source(n_query);
  std::vector<std::uint8_t> moved(n_points);
  std::size_t n_moved = 0;
#pragma omp parallel for reduction(+ : n_moved) if (threads)
  for (std::size_t i = 0; i < n_query; ++i) {
    bool m = false;
    for (std::size_t a = 0; a < std::size_t(D); ++a)
      m = m || x[i * D + a] != built_at_[i * D + a];
    const bool lists_ghost = count(i) > 0 && indices_[offsets_[i + 1] - 1] >= n_query;
    moved[i] = m;
    source[i] = m || lists_ghost ? kFirst : kKept;
    n_moved += m;
  }
  if (n_moved == n_query) return build(positions, n_points, n_query, radius);
  // Ghosts in creation order: a source is an owned row or an earlier ghost.
  std::vector<std::uint32_t> moved_ghosts;
  for (std::size_t g = n_query; g < n_points; ++g)
    if ((moved[g] = moved[ghost_source[g - n_query]])) moved_ghosts.push_back(std::uint32_t(g));

  const double per_query = kSpareFactor * double(indices_.size()) / double(size());
  const int n_threads = threads ? omp_get_max_threads() : 1;
  const double r2 = radius * radius;
  const auto rows_of = [&](std::uint8_t which) {
    std::vector<std::uint32_t> rows;
    for (std::size_t i = 0; i < n_query; ++i)
      if (source[i] == which) rows.push_back(std::uint32_t(i));
    return rows;
  };
  RowLists first, second;
  {
    const detail::SlabTrees<D> trees(x, n_points, n_threads, kLeafSize);
    first = search_and_gather<D>(trees, x, rows_of(kFirst), r2, n_threads, per_query);
    // The kept rows within the radius of a point that moved: in a moved row's new list, and
    // found by a search about each moved ghost.
    const auto mark = [&](const std::uint32_t* begin, const std::uint32_t* end) {
      for (const std::uint32_t* j = begin; j != end; ++j)
        if (*j < n_query && source[*j] == kKept) source[*j] = kSecond;
    };
    for (std::size_t k = 0; k < first.rows.size(); ++k)
      if (moved[first.rows[k]])
        mark(first.indices.data() + first.offsets[k], first.indices.data() + first.offsets[k + 1]);
    const RowLists about_ghosts =
        search_and_gather<D>(trees, x, std::move(moved_ghosts), r2, n_threads, per_query);
    mark(about_ghosts.indices.data(), about_ghosts.indices.data() + about_ghosts.indices.size());
    second = search_and_gather<D>(trees, x, rows_of(kSecond), r2, n_threads, per_query);
  }

  // The new CSR list, row by row from the kept list or a search's.
  std::vector<std::size_t> offsets(n_query + 1);
  offsets[0] = 0;
  {
    std::size_t k1 = 0, k2 = 0;
    for (std::size_t i = 0; i < n_query; ++i) {
      std::size_t n = count(i);
      if (source[i] == kFirst) n = first.offsets[k1 + 1] - first.offsets[k1], ++k1;
      if (source[i] == kSecond) n = second.offsets[k2 + 1] - second.offsets[k2], ++k2;
      offsets[i + 1] = offsets[i] + n;
    }
  }
  UninitializedVector<std::uint32_t> indices(offsets[n_query]);
#pragma omp parallel if (threads)
  {
    const std::size_t nt = std::size_t(omp_get_num_threads());
    const std::size_t t = std::size_t(omp_get_thread_num());
    const std::size_t lo = n_query * t / nt, hi = n_query * (t + 1) / nt;
    std::size_t k1 =
        std::size_t(std::lower_bound(first.rows.begin(), first.rows.end(), std::uint32_t(lo)) -
                    first.rows.begin());
    std::size_t k2 =
        std::size_t(std::lower_bound(second.rows.begin(), second.rows.end(), std::uint32_t(lo)) -
                    second.rows.begin());
    for (std::size_t i = lo; i < hi; ++i) {
      const std::uint32_t* from = indices_.data() + offsets_[i];
      if (source[i] == kFirst) from = first.indices.data() + first.offsets[k1++];
      if (source[i] == kSecond) from = second.indices.data() + second.offsets[k2++];
      std::copy(from, from + (offsets[i + 1] - offsets[i]),
                indices.begin() + std::ptrdiff_t(offsets[i]));
    }
  }
  offsets_.swap(offsets);
  indices_.swap(indices);
  built_at_.assign(x, x + n_query * D);
  n_points_ = n_points;
  searched_ = first.rows.size() + second.rows.size();
}

template <int D>
void NeighbourList<D>::set_mirrors(const std::vector<Mirror>& planes) {
  images_.clear();
  centring_ = planes.size() <= kMaxMirrorsForCentring;
  axis_aligned_ = true;
  for (const Mirror& m : planes)
    for (int a = 0; a < D; ++a)
      for (int b = 0; b < D; ++b)
        axis_aligned_ = axis_aligned_ && (a == b ? std::abs(m[std::size_t(a * D + b)]) == 1.0
                                                 : m[std::size_t(a * D + b)] == 0.0);
  if (!centring_) return;
  // Every ordered composition R_km ... R_k1 (k1 < ... < km): the ghost chains make_ghosts can
  // create, plane by plane.
  for (unsigned mask = 1; mask < (1u << planes.size()); ++mask) {
    Mirror m{};
    for (int a = 0; a < D; ++a)
      m[std::size_t(a * D + a)] = 1.0;
    for (std::size_t k = 0; k < planes.size(); ++k) {
      if (!(mask & (1u << k))) continue;
      Mirror next{};
      for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
          for (int c = 0; c < D; ++c)
            next[std::size_t(a * D + b)] +=
                planes[k][std::size_t(a * D + c)] * m[std::size_t(c * D + b)];
      m = next;
    }
    images_.push_back(m);
  }
}

template <int D>
double NeighbourList<D>::closing_bound(const std::vector<double>& positions,
                                       std::size_t n_query) const {
  // One pass: the largest |d| and the bounding box of the displacements with their mirror
  // images. |s - c| <= half the box diagonal for every s, with c the box centre, so the
  // diagonal bounds 2 max |s - c| without a second pass.
  const double* x = positions.data();
  const double* x0 = built_at_.data();
  // Axis-aligned mirrors (the RZ axis, walls normal to an axis) flip components: their images'
  // box is the flipped box of the displacements, so only general mirrors are applied per row.
  const std::size_t n_general = axis_aligned_ ? 0 : images_.size();
  const Mirror* img = images_.data();
  const bool threads = n_query >= kMinParallelQueries;
  double lo[D], hi[D], max_d2 = 0.0;
  std::fill_n(lo, D, std::numeric_limits<double>::infinity());
  std::fill_n(hi, D, -std::numeric_limits<double>::infinity());
#pragma omp parallel for reduction(min : lo[:D]) reduction(max : hi[:D], max_d2) if (threads)
  for (std::size_t i = 0; i < n_query; ++i) {
    double d[D], d2 = 0.0;
    for (int a = 0; a < D; ++a) {
      d[a] = x[i * D + std::size_t(a)] - x0[i * D + std::size_t(a)];
      d2 += d[a] * d[a];
      lo[a] = std::min(lo[a], d[a]);
      hi[a] = std::max(hi[a], d[a]);
    }
    max_d2 = std::max(max_d2, d2);
    for (std::size_t m = 0; m < n_general; ++m)
      for (int a = 0; a < D; ++a) {
        double s = 0.0;
        for (int b = 0; b < D; ++b)
          s += img[m][std::size_t(a * D + b)] * d[b];
        lo[a] = std::min(lo[a], s);
        hi[a] = std::max(hi[a], s);
      }
  }
  if (!centring_) return 2.0 * std::sqrt(max_d2);
  if (axis_aligned_) {
    double lo0[D], hi0[D];
    std::copy_n(lo, D, lo0);
    std::copy_n(hi, D, hi0);
    for (const Mirror& m : images_)
      for (int a = 0; a < D; ++a)
        if (m[std::size_t(a * D + a)] < 0.0)
          lo[a] = std::min(lo[a], -hi0[a]), hi[a] = std::max(hi[a], -lo0[a]);
  }
  double diagonal2 = 0.0;
  for (int a = 0; a < D; ++a)
    diagonal2 += (hi[a] - lo[a]) * (hi[a] - lo[a]);
  return std::sqrt(std::min(4.0 * max_d2, diagonal2));
}

template <int D>
bool NeighbourList<D>::stale(const std::vector<double>& positions, std::size_t n_query,
                             double interaction_radius) const {
  if (!valid_ || n_query != size()) return true;
  return closing_bound(positions, n_query) + interaction_radius > radius_;
}

template <int D>
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const std::vector<double>& x,
                                                               std::size_t n_points,
                                                               std::size_t n_query, double radius) {
  std::vector<std::vector<std::uint32_t>> out(n_query);
  for (std::size_t i = 0; i < n_query; ++i)
    for (std::size_t j = 0; j < n_points; ++j) {
      if (j == i) continue;
      double d2 = 0.0;
      for (int k = 0; k < D; ++k)
        d2 += (x[i * D + k] - x[j * D + k]) * (x[i * D + k] - x[j * D + k]);
      if (d2 < radius * radius) out[i].push_back(std::uint32_t(j));
    }
  return out;
}

template class NeighbourList<1>;
template class NeighbourList<2>;
template class NeighbourList<3>;
template std::vector<std::vector<std::uint32_t>> brute_force_neighbours<1>(
    const std::vector<double>&, std::size_t, std::size_t, double);
template std::vector<std::vector<std::uint32_t>> brute_force_neighbours<2>(
    const std::vector<double>&, std::size_t, std::size_t, double);
template std::vector<std::vector<std::uint32_t>> brute_force_neighbours<3>(
    const std::vector<double>&, std::size_t, std::size_t, double);

}  // namespace sphimpact::sph

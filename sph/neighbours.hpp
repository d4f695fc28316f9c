// Neighbour lists: nanoflann k-d trees over the particles' position field, read in place
// through an adaptor (no copy), radius search into a compact CSR list with each particle's
// neighbours sorted by index (self excluded).
//
// The list is built with a search radius = interaction radius + skin and stays valid while no
// pair can have closed in by more than the skin. A pair (i, j) closes by at most
// |d_i - d_j| <= |d_i - c| + |d_j - c| for any vector c (d the displacements since the build),
// so the owner rebuilds when 2 max |d - c| + interaction radius now > search radius, bounded
// by 2 max |d| (c = 0) or by the diagonal of the displacements' bounding box (c its centre),
// whichever is smaller: a body that translates into one at rest (the rod into the glass)
// closes pairs by its displacement u, not 2u. Mirror ghosts move by the mirrored displacement of
// their source, so the mirror images of every displacement (set_mirrors) are in the set too, which
// also covers ghosts that a later build would add. Sums must skip listed pairs beyond the kernel
// support; with sorted lists that makes every sum independent of when the list was built
// (bit-identical continuation after a restart, for any rebuild schedule).
//
// Build (neighbour_slabs.hpp): with T threads the points are split at T - 1 quantiles of the
// longest axis into slabs, one k-d tree per slab, built concurrently; each query searches the
// slabs whose bounding box it reaches. Slabs are an implementation detail: the sorted lists
// are the same for any slab count.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/uninitialized_vector.hpp"

namespace sphimpact::sph {

template <int D>
class NeighbourList {
 public:
  using Mirror = std::array<double, D * D>;  // linear part of a reflection, row-major

  // Lists the neighbours within `radius` of each of the first n_query points among all
  // n_points (positions particle-major, D per point), and remembers the query positions.
  void build(const std::vector<double>& positions, std::size_t n_points, std::size_t n_query,
             double radius);

  // The list build() would give for the current positions within `radius`, searching again
  // only the rows whose list can have changed since the last build or update: rows that moved
  // (a coordinate differs from the last one's), static rows within `radius` of a point that
  // moved, and rows that list a ghost. Ghosts are the points beyond n_query, renumbered at every
  // build: ghost_source[g] is the point (owned or an earlier ghost) that point n_query + g is
  // the image of, so a ghost moved when its source did. The other rows keep their list, which
  // may then also hold points now beyond the radius (rows that moved away; the pair loops skip
  // pairs beyond the kernel support). Why: ahead of the first wave the particles are exactly at
  // rest, and their searches were most of a rebuild in the glass run's first microseconds. A
  // full build() when nothing can be kept: no valid list, another query count or radius, or
  // every row moved.
  void update(const std::vector<double>& positions, std::size_t n_points, std::size_t n_query,
              double radius, const std::vector<std::uint32_t>& ghost_source);

  // Rows the last build or update searched (n_query for a build).
  std::size_t searched() const { return searched_; }

  // True when the list no longer covers every pair within interaction_radius.
  bool stale(const std::vector<double>& positions, std::size_t n_query,
             double interaction_radius) const;

  // The mirror planes whose ghosts are among the points, in ghost creation order (a ghost of
  // plane k may be made from ghosts of planes before k).
  void set_mirrors(const std::vector<Mirror>& planes);

  std::span<const std::uint32_t> of(std::size_t i) const {
    return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
  }
  std::size_t count(std::size_t i) const { return offsets_[i + 1] - offsets_[i]; }
  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  double radius() const { return radius_; }
  void invalidate() { valid_ = false; }
  bool valid() const { return valid_; }

 private:
  // Upper bound of the distance by which any pair (ghosts included) has closed since the build.
  double closing_bound(const std::vector<double>& positions, std::size_t n_query) const;

  std::vector<std::size_t> offsets_;
  UninitializedVector<std::uint32_t> indices_;  // each update fills it whole: no zero-fill
  std::vector<double> built_at_;                // query positions at build time
  std::vector<Mirror> images_;  // every composition of mirrors a ghost's displacement can take
  bool centring_ = true;        // false: too many mirrors, bound about 0 only
  bool axis_aligned_ = true;    // every mirror flips coordinate axes (diagonal +-1)
  std::size_t n_points_ = 0;
  std::size_t searched_ = 0;
  double radius_ = 0.0;
  bool valid_ = false;
};

// The brute-force oracle the tests compare against (O(n^2), sorted, self excluded).
template <int D>
std::vector<std::vector<std::uint32_t>> brute_force_neighbours(const std::vector<double>& positions,
                                                               std::size_t n_points,
                                                               std::size_t n_query, double radius);

}  // namespace sphimpact::sph

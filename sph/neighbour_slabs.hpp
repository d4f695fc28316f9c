// Slab k-d trees behind NeighbourList (neighbours.hpp); included by neighbours.cpp only.
//
// nanoflann 1.4 builds a tree on one thread, and at 1e5 particles in RZ that build was the
// serial part of the step that bounded the 2-thread efficiency. So the points are split at
// quantiles of the longest axis of their bounding box into one slab per thread, and each slab
// gets its own nanoflann tree, built concurrently, over the particle positions in place
// through an index adaptor (no copy of the positions). A query searches every slab whose
// bounding box lies within the radius (one slab away from the cuts, two near them).
#pragma once

#include <omp.h>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <nanoflann.hpp>
#include <numeric>
#include <vector>

namespace sphimpact::sph::detail {

template <int D>
struct Box {
  std::array<double, D> lo, hi;
};

// nanoflann's dataset interface over one slab: the slab's point k is particle idx[k].
template <int D>
struct SlabCloud {
  const double* x = nullptr;
  const std::uint32_t* idx = nullptr;
  std::size_t n = 0;
  Box<D> box;
  std::size_t kdtree_get_point_count() const { return n; }
  double kdtree_get_pt(std::size_t k, std::size_t dim) const {
    return x[std::size_t(idx[k]) * D + dim];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox& bb) const {  // known from the split: saves nanoflann a pass
    for (int a = 0; a < D; ++a)
      bb[std::size_t(a)].low = box.lo[std::size_t(a)],
      bb[std::size_t(a)].high = box.hi[std::size_t(a)];
    return true;
  }
};

// nanoflann result set: appends the particle indices within the radius to a list (no
// intermediate vector of index-distance pairs).
struct ListSink {
  using DistanceType = double;
  using IndexType = std::size_t;
  double r2;
  const std::uint32_t* idx;
  std::vector<std::uint32_t>* out;
  bool addPoint(double d2, std::size_t k) {
    if (d2 < r2) out->push_back(idx[k]);
    return true;
  }
  double worstDist() const { return r2; }
  bool full() const { return true; }
};

template <int D>
Box<D> bounding_box(const double* x, const std::uint32_t* idx, std::size_t n) {
  Box<D> b;
  b.lo.fill(std::numeric_limits<double>::infinity());
  b.hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t a = 0; a < std::size_t(D); ++a) {
      const double v = x[std::size_t(idx[k]) * D + a];
      b.lo[a] = std::min(b.lo[a], v);
      b.hi[a] = std::max(b.hi[a], v);
    }
  return b;
}

template <int D>
double squared_distance_to(const Box<D>& b, const double* q) {
  double d2 = 0.0;
  for (std::size_t a = 0; a < std::size_t(D); ++a) {
    const double d = std::max({b.lo[a] - q[a], 0.0, q[a] - b.hi[a]});
    d2 += d * d;
  }
  return d2;
}

template <int D>
class SlabTrees {
 public:
  using Tree =
      nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, SlabCloud<D>>,
                                          SlabCloud<D>, D>;

  // Splits the n points (particle-major, D per point) into n_slabs and builds their trees, one
  // slab per thread.
  SlabTrees(const double* x, std::size_t n, int n_slabs, std::size_t leaf_size) {
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), std::uint32_t(0));
    split(x, std::size_t(std::max(n_slabs, 1)));
    trees_.resize(clouds_.size());
#pragma omp parallel for schedule(static, 1) if (clouds_.size() > 1)
    for (std::size_t s = 0; s < clouds_.size(); ++s) {
      auto& c = clouds_[s];
      c.box = bounding_box<D>(x, c.idx, c.n);
      if (c.n > 0)
        trees_[s] =
            std::make_unique<Tree>(D, c, nanoflann::KDTreeSingleIndexAdaptorParams(leaf_size));
    }
  }

  SlabTrees(const SlabTrees&) = delete;  // the trees refer to clouds_
  SlabTrees& operator=(const SlabTrees&) = delete;

  // Appends the points within sqrt(r2) of q to out, unsorted.
  void query(const double* q, double r2, std::vector<std::uint32_t>& out) const {
    const nanoflann::SearchParams params(32, 0.0f, false);
    for (std::size_t s = 0; s < clouds_.size(); ++s) {
      if (!trees_[s] || !(squared_distance_to<D>(clouds_[s].box, q) < r2)) continue;
      ListSink sink{r2, clouds_[s].idx, &out};
      trees_[s]->findNeighbors(sink, q, params);
    }
  }

  // Calls f(point) for every point, slab after slab, each slab in its tree's leaf order (the
  // order nanoflann keeps its points in: consecutive points are close in space).
  template <class F>
  void for_each_in_tree_order(F&& f) const {
    for (std::size_t s = 0; s < clouds_.size(); ++s)
      if (trees_[s])
        for (const std::uint32_t k : trees_[s]->vAcc)
          f(clouds_[s].idx[k]);
  }

  std::size_t size() const {
    return order_.size();
  }

 private:
  // Cuts order_ at the slab quantiles of the longest axis (nth_element: the one serial pass).
  void split(const double* x, std::size_t n_slabs) {
    const std::size_t n = order_.size();
    if (n < n_slabs) n_slabs = 1;
    std::size_t axis = 0;
    if (n_slabs > 1) {
      const Box<D> all = bounding_box<D>(x, order_.data(), n);
      for (std::size_t a = 1; a < std::size_t(D); ++a)
        if (all.hi[a] - all.lo[a] > all.hi[axis] - all.lo[axis]) axis = a;
    }
    const auto below = [&](std::uint32_t i, std::uint32_t j) {
      return x[std::size_t(i) * D + axis] < x[std::size_t(j) * D + axis];
    };
    clouds_.resize(n_slabs);
    std::size_t begin = 0;
    for (std::size_t s = 0; s < n_slabs; ++s) {
      const std::size_t end = n * (s + 1) / n_slabs;
      if (s + 1 < n_slabs)
        std::nth_element(order_.begin() + std::ptrdiff_t(begin),
                         order_.begin() + std::ptrdiff_t(end), order_.end(), below);
      clouds_[s].x = x;
      clouds_[s].idx = order_.data() + begin;
      clouds_[s].n = end - begin;
      begin = end;
    }
  }

  std::vector<std::uint32_t> order_;  // particle indices, slab after slab
  std::vector<SlabCloud<D>> clouds_;  // fixed before the trees are made: they refer to them
  std::vector<std::unique_ptr<Tree>> trees_;
};

}  // namespace sphimpact::sph::detail

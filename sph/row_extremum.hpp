// The extreme of per-row values kept up to date as rows change, for the reductions that the
// step takes over every row (the CFL vote, the step-rejection bounds) when most rows do not
// change: a dormant row's values stay as they were, so only the changed rows are visited.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "sph/reductions.hpp"

namespace sphimpact::sph {

// n values in blocks of kBlock rows, each block's winner kept (the smallest value, or the
// largest with `largest`; ties to the lower row; NaN never wins): set() marks a block, best()
// scans the marked blocks again and then the block winners. So k changed rows cost about
// k + n / kBlock value tests (the changed rows of a step cluster in index ranges: a body, the
// rows a wave has reached) instead of a pass over all n. best(init) is what extremum() in
// reductions.hpp gives over the same values from init: the winning value and the first row
// holding it, or init and row 0 when no value beats init.
class RowExtremum {
 public:
  explicit RowExtremum(bool largest) : largest_(largest) {}

  // n values, value(i) for row i.
  template <class Value>
  void assign(std::size_t n, Value value) {
    values_.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      values_[i] = value(i);
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    winner_.assign(blocks, kNone);
    stale_.assign(blocks, 1);
  }

  void set(std::size_t i, double v) {
    values_[i] = v;
    stale_[i / kBlock] = 1;
  }

  Extremum best(double init) const {
    std::uint32_t w = kNone;
    for (std::size_t b = 0; b < winner_.size(); ++b) {
      if (stale_[b]) {
        std::uint32_t bw = kNone;
        const std::size_t end = std::min(values_.size(), (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < end; ++i)
          bw = match(bw, std::uint32_t(i));
        winner_[b] = bw;
        stale_[b] = 0;
      }
      w = match(w, winner_[b]);
    }
    if (w == kNone || !better(values_[w], init)) return {init, 0};
    return {values_[w], w};
  }

  std::size_t size() const { return values_.size(); }

 private:
  static constexpr std::size_t kBlock = 64;
  static constexpr std::uint32_t kNone = UINT32_MAX;
  bool better(double a, double b) const { return largest_ ? a > b : a < b; }
  // The winner of rows a < b (either may be kNone): b only if it is strictly better, or a is
  // NaN and b is not.
  std::uint32_t match(std::uint32_t a, std::uint32_t b) const {
    if (b == kNone) return a;
    if (a == kNone) return std::isnan(values_[b]) ? kNone : b;
    const double va = values_[a], vb = values_[b];
    return !std::isnan(vb) && better(vb, va) ? b : a;
  }

  bool largest_;
  std::vector<double> values_;
  mutable std::vector<std::uint32_t> winner_;  // per block: its winning row, or kNone
  mutable std::vector<std::uint8_t> stale_;    // per block: a value changed since the scan
};

}  // namespace sphimpact::sph

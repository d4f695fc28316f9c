// Contiguous slices of the rows [0, n) for the threads of a row loop whose rows cost unequal
// time, moved toward equal measured time from one call to the next.
//
// Why: the material update of the glass scene costs more per row in the copper rod (the last
// rows) than in the glass, so libgomp's equal static slices left one thread waiting: at 1e4
// particles on 2 threads the thread with the rod took 0.243 s against 0.180 s over 200 steps.
// Dynamic chunks balance but lose the cache affinity of the static slices (a core writing lines
// that the other core holds waits for their invalidation; sph/row_loops.hpp). Contiguous slices
// that move a little keep most rows on the thread whose cache holds them. Which thread takes a
// row never changes a result: in these loops a row writes only its own results and reads only
// what no row of the loop writes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace sphimpact::sph {

class BalancedSlices {
 public:
  // Rows [lo, hi) of thread t of nt over n rows: libgomp's static slices (the first n % nt
  // threads take one row more) until measured, and whenever n or nt changes.
  struct Slice {
    std::size_t lo, hi;
  };
  Slice slice(std::size_t t, std::size_t nt, std::size_t n) const {
    if (bounds_.size() == nt + 1 && n_ == n) return {bounds_[t], bounds_[t + 1]};
    const std::size_t q = n / nt, extra = n % nt;
    const std::size_t lo = t * q + std::min(t, extra);
    return {lo, lo + q + (t < extra ? 1 : 0)};
  }

  // The slices used by a call and each thread's time in it (seconds[t] for slices[t]); moves
  // each inner boundary kDamping of the way to where the measured cost, taken as uniform within
  // each slice, splits evenly. Damped, so that the timing noise of one call does not swing it.
  void rebalance(const std::vector<Slice>& slices, const std::vector<double>& seconds,
                 std::size_t n) {
    const std::size_t nt = slices.size();
    double total = 0.0;
    for (const double s : seconds)
      total += s;
    bounds_.assign(nt + 1, 0);
    for (std::size_t t = 0; t < nt; ++t)
      bounds_[t + 1] = slices[t].hi;
    n_ = n;
    if (!(total > 0.0) || nt < 2) return;
    std::vector<std::size_t> moved(bounds_);
    for (std::size_t b = 1; b < nt; ++b) {
      const double target = total * double(b) / double(nt);
      // The row where the cumulative cost reaches `target`: inside the slice where it does.
      double before = 0.0;
      std::size_t t = 0;
      while (t + 1 < nt && before + seconds[t] < target)
        before += seconds[t++];
      const Slice& s = slices[t];
      const double width = double(s.hi - s.lo);
      const double fraction =
          seconds[t] > 0.0 ? std::clamp((target - before) / seconds[t], 0.0, 1.0) : 1.0;
      const double balanced = double(s.lo) + fraction * width;
      // Damped, rounded to rows; at least one row while a whole row away, so it comes within
      // one row of the balance.
      const double now = double(bounds_[b]), gap = balanced - now;
      double step = std::round(kDamping * gap);
      if (step == 0.0 && std::abs(gap) >= 1.0) step = gap > 0.0 ? 1.0 : -1.0;
      moved[b] = std::size_t(std::max(now + step, 0.0));
    }
    for (std::size_t b = 1; b < nt; ++b)  // ordered, inside [0, n]
      moved[b] = std::clamp(moved[b], moved[b - 1], n);
    moved[nt] = n;
    bounds_ = std::move(moved);
  }

  static constexpr double kDamping = 0.5;

 private:
  std::vector<std::size_t> bounds_;  // bounds_[t], bounds_[t + 1]: thread t's rows
  std::size_t n_ = 0;
};

}  // namespace sphimpact::sph

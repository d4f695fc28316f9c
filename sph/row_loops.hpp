// Row loops on the threads, with the schedule their work calls for.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/balanced_slices.hpp"

namespace sphimpact::sph {

// Runs body(i) for every i in [0, n). When every row does work (uniform), a static partition:
// the contiguous slices the other row loops take (the pair loops run static over the active
// rows), so each thread writes rows its own cache holds. Dynamic chunks when only some rows do
// work and those cluster in index ranges (dormant rows skipped), for balance. Why the affinity
// matters: with dynamic chunks in the material update and the force loop's stress terms, the
// material stage of the glass scene at 1e5 particles took as long on 2 threads as on 1 (0.21 s
// over 20 steps, docs/benchmarks.md "Session 9"): a core writing lines that the other core has
// read waits for their invalidation.
template <class Body>
void for_rows(std::size_t n, bool uniform, std::size_t chunk, bool threads, Body&& body) {
  if (uniform) {
#pragma omp parallel for schedule(static) if (threads)
    for (std::size_t i = 0; i < n; ++i)
      body(i);
  } else {
#pragma omp parallel for schedule(dynamic, chunk) if (threads)
    for (std::size_t i = 0; i < n; ++i)
      body(i);
  }
}

// The parallel region of a balanced row loop: each thread runs work(slice) on its slice of
// `balance` (sph/balanced_slices.hpp), timed, and the slices are rebalanced from those times
// after the region.
template <class Work>
void balanced_region(std::size_t n, BalancedSlices& balance, Work&& work) {
  const std::size_t max_threads = std::size_t(omp_get_max_threads());
  std::vector<BalancedSlices::Slice> used(max_threads, BalancedSlices::Slice{0, 0});
  std::vector<double> seconds(max_threads, 0.0);
  std::size_t nt = 1;
#pragma omp parallel num_threads(int(max_threads))
  {
    const std::size_t t = std::size_t(omp_get_thread_num()),
                      team = std::size_t(omp_get_num_threads());
    if (t == 0) nt = team;  // read after the region
    const BalancedSlices::Slice slice = balance.slice(t, team, n);
    used[t] = slice;
    const double start = omp_get_wtime();
    work(slice);
    seconds[t] = omp_get_wtime() - start;
  }
  used.resize(nt);
  seconds.resize(nt);
  balance.rebalance(used, seconds, n);
}

// body(k) for every k in [0, n) on the threads (from `threads`), each thread over its
// contiguous slice of `balance`: for row loops whose rows cost unequal time, where equal static
// slices leave a thread waiting and dynamic chunks lose the cache affinity.
template <class Body>
void for_balanced_rows(std::size_t n, BalancedSlices& balance, bool threads, Body&& body) {
  if (!threads) {
    for (std::size_t k = 0; k < n; ++k)
      body(k);
    return;
  }
  balanced_region(n, balance, [&](BalancedSlices::Slice slice) {
    for (std::size_t k = slice.lo; k < slice.hi; ++k)
      body(k);
  });
}

// range(m, first, last) for each list m of `members` (the ascending owned rows of each
// material) and the part [first, last) of it inside the calling thread's slice of the rows
// [0, n), in one parallel region for all lists (as for_balanced_rows): the threads wait once
// per call, on the balance of all lists together, rather than once per list.
template <class Range>
void for_member_slices(const std::vector<std::vector<std::size_t>>& members, std::size_t n,
                       BalancedSlices& balance, Range&& range) {
  balanced_region(n, balance, [&](BalancedSlices::Slice slice) {
    for (std::size_t m = 0; m < members.size(); ++m) {
      const auto& rows = members[m];
      const auto first = std::lower_bound(rows.begin(), rows.end(), slice.lo);
      const auto last = std::lower_bound(first, rows.end(), slice.hi);
      if (first != last)
        range(m, std::size_t(first - rows.begin()), std::size_t(last - rows.begin()));
    }
  });
}

// f(i) for each row i of `rows` (ascending and distinct, among the n owned ones) on the
// threads, from min_parallel rows up. The integrator's updates visit only the rows with a
// non-zero rate, so that the others are not written at all (a dormant row ends the step bit for
// bit as it started) and cost nothing; with every row listed (no dormant rows), a plain loop
// over 0 .. n - 1.
template <class F>
void for_each_row(const std::vector<std::uint32_t>& rows, std::size_t n, std::size_t min_parallel,
                  F&& f) {
  const std::size_t m = rows.size();
  if (m == n) {
#pragma omp parallel for schedule(static) if (n >= min_parallel)
    for (std::size_t i = 0; i < n; ++i)
      f(i);
  } else {
#pragma omp parallel for schedule(static) if (m >= min_parallel)
    for (std::size_t k = 0; k < m; ++k)
      f(std::size_t(rows[k]));
  }
}

}  // namespace sphimpact::sph

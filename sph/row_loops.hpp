// Row loops on the threads, with the schedule their work calls for.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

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

// body(k) for every k with rows[k] in [0, n) (rows ascending: the members of one material), each
// thread taking the members inside its own contiguous slice of [0, n), the slice the static row
// loops give it, rather than a static share of the members: so a thread writes the rows whose
// rates it computed (the same cache affinity as for_rows). Dynamic chunks when not uniform.
template <class Body>
void for_member_rows(const std::vector<std::size_t>& rows, std::size_t n, bool uniform,
                     std::size_t chunk, bool threads, Body&& body) {
  if (!uniform || !threads) return for_rows(rows.size(), uniform, chunk, threads, body);
#pragma omp parallel
  {
    const std::size_t nt = std::size_t(omp_get_num_threads()),
                      t = std::size_t(omp_get_thread_num());
    // libgomp's static partition: the first n % nt threads take one row more.
    const std::size_t q = n / nt, extra = n % nt;
    const std::size_t lo = t * q + std::min(t, extra), hi = lo + q + (t < extra ? 1 : 0);
    const auto first = std::lower_bound(rows.begin(), rows.end(), lo);
    const auto last = std::lower_bound(first, rows.end(), hi);
    for (auto k = std::size_t(first - rows.begin()); k < std::size_t(last - rows.begin()); ++k)
      body(k);
  }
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

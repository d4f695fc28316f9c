// BalancedSlices against the balance point of a known cost, and for_member_slices against the
// set of rows it must visit: every member of every list exactly once per call, on any split.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <vector>

#include "sph/row_loops.hpp"

using namespace sphimpact::sph;

namespace {

// The time each slice takes when row i costs cost[i] (the measurement, without noise).
std::vector<double> slice_costs(const std::vector<BalancedSlices::Slice>& slices,
                                const std::vector<double>& cost) {
  std::vector<double> out;
  for (const auto& s : slices)
    out.push_back(std::accumulate(cost.begin() + std::ptrdiff_t(s.lo),
                                  cost.begin() + std::ptrdiff_t(s.hi), 0.0));
  return out;
}

std::vector<BalancedSlices::Slice> slices_of(const BalancedSlices& b, std::size_t nt,
                                             std::size_t n) {
  std::vector<BalancedSlices::Slice> out;
  for (std::size_t t = 0; t < nt; ++t)
    out.push_back(b.slice(t, nt, n));
  return out;
}

}  // namespace

TEST_CASE("Balanced slices: libgomp's static slices until measured") {
  const BalancedSlices b;
  // libgomp: 10 rows on 3 threads are 4, 3, 3.
  const auto s = slices_of(b, 3, 10);
  CHECK(s[0].lo == 0);
  CHECK(s[0].hi == 4);
  CHECK(s[1].hi == 7);
  CHECK(s[2].hi == 10);
}

TEST_CASE("Balanced slices: the boundaries converge to equal cost") {
  // Rows 0-799 cost 1, rows 800-999 cost 3 (a cheap material and a costly one). The exact
  // split into equal halves of the total 1400 is at row 700; into thirds (466.7 each) at rows
  // 466.67 and 800 + (933.3 - 800) / 3 = 844.4. Tolerance: 3 rows. Why: rebalance() takes the
  // cost as uniform within each slice, so near the balance it sees the gap scaled by the local
  // cost over the slice's mean, at worst 1/3 here, and it stops moving once it sees less than
  // one row: the fixed point lies within 3 rows. 30 calls: damping 0.5 halves the gap per call.
  std::vector<double> cost(1000, 1.0);
  std::fill(cost.begin() + 800, cost.end(), 3.0);
  for (const std::size_t nt : {2u, 3u}) {
    BalancedSlices b;
    for (int call = 0; call < 30; ++call) {
      const auto s = slices_of(b, nt, cost.size());
      b.rebalance(s, slice_costs(s, cost), cost.size());
    }
    const auto s = slices_of(b, nt, cost.size());
    const double total = std::accumulate(cost.begin(), cost.end(), 0.0);
    // The exact boundaries of the cumulative cost at total * k / nt.
    for (std::size_t k = 1; k < nt; ++k) {
      const double target = total * double(k) / double(nt);
      const double exact = target <= 800.0 ? target : 800.0 + (target - 800.0) / 3.0;
      INFO("threads " << nt << ", boundary " << k);
      CHECK(std::abs(double(s[k].lo) - exact) <= 3.0);
    }
    CHECK(s.front().lo == 0);
    CHECK(s.back().hi == cost.size());
  }
}

TEST_CASE("Balanced slices: a new row count restarts from the static slices") {
  std::vector<double> cost(100, 1.0);
  std::fill(cost.begin(), cost.begin() + 10, 50.0);
  BalancedSlices b;
  for (int call = 0; call < 10; ++call) {
    const auto s = slices_of(b, 2, 100);
    b.rebalance(s, slice_costs(s, cost), 100);
  }
  CHECK(b.slice(0, 2, 100).hi < 20);  // moved toward the costly first rows
  CHECK(b.slice(0, 2, 120).hi == 60);
  CHECK(b.slice(0, 4, 100).hi == 25);
}

TEST_CASE("for_member_slices visits every member once, while the slices move") {
  // Three interleaved member lists of the rows [0, n); list 2's rows are made slow, so the
  // slices move from call to call.
  const std::size_t n = 3000;
  std::vector<std::vector<std::size_t>> members(3);
  for (std::size_t i = 0; i < n; ++i)
    members[i < 2000 ? (i % 2) : 2].push_back(i);
  BalancedSlices balance;
  std::size_t wrong = 0;
  for (int call = 0; call < 6; ++call) {
    std::vector<int> visits(n, 0);
    for_member_slices(members, n, balance, [&](std::size_t m, std::size_t first, std::size_t last) {
      for (std::size_t k = first; k < last; ++k) {
        const std::size_t i = members[m][k];
#pragma omp atomic
        ++visits[i];
        if (m == 2) {  // slow rows
          volatile double x = 1.0;
          for (int r = 0; r < 2000; ++r)
            x = std::sqrt(x + 1.0);
        }
      }
    });
    for (const int v : visits)
      wrong += v != 1;
  }
  CHECK(wrong == 0);
}

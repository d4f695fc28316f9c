// RowExtremum against the pass it replaces (extremum() in reductions.hpp, itself exactly
// the serial loop): random values with ties, NaN, signed zeros and values that do not beat the
// initial value, after assign() and after rounds of set().
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "sph/row_extremum.hpp"

using namespace sphimpact::sph;

namespace {

void check_against_pass(bool largest, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  // A few distinct values, so that ties are common; NaN and both zeros among them.
  const double pool[] = {3.0, -1.0, 0.0, -0.0, 2.5, 1e300, -2.0, std::nan(""), 7.0, -1.0};
  std::uniform_int_distribution<std::size_t> pick(0, std::size(pool) - 1), row(0, n - 1);
  std::vector<double> v(n);
  for (auto& x : v)
    x = pool[pick(rng)];
  RowExtremum tree(largest);
  tree.assign(n, [&](std::size_t i) { return v[i]; });
  const auto pass = [&](double init) {
    return largest ? sphimpact::sph::largest(n, init, false, [&](std::size_t i) { return v[i]; })
                   : smallest(n, init, false, [&](std::size_t i) { return v[i]; });
  };
  std::size_t unlike = 0, compared = 0;
  for (int round = 0; round < 50; ++round) {
    for (double init : {1e300, -1e300, 0.0, 2.5}) {
      const Extremum a = tree.best(init), b = pass(init);
      ++compared;
      const bool same_value = a.value == b.value || (std::isnan(a.value) && std::isnan(b.value));
      if (!same_value || a.at != b.at || std::signbit(a.value) != std::signbit(b.value)) ++unlike;
    }
    const std::size_t changes = 1 + row(rng) % 7;
    for (std::size_t c = 0; c < changes; ++c) {
      const std::size_t i = row(rng);
      v[i] = pool[pick(rng)];
      tree.set(i, v[i]);
    }
  }
  CHECK(compared == 200);
  CHECK(unlike == 0);
}

}  // namespace

TEST_CASE("row extremum tree gives what the pass over every row gives", "[reductions]") {
  for (bool largest : {false, true})
    for (std::size_t n : {1, 2, 3, 17, 64, 1000})
      check_against_pass(largest, n, unsigned(n) + (largest ? 100u : 0u));
}

TEST_CASE("row extremum tree of no rows gives the initial value", "[reductions]") {
  RowExtremum tree(false);
  tree.assign(0, [](std::size_t) { return 0.0; });
  const Extremum e = tree.best(5.0);
  CHECK(e.value == 5.0);
  CHECK(e.at == 0);
}

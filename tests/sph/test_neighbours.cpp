// Neighbour lists from the k-d tree against the brute-force O(n^2) oracle, on random and lattice
// clouds in 1, 2 and 3 D, and the staleness rule (no pair closed by more than the skin).
#include <omp.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <random>

#include "sph/neighbours.hpp"

using namespace sphimpact::sph;

namespace {

template <int D>
void check_against_brute_force(const std::vector<double>& x, std::size_t n_query, double radius) {
  const std::size_t n = x.size() / D;
  NeighbourList<D> list;
  list.build(x, n, n_query, radius);
  const auto oracle = brute_force_neighbours<D>(x, n, n_query, radius);
  REQUIRE(list.size() == n_query);
  std::size_t mismatches = 0, total = 0;
  for (std::size_t i = 0; i < n_query; ++i) {
    const auto got = list.of(i);
    total += got.size();
    if (!std::equal(got.begin(), got.end(), oracle[i].begin(), oracle[i].end())) ++mismatches;
  }
  CHECK(mismatches == 0);
  CHECK(total > 0);  // the comparison is not vacuous
}

template <int D>
std::vector<double> random_cloud(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(n * D);
  for (auto& v : x)
    v = u(rng);
  return x;
}

template <int D>
std::vector<double> lattice_cloud(int per_side, double dx) {
  std::vector<double> x;
  const int nz = D >= 3 ? per_side : 1, ny = D >= 2 ? per_side : 1;
  for (int a = 0; a < per_side; ++a)
    for (int b = 0; b < ny; ++b)
      for (int c = 0; c < nz; ++c) {
        const int idx[3] = {a, b, c};
        for (int k = 0; k < D; ++k)
          x.push_back(idx[k] * dx);
      }
  return x;
}

// Tight clusters far apart plus isolated points: the queries are searched in groups of nearby
// ones (neighbours.cpp), so groups here end at the span limit, hold one point, or sit inside a
// cluster where every candidate is a neighbour.
template <int D>
std::vector<double> clustered_cloud(unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> far(-10.0, 10.0), near(-0.05, 0.05);
  std::vector<double> x;
  for (int c = 0; c < 5; ++c) {
    double centre[D];
    for (auto& v : centre)
      v = far(rng);
    for (int k = 0; k < 200; ++k)
      for (int a = 0; a < D; ++a)
        x.push_back(centre[a] + near(rng));
  }
  for (int k = 0; k < 100 * D; ++k)
    x.push_back(far(rng));
  return x;
}

}  // namespace

TEST_CASE("neighbour list equals brute force on random clouds", "[neighbours]") {
  check_against_brute_force<1>(random_cloud<1>(500, 1), 500, 0.02);
  check_against_brute_force<2>(random_cloud<2>(1500, 2), 1500, 0.1);
  check_against_brute_force<3>(random_cloud<3>(2000, 3), 2000, 0.25);
  // Queries over a prefix only (owned particles; the rest are ghosts).
  check_against_brute_force<3>(random_cloud<3>(2000, 4), 700, 0.25);
}

TEST_CASE("neighbour list equals brute force on clustered clouds", "[neighbours]") {
  check_against_brute_force<2>(clustered_cloud<2>(7), 1100, 0.03);
  check_against_brute_force<3>(clustered_cloud<3>(8), 1100, 0.03);
  check_against_brute_force<3>(clustered_cloud<3>(9), 600, 4.0);  // groups span clusters
}

TEST_CASE("neighbour list equals brute force for any slab count", "[neighbours]") {
  // One slab tree per thread (sph/neighbour_slabs.hpp): 1, 3 and 4 slabs.
  const int threads = omp_get_max_threads();
  for (int t : {1, 3, 4}) {
    omp_set_num_threads(t);
    check_against_brute_force<2>(random_cloud<2>(1500, 6), 1500, 0.1);
    check_against_brute_force<3>(lattice_cloud<3>(12, 0.01), 1728, 0.026);
  }
  omp_set_num_threads(threads);
}

TEST_CASE("neighbour list equals brute force on lattice clouds", "[neighbours]") {
  // Radii 2.6 dx, between lattice distances, and 2 dx exactly (ties decided by the same
  // strict < on the same squared distance in both).
  for (double f : {2.6, 2.0}) {
    check_against_brute_force<1>(lattice_cloud<1>(200, 0.01), 200, f * 0.01);
    check_against_brute_force<2>(lattice_cloud<2>(30, 0.01), 900, f * 0.01);
    check_against_brute_force<3>(lattice_cloud<3>(12, 0.01), 1728, f * 0.01);
  }
}

TEST_CASE("neighbour list goes stale when a pair may have closed by the skin", "[neighbours]") {
  auto x = lattice_cloud<2>(10, 1.0);
  NeighbourList<2> list;
  const double interaction = 2.0, skin = 0.4;
  list.build(x, 100, 100, interaction + skin);
  CHECK_FALSE(list.stale(x, 100, interaction));
  x[0] += 0.39;  // one particle moved: no pair closed by more than 0.39
  CHECK_FALSE(list.stale(x, 100, interaction));
  x[0] += 0.02;
  CHECK(list.stale(x, 100, interaction));
  x[0] -= 0.41;
  x[0] += 0.19, x[2 * 99] -= 0.19;  // two particles toward each other: 0.38
  CHECK_FALSE(list.stale(x, 100, interaction));
  x[0] += 0.02, x[2 * 99] -= 0.02;  // 0.42
  CHECK(list.stale(x, 100, interaction));
  x[0] -= 0.21, x[2 * 99] += 0.21;
  for (std::size_t i = 0; i < 100; ++i)
    x[2 * i + 1] += 5.0;  // all translate together: no pair closes
  CHECK_FALSE(list.stale(x, 100, interaction));
  CHECK(list.stale(x, 100, interaction + 0.5));  // support grew beyond the skin
  CHECK(list.stale(x, 99, interaction));         // particle count changed
}

TEST_CASE("neighbour list staleness sees the mirror ghosts' motion", "[neighbours]") {
  auto x = lattice_cloud<2>(10, 1.0);
  NeighbourList<2> list;
  list.set_mirrors({{-1.0, 0.0, 0.0, 1.0}});  // the plane x = 0 (the RZ axis)
  list.build(x, 100, 100, 2.4);
  for (std::size_t i = 0; i < 100; ++i)
    x[2 * i + 1] += 5.0;  // along the plane: the ghosts translate with their sources
  CHECK_FALSE(list.stale(x, 100, 2.0));
  for (std::size_t i = 0; i < 100; ++i)
    x[2 * i] += 0.21;  // away from the plane: each particle and its ghost part by 0.42
  CHECK(list.stale(x, 100, 2.0));
}

TEST_CASE("neighbour list staleness with a mirror not normal to an axis", "[neighbours]") {
  const auto x0 = lattice_cloud<2>(10, 1.0);
  NeighbourList<2> list;
  list.set_mirrors({{0.0, -1.0, -1.0, 0.0}});  // the plane x + y = 0
  list.build(x0, 100, 100, 2.4);
  auto x = x0;
  for (std::size_t i = 0; i < 100; ++i)
    x[2 * i] += 3.0, x[2 * i + 1] -= 3.0;  // along the plane
  CHECK_FALSE(list.stale(x, 100, 2.0));
  x = x0;
  for (std::size_t i = 0; i < 100; ++i)
    x[2 * i] += 0.15, x[2 * i + 1] += 0.15;  // along its normal: ghosts part by 0.42
  CHECK(list.stale(x, 100, 2.0));
}

TEST_CASE("a list not stale holds every pair within the interaction radius", "[neighbours]") {
  // Half the cloud (the "rod") translates by 0.39 of a skin of 0.4, the rest stays.
  auto x = random_cloud<2>(1500, 5);
  NeighbourList<2> list;
  const double interaction = 0.1, skin = 0.04;
  list.build(x, 1500, 1500, interaction + skin);
  for (std::size_t i = 0; i < 750; ++i)
    x[2 * i + 1] -= 0.039;
  REQUIRE_FALSE(list.stale(x, 1500, interaction));
  const auto oracle = brute_force_neighbours<2>(x, 1500, 1500, interaction);
  std::size_t missing = 0, total = 0;
  for (std::size_t i = 0; i < 1500; ++i) {
    const auto got = list.of(i);
    total += oracle[i].size();
    for (std::uint32_t j : oracle[i])
      missing += !std::binary_search(got.begin(), got.end(), j);
  }
  CHECK(missing == 0);
  CHECK(total > 0);
}

namespace {

// After NeighbourList::update, each row's list restricted to the radius must be the brute-force
// list (a kept list may also hold rows that moved away, never miss one).
template <int D>
std::size_t rows_unlike_brute_force(const NeighbourList<D>& list, const std::vector<double>& x,
                                    std::size_t n_query, double radius) {
  const std::size_t n = x.size() / D;
  const auto oracle = brute_force_neighbours<D>(x, n, n_query, radius);
  std::size_t unlike = 0;
  for (std::size_t i = 0; i < n_query; ++i) {
    std::vector<std::uint32_t> within;
    const auto got = list.of(i);
    for (std::uint32_t j : got) {
      double d2 = 0.0;
      for (int a = 0; a < D; ++a)
        d2 += (x[i * D + a] - x[j * D + a]) * (x[i * D + a] - x[j * D + a]);
      if (d2 < radius * radius) within.push_back(j);
    }
    const bool sorted = std::is_sorted(got.begin(), got.end());
    if (!sorted || within != oracle[i]) ++unlike;
  }
  return unlike;
}

// Owned points followed by their mirror ghosts across the plane x_0 = 0 (the RZ axis), for the
// owned points within `reach` of it, in order of their source or (reversed) the opposite order:
// a build renumbers the ghosts.
template <int D>
std::vector<double> with_ghosts(std::vector<double> x, std::size_t n_owned, double reach,
                                bool reversed, std::vector<std::uint32_t>& source) {
  source.clear();
  for (std::size_t i = 0; i < n_owned; ++i)
    if (x[i * D] >= 0.0 && x[i * D] < reach) source.push_back(std::uint32_t(i));
  if (reversed) std::reverse(source.begin(), source.end());
  x.resize(n_owned * D);
  for (std::uint32_t s : source)
    for (int a = 0; a < D; ++a)
      x.push_back(a == 0 ? -x[s * D] : x[s * D + a]);
  return x;
}

// Rounds of updates on a random cloud of n_owned points in x_0 > 0 with its mirror ghosts: each
// round moves a random share of the owned points by up to `jump` (far beyond any skin: update()
// does not rely on one), puts some back where they were two rounds before, and makes the ghosts
// again in another order. A few points sit at rest just behind the mirror (as particles that
// went through a wall): a ghost can come near them while its source stays out of reach.
template <int D>
void check_updates(std::size_t n_owned, double radius, double jump) {
  std::mt19937_64 rng(11 + D);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto owned = random_cloud<D>(n_owned, 7 + D);
  for (std::size_t i = 0; i < n_owned; ++i)
    owned[i * D] += 1.0;                    // x_0 in (0, 2)
  const std::size_t behind = n_owned / 20;  // the first ones, never moved
  for (std::size_t i = 0; i < behind; ++i)
    owned[i * D] = -0.5 * radius * (u(rng) + 1.0);
  std::vector<std::uint32_t> source;
  auto x = with_ghosts<D>(owned, n_owned, radius, false, source);
  NeighbourList<D> list;
  list.build(x, x.size() / D, n_owned, radius);
  REQUIRE(list.searched() == n_owned);
  REQUIRE(!source.empty());
  std::vector<double> two_rounds_ago = owned, one_round_ago = owned;
  for (int round = 0; round < 4; ++round) {
    for (std::size_t i = behind; i < n_owned; ++i) {
      const double roll = 0.5 * (u(rng) + 1.0);
      if (roll < 0.03) {
        for (int a = 0; a < D; ++a)
          owned[i * D + a] = two_rounds_ago[i * D + a];  // back (or staying, if it had not moved)
      } else if (roll < 0.08) {
        for (int a = 0; a < D; ++a)
          owned[i * D + a] += jump * u(rng);
        owned[i * D] = std::abs(owned[i * D]);  // stays on the owned side
      }
    }
    x = with_ghosts<D>(owned, n_owned, radius, round % 2 == 0, source);
    list.update(x, x.size() / D, n_owned, radius, source);
    INFO("round " << round);
    CHECK(rows_unlike_brute_force<D>(list, x, n_owned, radius) == 0);
    CHECK(list.searched() > 0);
    CHECK(list.searched() < n_owned);  // the partial path ran
    two_rounds_ago = one_round_ago;
    one_round_ago = owned;
  }
  // Every row moved: a full build.
  for (auto& v : owned)
    v += 1e-3 * (u(rng) + 1.0);
  x = with_ghosts<D>(owned, n_owned, radius, false, source);
  list.update(x, x.size() / D, n_owned, radius, source);
  CHECK(list.searched() == n_owned);
  CHECK(rows_unlike_brute_force<D>(list, x, n_owned, radius) == 0);
  // Another radius: a full build too.
  list.update(x, x.size() / D, n_owned, 1.1 * radius, source);
  CHECK(list.searched() == n_owned);
  CHECK(rows_unlike_brute_force<D>(list, x, n_owned, 1.1 * radius) == 0);
}

}  // namespace

TEST_CASE("a list update searches only rows that can change and equals brute force",
          "[neighbours]") {
  const int threads = omp_get_max_threads();
  for (int t : {1, 2}) {
    omp_set_num_threads(t);
    check_updates<1>(500, 0.01, 0.05);
    check_updates<2>(1500, 0.08, 0.3);
    check_updates<3>(2000, 0.25, 0.5);
  }
  omp_set_num_threads(threads);
}

TEST_CASE("a list update finds a ghost that moved near a row its source is not near",
          "[neighbours]") {
  // Row 0 rests just behind the mirror x = 0 (a particle through a wall) with no neighbour; row
  // 1 comes from 3 R to 0.6 R of the plane, 1.1 R from row 0, and its ghost to 0.1 R of it.
  const double R = 1.0;
  std::vector<double> x = {-0.5 * R, 0.0, 3.0 * R, 0.0};
  for (int k = 0; k < 40; ++k)  // static rows far off, so that the update is partial
    x.push_back(1.0 + 0.1 * k), x.push_back(10.0 * R);
  const std::size_t n_owned = x.size() / 2;
  NeighbourList<2> list;
  list.build(x, n_owned, n_owned, R);
  REQUIRE(list.count(0) == 0);
  x[2] = 0.6 * R;
  x.push_back(-0.6 * R), x.push_back(0.0);  // the ghost of row 1
  list.update(x, n_owned + 1, n_owned, R, {1});
  CHECK(list.searched() < n_owned);
  CHECK(rows_unlike_brute_force<2>(list, x, n_owned, R) == 0);
  REQUIRE(list.count(0) == 1);
  CHECK(list.of(0)[0] == n_owned);
}

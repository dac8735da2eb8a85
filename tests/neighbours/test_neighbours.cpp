// NeighbourList against brute force: random sets with variable h, clustered sets with empty
// cells, particles on cell faces, one cell, zero and one particle, pairs at exactly the cutoff,
// far-away outliers; a few particles with 2, 3 or 5 times the h of the rest (then the cells are
// smaller than the largest reach); determinism across thread counts; the update() rebuild criterion;
// storing the particles in cell order.
#include <adaptsph/neighbours.hpp>

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace adaptsph;

namespace {

using Point = std::array<double, 3>;

Particles make_particles(int d, const std::vector<Point>& x, const std::vector<double>& h) {
  Particles p(d);
  p.append(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (int a = 0; a < d; ++a) p.field("position").at(i)[a] = x[i][a];
    p.field("h").data[i] = h[i];
  }
  return p;
}

double dist2(const Particles& p, std::size_t i, std::size_t j) {
  const int d = p.dimension();
  const double* x = p.field("position").data.data();
  const double *xi = x + i * d, *xj = x + j * d;
  double r2 = 0.0;
  for (int a = 0; a < d; ++a) {
    double dx = xi[a] - xj[a];
    r2 += dx * dx;
  }
  return r2;
}

/// |x_i - x_j| < support * max(h_i, h_j), on raw arrays (d components per position).
bool is_true_pair(const double* x, const double* h, int d, std::size_t i, std::size_t j, double support) {
  double r2 = 0.0;
  for (int a = 0; a < d; ++a) {
    double dx = x[i * d + a] - x[j * d + a];
    r2 += dx * dx;
  }
  double cutoff = support * std::max(h[i], h[j]);
  return r2 < cutoff * cutoff;
}

bool listed(const NeighbourList& list, std::size_t i, std::size_t j) {
  auto nb = list.of(i);
  return std::binary_search(nb.begin(), nb.end(), static_cast<std::uint32_t>(j));
}

/// Brute-force check of the contract. `at_build` holds the particles as they were at the last
/// build (the bound on listed distances applies to them); `now` are the current particles (every
/// true pair among them must be listed). Returns the number of true (directed) pairs.
std::size_t check(const NeighbourList& list, const Particles& now, const Particles& at_build) {
  const std::size_t n = now.size();
  const double support = list.settings().support;
  EXPECT_EQ(list.particle_count(), n);
  if (list.particle_count() != n) return 0;
  const auto& hb = at_build.field("h").data;
  double h_max = 0.0;
  for (double v : hb) h_max = std::max(h_max, v);
  const double skin = list.settings().skin * support * h_max;
  EXPECT_DOUBLE_EQ(list.skin_length(), skin);
  EXPECT_DOUBLE_EQ(list.search_radius(), support * h_max + skin);
  const double radius = list.search_radius();
  const double* xn = now.field("position").data.data();
  const double* hn = now.field("h").data.data();
  std::size_t listed_total = 0, true_pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    auto nb = list.of(i);
    listed_total += nb.size();
    for (std::size_t k = 0; k < nb.size(); ++k) {
      std::size_t j = nb[k];
      if (j >= n) {
        ADD_FAILURE() << "neighbour " << j << " of " << i << " out of range";
        continue;
      }
      EXPECT_NE(j, i) << "self pair " << i;
      if (k > 0) {
        EXPECT_LT(nb[k - 1], nb[k]) << "neighbours of " << i << " not sorted (or duplicated)";
      }
      EXPECT_TRUE(listed(list, j, i)) << "pair " << i << "-" << j << " listed one way only";
      // upper(i) is the tail of of(i) holding exactly the neighbours j > i.
      const auto up = list.upper(i);
      EXPECT_EQ(j > i, k >= nb.size() - up.size()) << "upper(" << i << ") and neighbour " << j;
      // Within the search radius (and the tighter per-pair bound) at the build.
      double r2 = dist2(at_build, i, j);
      EXPECT_LT(r2, radius * radius) << "pair " << i << "-" << j << " beyond the search radius";
      double reach = support * std::max(hb[i], hb[j]) + skin;
      EXPECT_LT(r2, reach * reach) << "pair " << i << "-" << j;
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i || !is_true_pair(xn, hn, now.dimension(), i, j, support)) continue;
      ++true_pairs;
      EXPECT_TRUE(listed(list, i, j)) << "true pair " << i << "-" << j << " missing, r = " << std::sqrt(dist2(now, i, j));
    }
  }
  EXPECT_EQ(listed_total, list.pair_count());
  return true_pairs;
}

std::size_t check(const NeighbourList& list, const Particles& p) { return check(list, p, p); }

/// Uniform random positions in [0, side)^d, h uniform in [h_lo, h_hi).
Particles random_set(int d, std::size_t n, double side, double h_lo, double h_hi, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, side), uh(h_lo, h_hi);
  std::vector<Point> x(n);
  std::vector<double> h(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < d; ++a) x[i][a] = u(rng);
    h[i] = uh(rng);
  }
  return make_particles(d, x, h);
}

void expect_same(const NeighbourList& a, const NeighbourList& b) {
  ASSERT_EQ(a.particle_count(), b.particle_count());
  ASSERT_EQ(a.pair_count(), b.pair_count());
  for (std::size_t i = 0; i < a.particle_count(); ++i) {
    auto x = a.of(i), y = b.of(i);
    ASSERT_TRUE(std::equal(x.begin(), x.end(), y.begin(), y.end())) << "particle " << i;
  }
}

/// Builds with one thread and with two; the lists must be identical.
void expect_deterministic(const Particles& p, NeighbourList::Settings s = {}) {
  int saved = omp_get_max_threads();
  NeighbourList one(s), two(s);
  omp_set_num_threads(1);
  one.build(p);
  omp_set_num_threads(2);
  two.build(p);
  omp_set_num_threads(saved);
  expect_same(one, two);
}

class RandomSets : public ::testing::TestWithParam<std::tuple<int, unsigned>> {};

}  // namespace

TEST_P(RandomSets, MatchBruteForceWithVariableH) {
  auto [d, seed] = GetParam();
  // ~5000 particles (above kMinParallelLoop, so the query really runs threaded), h varying by
  // a factor 3, some 10-60 neighbours each.
  const std::size_t n = 5000;
  const double side = d == 2 ? 70.0 : 17.0;
  Particles p = random_set(d, n, side, 0.5, 1.5, seed);
  NeighbourList list;
  EXPECT_TRUE(list.update(p));
  std::size_t pairs = check(list, p);
  EXPECT_GT(pairs, 10 * n);
  EXPECT_LE(pairs, list.pair_count());
  expect_deterministic(p);
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomSets,
                         ::testing::Combine(::testing::Values(2, 3), ::testing::Values(1u, 2u, 3u)),
                         [](const auto& info) {
                           return std::to_string(std::get<0>(info.param)) + "D_seed" +
                                  std::to_string(std::get<1>(info.param));
                         });

namespace {

/// A lattice of spacing 1 (about n particles, h = 1.2, optionally jittered by up to `jitter` per
/// axis) in which every `stride`-th particle gets 2, 3 or 5 times that h in turn, as merged
/// particles do; the first three large ones sit side by side so that large pairs occur too.
Particles lattice_with_large(int d, std::size_t n, double jitter, std::size_t stride, unsigned seed) {
  const int side = static_cast<int>(std::lround(std::pow(static_cast<double>(n), 1.0 / d)));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<Point> x;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < (d == 3 ? side : 1); ++k) {
        Point q{1.0 * i, 1.0 * j, d == 3 ? 1.0 * k : 0.0};
        for (int a = 0; a < d; ++a) q[a] += u(rng);
        x.push_back(q);
      }
  std::vector<double> h(x.size(), 1.2);
  const double factor[] = {2.0, 3.0, 5.0};
  for (std::size_t i = 0; i < 3; ++i) h[x.size() / 2 + i] = 1.2 * factor[i];
  for (std::size_t i = 0, c = 0; i < x.size(); i += stride, ++c) h[i] = 1.2 * factor[c % 3];
  return make_particles(d, x, h);
}

}  // namespace

TEST(NeighbourList, FewLargeParticlesOnALattice) {
  // Cells follow the reach of the small particles; the large ones scan several cells each way
  // and must give themselves to every small particle they reach.
  for (int d : {2, 3}) {
    Particles p = lattice_with_large(d, d == 2 ? 4900 : 4913, 0.0, 97, 1);
    NeighbourList list;
    list.build(p);
    EXPECT_LT(list.cell_size(), 0.5 * list.search_radius()) << d << "D";
    EXPECT_GT(check(list, p), 0u) << d << "D";
    expect_deterministic(p);
    // A small particle 6 away from a 5x one: beyond its own reach (support h + skin = 2.4 + 1.2),
    // within the large one's (12 + 1.2), so only the large one's scan finds the pair.
    const auto& h = p.field("h").data;
    const std::size_t big = p.size() / 2 + 2;
    ASSERT_DOUBLE_EQ(h[big], 6.0);
    std::size_t small = p.size();
    for (std::size_t j = 0; j < p.size() && small == p.size(); ++j)
      if (h[j] == 1.2 && std::abs(std::sqrt(dist2(p, big, j)) - 6.0) < 0.5) small = j;
    ASSERT_LT(small, p.size());
    EXPECT_TRUE(listed(list, small, big));
    EXPECT_TRUE(listed(list, big, small));
  }
}

TEST(NeighbourList, FewLargeParticlesAtRandom) {
  // Jittered lattices and uniformly random positions, large particles 2x, 3x, 5x.
  for (int d : {2, 3}) {
    for (unsigned seed : {2u, 3u}) {
      Particles jittered = lattice_with_large(d, d == 2 ? 4900 : 4913, 0.45, 61 + seed, seed);
      NeighbourList list;
      list.build(jittered);
      EXPECT_LT(list.cell_size(), list.search_radius());
      EXPECT_GT(check(list, jittered), 0u);
      expect_deterministic(jittered);

      Particles random = random_set(d, 5000, d == 2 ? 70.0 : 17.0, 1.0, 1.2, seed);
      auto& h = random.field("h").data;
      for (std::size_t i = 0; i < h.size(); i += 50) h[i] *= i % 150 == 0 ? 5.0 : i % 100 == 0 ? 3.0 : 2.0;
      list.build(random);
      EXPECT_LT(list.cell_size(), list.search_radius());
      EXPECT_GT(check(list, random), 0u);
      expect_deterministic(random);
    }
  }
}

TEST(NeighbourList, WideSkinAndSupportStillExact) {
  // Other settings: support 3, a skin of half the radius.
  Particles p = random_set(3, 2000, 12.0, 0.3, 1.0, 7);
  NeighbourList list({3.0, 0.5});
  list.build(p);
  check(list, p);
}

TEST(NeighbourList, ClusteredParticlesWithEmptyCellsBetween) {
  // Clusters 1000 h apart: the bounding box holds far more cells than particles (the sparse
  // layout), almost all of them empty.
  for (int d : {2, 3}) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0.0, 1.5);
    std::vector<Point> x;
    std::vector<double> h;
    const std::vector<Point> centres = {{0, 0, 0}, {1000, 0, 0}, {0, 1000, 1000}, {-1000, 500, -2000}, {3000, 3000, 3000}};
    for (const Point& c : centres)
      for (int k = 0; k < 900; ++k) {  // 4500 in all: threaded
        Point q{};
        for (int a = 0; a < d; ++a) q[a] = c[a] + g(rng);
        x.push_back(q);
        h.push_back(0.4 + 0.4 * (k % 3));
      }
    Particles p = make_particles(d, x, h);
    NeighbourList list;
    list.build(p);
    EXPECT_GT(check(list, p), 0u) << d << "D";
    expect_deterministic(p);
  }
}

TEST(NeighbourList, ParticlesExactlyOnCellFaces) {
  // support 2, h 0.5, skin 0.5: skin length 0.5, cell size 1.5, all exact in binary. Lattice
  // points at multiples of 1.5 lie exactly on cell faces; satellites at +-0.375 along each axis
  // sit on both sides of those faces, so true pairs cross them.
  for (int d : {2, 3}) {
    NeighbourList::Settings s{2.0, 0.5};
    const double a = 1.5;
    std::vector<Point> x;
    const int m = d == 2 ? 12 : 6;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < (d == 3 ? m : 1); ++k) {
          Point c{a * i, a * j, a * k};
          x.push_back(c);
          for (int axis = 0; axis < d; ++axis)
            for (double off : {-0.375, 0.375}) {
              Point q = c;
              q[axis] += off;
              x.push_back(q);
            }
        }
    std::vector<double> h(x.size(), 0.5);
    Particles p = make_particles(d, x, h);
    NeighbourList list(s);
    list.build(p);
    EXPECT_DOUBLE_EQ(list.search_radius(), a);
    EXPECT_GT(check(list, p), 0u);
    // Neighbouring lattice points are exactly one cell (the search radius) apart: not listed.
    EXPECT_FALSE(listed(list, 0, 2 * d + 1));
  }
}

TEST(NeighbourList, LatticeAtExactlyTheCutoffWithoutSkin) {
  // No skin: cell size = cutoff = lattice spacing = 1. Axis neighbours are exactly at the cutoff
  // (not neighbours, the definition is strict), so the list equals brute force exactly.
  for (int d : {2, 3}) {
    std::vector<Point> x;
    const int m = d == 2 ? 20 : 8;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j)
        for (int k = 0; k < (d == 3 ? m : 1); ++k) {
          x.push_back({1.0 * i, 1.0 * j, 1.0 * k});
          x.push_back({i + 0.25, j + 0.25, d == 3 ? k + 0.25 : 0.0});
        }
    Particles p = make_particles(d, x, std::vector<double>(x.size(), 0.5));
    NeighbourList list({2.0, 0.0});
    list.build(p);
    EXPECT_EQ(check(list, p), list.pair_count()) << "with no skin, only true pairs are listed";
    EXPECT_GT(list.pair_count(), 0u);
  }
}

TEST(NeighbourList, AllParticlesInOneCell) {
  for (int d : {2, 3}) {
    Particles p = random_set(d, 300, 0.1, 0.9, 1.0, 5);
    NeighbourList list;
    list.build(p);
    EXPECT_EQ(check(list, p), 300u * 299u);
    EXPECT_EQ(list.pair_count(), 300u * 299u);
  }
}

TEST(NeighbourList, ZeroAndOneParticle) {
  for (int d : {2, 3}) {
    Particles none(d);
    NeighbourList empty;
    EXPECT_TRUE(empty.update(none));
    EXPECT_EQ(empty.particle_count(), 0u);
    EXPECT_EQ(empty.pair_count(), 0u);
    EXPECT_FALSE(empty.update(none));

    Particles one = make_particles(d, {{1.0, 2.0, 3.0}}, {0.7});
    NeighbourList single;
    EXPECT_TRUE(single.update(one));
    ASSERT_EQ(single.particle_count(), 1u);
    EXPECT_TRUE(single.of(0).empty());
    EXPECT_FALSE(single.update(one));
  }
}

TEST(NeighbourList, PairExactlyAtTheCutoffIsNotATruePair) {
  for (int d : {2, 3}) {
    // h 0.5 and 0.25: cutoff support * max h = 1, distance exactly 1 (along a diagonal in 3D:
    // (0.6, 0.8, 0) has length exactly 1 only approximately, so use an axis).
    Particles p = make_particles(d, {{0, 0, 0}, {1, 0, 0}}, {0.5, 0.25});
    NeighbourList exact({2.0, 0.0});
    exact.build(p);
    EXPECT_TRUE(exact.of(0).empty());
    EXPECT_TRUE(exact.of(1).empty());
    // With the default skin the pair is a candidate, in both directions.
    NeighbourList skinned;
    skinned.build(p);
    EXPECT_EQ(skinned.of(0).size(), 1u);
    EXPECT_EQ(skinned.of(1).size(), 1u);
    check(skinned, p);
    // Just inside the cutoff it is a true pair, listed both ways, even without a skin.
    p.field("position").at(1)[0] = std::nextafter(1.0, 0.0);
    exact.build(p);
    ASSERT_EQ(exact.of(0).size(), 1u);
    ASSERT_EQ(exact.of(1).size(), 1u);
    EXPECT_EQ(exact.of(0)[0], 1u);
    EXPECT_EQ(exact.of(1)[0], 0u);
    check(exact, p);
  }
}

TEST(NeighbourList, FarAwayOutliersCostNoMemory) {
  // A body of small particles plus outliers at +-1e6 m (along one axis, and along all of them:
  // ~1e18 cells in the box in 3D), and at +-1e308 (the extent of the box overflows to infinity,
  // and so would any count of its cells). A dense grid would exhaust memory in every case.
  for (int d : {2, 3}) {
    for (double far : {1e6, -1e6, 1e308}) {
      for (bool diagonal : {false, true}) {
        Particles p = random_set(d, 3000, d == 2 ? 30.0 : 8.0, 0.3, 0.6, 13);
        std::size_t first = p.append(3);
        auto* x = p.field("position").at(first);
        for (int a = 0; a < d; ++a) x[a] = (a == 0 || diagonal) ? far : 0.0;
        x = p.field("position").at(first + 1);  // a second outlier right next to the first
        for (int a = 0; a < d; ++a) x[a] = (a == 0 || diagonal) ? far : 0.0;
        x[d - 1] += 0.1;  // (absorbed by rounding at 1e308: then the two coincide)
        x = p.field("position").at(first + 2);  // and one at the opposite extreme
        for (int a = 0; a < d; ++a) x[a] = -far;
        for (std::size_t i = first; i < first + 3; ++i) p.field("h").data[i] = 0.5;
        NeighbourList list;
        list.build(p);
        check(list, p);
        EXPECT_TRUE(listed(list, first, first + 1));
        EXPECT_TRUE(list.of(first + 2).empty());
      }
    }
  }
}

TEST(NeighbourList, NonFinitePositionNamesTheParticle) {
  Particles p = random_set(3, 20, 2.0, 0.5, 0.6, 3);
  std::vector<char> drop(20, 0);
  drop[0] = drop[3] = 1;
  p.remove(drop);  // ids no longer equal indices
  const std::size_t bad = 10;
  const std::int64_t id = p.id[bad];
  ASSERT_NE(static_cast<std::size_t>(id), bad);
  for (double value : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    p.field("position").at(bad)[1] = value;
    NeighbourList list;
    try {
      list.build(p);
      ADD_FAILURE() << "no exception for " << value;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("particle id " + std::to_string(id)), std::string::npos) << e.what();
    }
  }
  // update() notices too, although the particle set is unchanged.
  p.field("position").at(bad)[1] = 0.5;
  NeighbourList list;
  list.build(p);
  p.field("position").at(bad)[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(list.update(p), std::runtime_error);
  // A bad smoothing length too.
  p.field("position").at(bad)[1] = 0.5;
  p.field("h").data[bad] = -1.0;
  EXPECT_THROW(list.build(p), std::runtime_error);
}

TEST(NeighbourList, ZeroSmoothingLengthHasNoPairs) {
  Particles p = make_particles(2, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}, {0.0, 0.0, 0.0});
  NeighbourList list;
  list.build(p);
  EXPECT_EQ(list.pair_count(), 0u);
  check(list, p);
}

TEST(NeighbourList, RejectsBadSettings) {
  Particles p = make_particles(2, {{0, 0, 0}}, {1.0});
  NeighbourList no_support({0.0, 0.1}), negative_skin({2.0, -0.1});
  EXPECT_THROW(no_support.build(p), std::invalid_argument);
  EXPECT_THROW(negative_skin.build(p), std::invalid_argument);
}

// --- update() ---

TEST(NeighbourListUpdate, KeepsTheListWhenNothingMoved) {
  Particles p = random_set(2, 1000, 25.0, 0.5, 1.0, 21);
  NeighbourList list;
  EXPECT_TRUE(list.update(p));
  EXPECT_EQ(list.builds(), 1u);
  EXPECT_FALSE(list.update(p));
  EXPECT_FALSE(list.update(p));
  EXPECT_EQ(list.builds(), 1u);
}

// build_seconds() is what adaptsph-bench reports as the builds' share of a step: it grows with each
// build and only then.
TEST(NeighbourListUpdate, BuildSecondsCountBuildsOnly) {
  Particles p = random_set(3, 20000, 25.0, 0.5, 1.0, 22);
  NeighbourList list;
  EXPECT_EQ(list.build_seconds(), 0.0);
  list.update(p);
  const double one = list.build_seconds();
  EXPECT_GT(one, 0.0);
  EXPECT_FALSE(list.update(p));
  EXPECT_EQ(list.build_seconds(), one);
  list.build(p);
  EXPECT_GT(list.build_seconds(), one);
  EXPECT_EQ(list.builds(), 2u);
}

TEST(NeighbourListUpdate, RebuildsAfterAMoveBeyondHalfTheSkin) {
  Particles p = random_set(3, 1000, 9.0, 0.5, 1.0, 22);
  NeighbourList list;
  list.update(p);
  const double half = 0.5 * list.skin_length();
  p.field("position").at(17)[0] += 0.9 * half;
  EXPECT_FALSE(list.update(p));
  // Moves accumulate from the build: another 0.2 of half the skin passes it.
  p.field("position").at(17)[0] += 0.2 * half;
  EXPECT_TRUE(list.update(p));
  EXPECT_EQ(list.builds(), 2u);
  check(list, p);
  // A single particle jumping far.
  p.field("position").at(3)[2] += 1.01 * half;
  EXPECT_TRUE(list.update(p));
}

TEST(NeighbourListUpdate, RebuildsWhenSmoothingLengthsGrow) {
  Particles p = random_set(2, 500, 15.0, 0.5, 1.0, 23);
  NeighbourList list;
  list.update(p);
  const double support = list.settings().support, half = 0.5 * list.skin_length();
  auto& h = p.field("h").data;
  h[5] -= 0.3;  // shrinking never matters
  EXPECT_FALSE(list.update(p));
  h[6] += 1.01 * half / support;
  EXPECT_TRUE(list.update(p));
}

TEST(NeighbourListUpdate, RebuildsAfterAppendOrRemove) {
  Particles p = random_set(2, 400, 12.0, 0.5, 1.0, 24);
  NeighbourList list;
  list.update(p);
  p.append(1);
  EXPECT_TRUE(list.update(p));
  EXPECT_EQ(list.particle_count(), 401u);
  EXPECT_FALSE(list.update(p));
  std::vector<char> drop(p.size(), 0);
  drop[100] = 1;
  p.remove(drop);
  EXPECT_TRUE(list.update(p));
  EXPECT_EQ(list.particle_count(), 400u);
  check(list, p);
  // Same count, different particles (one removed, one appended): still a rebuild.
  drop.assign(p.size(), 0);
  drop[0] = 1;
  p.remove(drop);
  p.append(1);
  EXPECT_EQ(p.size(), 400u);
  EXPECT_TRUE(list.update(p));
  check(list, p);
  // The first build, then patches: the appended particles have h = 0, below the largest.
  EXPECT_EQ(list.builds(), 1u);
  EXPECT_EQ(list.patches(), 3u);
  // The same particles reordered, none new: a build (a patch would sort every row anew).
  std::vector<std::uint32_t> reversed(p.size());
  for (std::size_t k = 0; k < reversed.size(); ++k) reversed[k] = static_cast<std::uint32_t>(reversed.size() - 1 - k);
  p.permute(reversed);
  EXPECT_TRUE(list.update(p));
  check(list, p);
  EXPECT_EQ(list.builds(), 2u);
  EXPECT_EQ(list.patches(), 3u);
  NeighbourList built({2.0, 0.1, false});
  built.update(p);
  p.append(1);
  EXPECT_TRUE(built.update(p));
  EXPECT_EQ(built.builds(), 2u) << "patch = false: every change rebuilds";
  EXPECT_EQ(built.patches(), 0u);
}

TEST(NeighbourListUpdate, SmallMovesKeepEveryTruePair) {
  // Every particle moves (and grows its h) by a random amount whose combined drift stays below
  // half the skin; the kept list must still hold every true pair among the new positions.
  for (int d : {2, 3}) {
    Particles p = random_set(d, 3000, d == 2 ? 45.0 : 12.0, 0.5, 1.0, 25 + d);
    const Particles at_build = p;
    NeighbourList list;
    list.update(p);
    const double support = list.settings().support, half = 0.5 * list.skin_length();
    std::mt19937_64 rng(99);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int step = 0; step < 3; ++step) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        // Drift budget 0.99 * half, split between displacement and growth of h.
        double share = u(rng), move = 0.99 * half * share, grow = 0.99 * half * (1.0 - share) / support;
        std::array<double, 3> dir{};
        double norm = 0.0;
        for (int a = 0; a < d; ++a) norm += (dir[a] = g(rng)) * dir[a];
        norm = std::sqrt(norm);
        for (int a = 0; a < d; ++a)
          p.field("position").at(i)[a] = at_build.field("position").at(i)[a] + move * dir[a] / norm;
        p.field("h").data[i] = at_build.field("h").data[i] + grow;
      }
      EXPECT_FALSE(list.update(p));
      check(list, p, at_build);
    }
    EXPECT_EQ(list.builds(), 1u);
  }
}

// --- patches (update() after the particle set changed) ---

namespace {

/// Every true pair among the particles listed both ways, rows sorted without duplicates or self
/// pairs, upper() the tail of j > i, pair_count() the total: what a patched list must hold (its
/// listed distances are bounded at each particle's own reference, which the test does not know).
void check_complete(const NeighbourList& list, const Particles& p) {
  const std::size_t n = p.size();
  ASSERT_EQ(list.particle_count(), n);
  const double* x = p.field("position").data.data();
  const double* h = p.field("h").data.data();
  std::size_t total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto nb = list.of(i), up = list.upper(i);
    total += nb.size();
    for (std::size_t k = 0; k < nb.size(); ++k) {
      ASSERT_LT(nb[k], n);
      ASSERT_NE(nb[k], i);
      if (k > 0) {
        ASSERT_LT(nb[k - 1], nb[k]) << "row " << i << " not sorted";
      }
      ASSERT_EQ(nb[k] > i, k >= nb.size() - up.size()) << "upper(" << i << ")";
      ASSERT_TRUE(listed(list, nb[k], i)) << "pair " << i << "-" << nb[k] << " listed one way only";
    }
    for (std::size_t j = 0; j < n; ++j) {
      if (j != i && is_true_pair(x, h, p.dimension(), i, j, list.settings().support)) {
        ASSERT_TRUE(listed(list, i, j)) << "true pair " << i << "-" << j << " missing, r = " << std::sqrt(dist2(p, i, j));
      }
    }
  }
  EXPECT_EQ(total, list.pair_count());
}

/// Moves every particle by `step` in a random direction.
void shake(Particles& p, double step, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const int d = p.dimension();
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::array<double, 3> dir{};
    double norm = 0.0;
    for (int a = 0; a < d; ++a) norm += (dir[a] = g(rng)) * dir[a];
    norm = std::sqrt(norm);
    for (int a = 0; a < d; ++a) p.field("position").at(i)[a] += step * dir[a] / norm;
  }
}

}  // namespace

// As refinement and coarsening change a set: particles drift, some are replaced by children of
// smaller h near them, others by new particles, and the set is reordered. The patched list holds
// every true pair then and after further moves, until the drift criterion rebuilds it.
TEST(NeighbourListPatch, SplitsMergesAndMovesKeepEveryTruePair) {
  for (int d : {2, 3}) {
    std::mt19937_64 rng(40 + d);
    Particles p = random_set(d, 3000, d == 2 ? 45.0 : 12.0, 0.5, 1.0, 30 + d);
    NeighbourList list;
    list.update(p);
    const double half = 0.5 * list.skin_length();
    shake(p, 0.4 * half, rng);
    EXPECT_FALSE(list.update(p));
    // 40 parents split into 2^d children each (h 0.85 of the parent's, offsets of h / 4), 30
    // other particles replaced by 10 new ones anywhere.
    std::uniform_int_distribution<std::size_t> pick(0, p.size() - 1);
    std::uniform_real_distribution<double> u(0.0, d == 2 ? 45.0 : 12.0), uh(0.5, 0.95);
    std::vector<char> drop(p.size(), 0);
    std::vector<std::size_t> parents;
    while (parents.size() < 40) {
      const std::size_t i = pick(rng);
      if (!drop[i]) parents.push_back(i), drop[i] = 1;
    }
    for (int k = 0; k < 30;) {
      const std::size_t i = pick(rng);
      if (!drop[i]) drop[i] = 1, ++k;
    }
    const int children = d == 2 ? 4 : 8;
    const std::size_t first = p.append(parents.size() * children + 10);
    for (std::size_t q = 0; q < parents.size(); ++q)
      for (int c = 0; c < children; ++c) {
        const std::size_t i = first + q * children + c;
        const double hp = p.field("h").data[parents[q]];
        for (int a = 0; a < d; ++a)
          p.field("position").at(i)[a] = p.field("position").at(parents[q])[a] + ((c >> a) & 1 ? 0.25 : -0.25) * hp;
        p.field("h").data[i] = 0.85 * hp;
      }
    for (std::size_t i = first + parents.size() * children; i < p.size(); ++i) {
      for (int a = 0; a < d; ++a) p.field("position").at(i)[a] = u(rng);
      p.field("h").data[i] = uh(rng);
    }
    drop.resize(p.size(), 0);
    p.remove(drop);
    std::vector<std::uint32_t> order(p.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
    std::shuffle(order.begin(), order.end(), rng);
    p.permute(order);

    ASSERT_TRUE(list.update(p));
    EXPECT_EQ(list.builds(), 1u) << d << "D";
    ASSERT_EQ(list.patches(), 1u) << d << "D: not patched";
    check_complete(list, p);
    int kept = 0;
    for (int step = 0; step < 8 && !list.update(p); ++step, ++kept) {
      check_complete(list, p);
      shake(p, 0.1 * half, rng);
    }
    EXPECT_GE(kept, 2) << d << "D: the patched list was rebuilt at once";
  }
}

// The case the widened search is for: particle k drifted 0.45 of the skin away from the new
// particle m before the patch, and comes back by 0.9 of it after (0.45 past its place at the
// build), while m moves 0.45 of the skin towards it. Neither passes half the skin from its own
// reference, so the list is kept; yet they close by 1.35 skins, from a distance the patch would not
// have listed without the drift (support h + 1.225 skins).
TEST(NeighbourListPatch, ANewPairIsListedWhenTheOtherHadAlreadyDrifted) {
  Particles p = make_particles(2, {{0.0, 0.0, 0.0}}, {1.0});
  // A cluster far from both (h = 1, spacing 1): the patch's conditions hold (few new particles,
  // and their scans visit fewer particles than the list holds pairs).
  const std::size_t filler = p.append(40);
  for (std::size_t f = 0; f < 40; ++f) {
    p.field("position").at(filler + f)[0] = static_cast<double>(f % 8);
    p.field("position").at(filler + f)[1] = 10.0 + static_cast<double>(f / 8);
    p.field("h").data[filler + f] = 1.0;
  }
  NeighbourList list;  // support 2, skin 0.1 of it: s = 0.2
  list.update(p);
  const double s = list.skin_length(), reach = 2.0 + s;
  p.field("position").at(0)[0] = 0.45 * s;  // k drifts away from where m will be
  EXPECT_FALSE(list.update(p));
  const std::size_t m = p.append(1);
  p.field("position").at(m)[0] = 0.45 * s - (reach + 0.225 * s);
  p.field("h").data[m] = 1.0;
  ASSERT_TRUE(list.update(p));
  ASSERT_EQ(list.patches(), 1u);
  p.field("position").at(0)[0] = -0.45 * s;
  p.field("position").at(m)[0] += 0.45 * s;
  EXPECT_FALSE(list.update(p));
  ASSERT_LT(std::sqrt(dist2(p, 0, m)), 2.0) << "the test's own geometry: a true pair now";
  EXPECT_TRUE(listed(list, 0, m) && listed(list, m, 0)) << "the pair closed by 1.35 skins is missing";
  check_complete(list, p);
}

// A new particle larger than every particle before changes the skin and search radius: rebuilt.
TEST(NeighbourListPatch, ALargerParticleRebuilds) {
  Particles p = random_set(2, 800, 20.0, 0.5, 1.0, 51);
  NeighbourList list;
  list.update(p);
  const std::size_t i = p.append(1);
  p.field("position").at(i)[0] = 10.0;
  p.field("h").data[i] = 1.5;
  ASSERT_TRUE(list.update(p));
  EXPECT_EQ(list.builds(), 2u);
  EXPECT_EQ(list.patches(), 0u);
  check(list, p);
}

// Stored in cell order, the particles are a permutation of themselves (every field and id moved
// together), the list is still exact, a second call moves nothing, and a build then finds every
// row in index order.
TEST(CellOrder, PermutesEverythingTogetherAndKeepsTheListExact) {
  for (int d : {2, 3}) {
    Particles p = random_set(d, 6000, d == 2 ? 70.0 : 17.0, 0.5, 1.5, 7);
    Particles before = p;
    NeighbourList list;
    const std::vector<std::uint32_t> order = list.cell_order(p);
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t k = 0; k < sorted.size(); ++k) ASSERT_EQ(sorted[k], k) << d << "D: not a permutation";
    ASSERT_TRUE(store_in_cell_order(p, list));
    for (std::size_t k = 0; k < p.size(); ++k) {
      ASSERT_EQ(p.id[k], before.id[order[k]]);
      for (int a = 0; a < d; ++a) ASSERT_EQ(p.field("position").at(k)[a], before.field("position").at(order[k])[a]);
      ASSERT_EQ(p.field("h").data[k], before.field("h").data[order[k]]);
    }
    EXPECT_FALSE(store_in_cell_order(p, list)) << d << "D: a second call reordered";
    list.build(p);
    check(list, p);
    expect_deterministic(p);
  }
}

TEST(CellOrder, PermuteRefusesTheWrongLength) {
  Particles p = random_set(2, 10, 5.0, 1.0, 1.0, 1);
  EXPECT_THROW(p.permute(std::vector<std::uint32_t>(9, 0)), std::logic_error);
}

// Neighbour search against brute force on random, clustered and sparse point sets.
#include "common/physics/neighbours.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

using namespace sph;

namespace {

struct Pts {
  std::vector<double> x, y, z;
};

std::set<std::pair<std::uint32_t, std::uint32_t>> brute(const Pts& p, double cut,
                                                        const PeriodicBox& box) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  std::uint32_t n = p.x.size();
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = 0; j < n; ++j) {
      if (i == j) continue;
      double d[3] = {p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      for (int a = 0; a < 3; ++a)
        if (box.on[a]) d[a] -= box.length(a) * std::nearbyint(d[a] / box.length(a));
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < cut * cut) s.insert({i, j});
    }
  return s;
}

void check(const Pts& p, double cut, const PeriodicBox& box = {}, NeighbourGrid* grid = nullptr) {
  NeighbourGrid own;
  NeighbourGrid& g = grid ? *grid : own;
  g.build(p.x.data(), p.y.data(), p.z.data(), p.x.size(), cut, box);
  std::set<std::pair<std::uint32_t, std::uint32_t>> got;
  for (std::uint32_t i = 0; i < p.x.size(); ++i)
    for (std::uint32_t k = 0; k < g.count(i); ++k) {
      bool fresh = got.insert({i, g.list(i)[k]}).second;
      EXPECT_TRUE(fresh) << "duplicate neighbour";
    }
  EXPECT_EQ(got, brute(p, cut, box));
}

} // namespace

TEST(Neighbours, RandomUniform) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  Pts p;
  for (int i = 0; i < 1500; ++i) {
    p.x.push_back(u(rng));
    p.y.push_back(u(rng));
    p.z.push_back(u(rng));
  }
  check(p, 0.08);
}

TEST(Neighbours, ClusteredAndSparse) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0, 1);
  Pts p;
  for (int c = 0; c < 5; ++c) { // tight clusters far apart (a debris cloud)
    double cx = 0.1 * c * c, cy = -0.3 * c, cz = 0.5 * c;
    for (int i = 0; i < 200; ++i) {
      p.x.push_back(cx + 1e-3 * g(rng));
      p.y.push_back(cy + 1e-3 * g(rng));
      p.z.push_back(cz + 1e-3 * g(rng));
    }
  }
  for (int i = 0; i < 50; ++i) { // lonely fragments over half a metre
    p.x.push_back(0.5 * g(rng));
    p.y.push_back(0.5 * g(rng));
    p.z.push_back(0.5 * g(rng));
  }
  check(p, 1.5e-3);
  NeighbourGrid grid;
  grid.build(p.x.data(), p.y.data(), p.z.data(), p.x.size(), 1.5e-3, {});
  // Sparse storage: far fewer cells than particles, never a dense box of (1 m / 1.5 mm)^3.
  EXPECT_LT(grid.occupied_cells(), p.x.size());
  EXPECT_LT(grid.memory_bytes(), 10'000'000u);
}

// The lists are written into blocks that the next build reuses. With blocks of 64 entries most
// candidate sets (some 30 to 150 here) need a block of their own, and a block reused by a denser
// build is too small for its lists: the lists stay right, and rebuilding the same points needs
// no more memory, fewer points less.
TEST(Neighbours, ListsInSmallBlocksRebuiltInPlace) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  Pts sparse, dense;
  for (int i = 0; i < 1500; ++i) {
    sparse.x.push_back(u(rng)), sparse.y.push_back(u(rng)), sparse.z.push_back(u(rng));
    dense.x.push_back(0.5 * u(rng)), dense.y.push_back(0.5 * u(rng)), dense.z.push_back(u(rng));
  }
  NeighbourGrid g(64);
  check(sparse, 0.08, {}, &g);
  check(dense, 0.08, {}, &g);
  const std::uint64_t bytes = g.memory_bytes();
  // On one thread (with more, which thread lists which cells varies between builds, and so how
  // the blocks are shared out) the same points need the same blocks again.
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  check(dense, 0.08, {}, &g);
  const std::uint64_t one = g.memory_bytes();
  check(dense, 0.08, {}, &g);
  EXPECT_EQ(g.memory_bytes(), one);
  omp_set_num_threads(threads);
  Pts few = dense;
  few.x.resize(300), few.y.resize(300), few.z.resize(300);
  check(few, 0.08, {}, &g);
  EXPECT_LT(g.memory_bytes(), bytes / 4);
}

TEST(Neighbours, PeriodicWraps) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  Pts p;
  for (int i = 0; i < 800; ++i) {
    p.x.push_back(u(rng));
    p.y.push_back(u(rng));
    p.z.push_back(2 * u(rng));
  }
  PeriodicBox box;
  box.on = {true, true, false};
  box.lo = {0, 0, 0};
  box.hi = {1, 1, 0};
  check(p, 0.12, box);
}

TEST(Neighbours, CellOrderIsTotalAndDeterministic) {
  Pts p;
  std::vector<std::uint64_t> ids;
  for (int i = 0; i < 100; ++i) {
    p.x.push_back((i * 37) % 10 * 0.1);
    p.y.push_back((i * 11) % 7 * 0.1);
    p.z.push_back(0.0);
    ids.push_back(1000 - i);
  }
  auto a = NeighbourGrid::cell_order(p.x.data(), p.y.data(), p.z.data(), ids.data(), 100, 0.25, {});
  auto b = NeighbourGrid::cell_order(p.x.data(), p.y.data(), p.z.data(), ids.data(), 100, 0.25, {});
  EXPECT_EQ(a, b);
  std::vector<std::uint64_t> s = a;
  std::sort(s.begin(), s.end());
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(s[i], std::uint64_t(i));
}

TEST(Neighbours, PerParticleRadiiListPairsWithinTheSumOfTheirRadii) {
  // A fine block (radius 1), a coarse block beside it (radius 3) and a few scattered coarse
  // points: j is listed for i exactly when |x_i - x_j| < r_i + r_j (brute force), with mixed
  // and with equal radii.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0, 1);
  Pts p;
  std::vector<double> r;
  auto add = [&](double x0, double w, int n, double rad) {
    for (int i = 0; i < n; ++i) {
      p.x.push_back(x0 + w * u(rng));
      p.y.push_back(w * u(rng));
      p.z.push_back(w * u(rng));
      r.push_back(rad);
    }
  };
  add(0.0, 10.0, 1500, 1.0);
  add(10.0, 20.0, 600, 3.0);
  add(-30.0, 80.0, 40, 3.0);
  auto brute_r = [&] {
    std::set<std::pair<std::uint32_t, std::uint32_t>> s;
    for (std::uint32_t i = 0; i < p.x.size(); ++i)
      for (std::uint32_t j = 0; j < p.x.size(); ++j) {
        const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
        const double c = r[i] + r[j];
        if (i != j && dx * dx + dy * dy + dz * dz < c * c) s.insert({i, j});
      }
    return s;
  };
  auto lists = [&](double cutoff) {
    NeighbourGrid g;
    g.build(p.x.data(), p.y.data(), p.z.data(), p.x.size(), cutoff, {}, nullptr, nullptr, nullptr,
            ~std::uint64_t(0), r.data());
    std::set<std::pair<std::uint32_t, std::uint32_t>> got;
    for (std::uint32_t i = 0; i < p.x.size(); ++i)
      for (std::uint32_t k = 0; k < g.count(i); ++k)
        EXPECT_TRUE(got.insert({i, g.list(i)[k]}).second) << "duplicate neighbour";
    return got;
  };
  const auto want = brute_r();
  ASSERT_GT(want.size(), 10000u);
  EXPECT_EQ(lists(6.0), want);
  std::fill(r.begin(), r.end(), 1.5);
  EXPECT_EQ(lists(3.0), brute_r());
}

TEST(Neighbours, ListsAreInCellKeyOrderThenIdOrder) {
  // The documented order of a list (the solver's sums depend on it): by the neighbour's cell,
  // the cells in key order for the chosen axis order (slowest first), then by id. Uniform random
  // points in a box with per-particle radii, some particles without lists (ghosts), three axis
  // orders and a fixed cell origin; the expected order by brute force.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Pts p;
  std::vector<double> r;
  std::vector<std::uint64_t> ids;
  const int n = 2500;
  for (int i = 0; i < n; ++i) {
    p.x.push_back(12.0 * u(rng));
    p.y.push_back(3.0 * u(rng));
    p.z.push_back(7.0 * u(rng));
    r.push_back(0.3 + 0.45 * u(rng));
    ids.push_back(std::uint64_t(n - i) * 7919 % 100003);
  }
  const double cutoff = 1.5, origin[3] = {-0.2, -0.1, -0.3};
  const std::uint64_t n_lists = 2000;
  for (const CellAxes axes : {CellAxes{2, 1, 0}, CellAxes{1, 0, 2}, CellAxes{0, 2, 1}}) {
    NeighbourGrid g;
    g.set_axes(axes);
    g.build(p.x.data(), p.y.data(), p.z.data(), n, cutoff, {}, origin, nullptr, ids.data(), n_lists,
            r.data());
    auto key = [&](std::uint32_t j) {
      const double c[3] = {p.x[j], p.y[j], p.z[j]};
      std::array<std::int64_t, 4> k{};
      for (int a = 0; a < 3; ++a)
        k[a] = std::int64_t(std::floor((c[axes[a]] - origin[axes[a]]) / cutoff));
      k[3] = std::int64_t(ids[j]);
      return k;
    };
    std::uint64_t total = 0;
    for (std::uint32_t i = 0; i < std::uint32_t(n); ++i) {
      std::vector<std::uint32_t> want;
      if (i < n_lists)
        for (std::uint32_t j = 0; j < std::uint32_t(n); ++j) {
          const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
          const double c = r[i] + r[j];
          if (i != j && dx * dx + dy * dy + dz * dz < c * c) want.push_back(j);
        }
      std::sort(want.begin(), want.end(),
                [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
      const std::vector<std::uint32_t> got(g.list(i), g.list(i) + g.count(i));
      ASSERT_EQ(got, want) << "particle " << i << ", axes " << axes[0] << axes[1] << axes[2];
      total += got.size();
    }
    EXPECT_GT(total, 20000u);
  }
}

// Google Benchmark of the per-pair and per-particle physics kernels the pair loops call.
#include "common/core/column_alloc.hpp"
#include "common/materials/material.hpp"
#include "common/physics/artificial_stress.hpp"
#include "common/physics/eos.hpp"
#include "common/physics/kernel.hpp"
#include "common/physics/neighbours.hpp"
#include "common/physics/strength.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

using namespace sph;

static void BM_KernelPairF(benchmark::State& st) {
  std::vector<double> r(1024);
  for (int i = 0; i < 1024; ++i)
    r[i] = 2.4e-4 * i / 1024.0;
  for (auto _ : st) {
    double acc = 0;
    for (double x : r) {
      double w, F;
      kernel_pair_F(x, 1.2e-4, w, F);
      acc += w + F;
    }
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * 1024);
}
BENCHMARK(BM_KernelPairF);

static void BM_Eos(benchmark::State& st) {
  Material m = library_material("Al2024-T3", "bench");
  if (st.range(0)) m.eos = "tillotson";
  EosParams q = make_eos_params(m);
  std::vector<double> rho(1024), e(1024);
  for (int i = 0; i < 1024; ++i)
    rho[i] = m.rho0 * (0.7 + 0.6 * i / 1024.0), e[i] = 1e5 * i;
  for (auto _ : st) {
    double acc = 0;
    for (int i = 0; i < 1024; ++i) {
      double p, c2;
      eos_evaluate(q, rho[i], e[i], p, c2);
      acc += p + c2;
    }
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * 1024);
  st.SetLabel(st.range(0) ? "tillotson" : "mie-grueneisen");
}
BENCHMARK(BM_Eos)->Arg(0)->Arg(1);

// Arg 0: the Johnson-Cook flow stress at a given total rate and the radial return (the code
// before 2026-12-17); arg 1: the return map with the plastic rate solved in it (the code now).
static void BM_StrengthUpdate(benchmark::State& st) {
  Material m = library_material("Al2024-T3", "bench");
  StrengthParams q = make_strength_params(m);
  Mat3 L = {{{1e5, 2e4, 0}, {-3e4, -5e4, 1e4}, {0, 2e3, -5e4}}};
  const bool solved = st.range(0) == 1;
  const double dt = 1e-9;
  for (auto _ : st) {
    SymTensor3 S{1e8, -5e7, -5e7, 3e7, 0, 1e6};
    double eps = 0, rate = 0;
    for (int k = 0; k < 256; ++k) {
      SymTensor3 d = jaumann_rate(L, S, q.G);
      S.xx += dt * d.xx, S.yy += dt * d.yy, S.zz += dt * d.zz;
      S.xy += dt * d.xy, S.xz += dt * d.xz, S.yz += dt * d.yz;
      if (solved)
        eps += return_map(S, q, eps, 400, q.G, dt, rate, &rate);
      else
        eps += radial_return(S, jc_yield(q, eps, 1e5, 400), q.G);
    }
    benchmark::DoNotOptimize(eps);
  }
  st.SetItemsProcessed(st.iterations() * 256);
}
BENCHMARK(BM_StrengthUpdate)->Arg(0)->Arg(1);

static void BM_ArtificialStress(benchmark::State& st) {
  std::vector<SymTensor3> s(256);
  for (int i = 0; i < 256; ++i)
    s[i] = {1e8 * (i % 7 - 3), -2e7 * (i % 5), 3e7, 1e7 * (i % 3), 4e6, -1e6};
  for (auto _ : st) {
    double acc = 0;
    for (const auto& t : s)
      acc += artificial_stress(t, 2700, 0.3).xx;
    benchmark::DoNotOptimize(acc);
  }
  st.SetItemsProcessed(st.iterations() * 256);
}
BENCHMARK(BM_ArtificialStress);

// The neighbour-list build of make bench (a)'s plate: a simple cubic lattice of 75 x 75 x 4
// particles (spacing 0.4 mm, h = 1.005 spacing), each with the solver's list radius 1.15 h at its
// starting skin (the support h plus half the skin 0.3 h), sorted by cell as the solver sorts them
// (the axis of most layers slowest). Items: particles listed.
static void BM_NeighbourBuild(benchmark::State& st) {
  const double dx = 4e-4, h = 1.005 * dx, rl = 1.15 * h;
  std::vector<double> x, y, z, r;
  std::vector<std::uint64_t> id;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 75; ++j)
      for (int i = 0; i < 75; ++i) {
        x.push_back(i * dx), y.push_back(j * dx), z.push_back(k * dx), r.push_back(rl);
        id.push_back(id.size());
      }
  const std::uint64_t n = x.size();
  const CellAxes axes{1, 0, 2};
  const std::vector<std::uint64_t> perm = NeighbourGrid::cell_order(
      x.data(), y.data(), z.data(), id.data(), n, 2 * rl, PeriodicBox{}, nullptr, axes);
  auto sorted = [&](const std::vector<double>& v) {
    std::vector<double> o(n);
    for (std::uint64_t i = 0; i < n; ++i)
      o[i] = v[perm[i]];
    return o;
  };
  x = sorted(x), y = sorted(y), z = sorted(z);
  for (std::uint64_t i = 0; i < n; ++i)
    id[i] = perm[i];
  NeighbourGrid g;
  g.set_axes(axes);
  std::uint64_t listed = 0;
  for (auto _ : st) {
    g.build(x.data(), y.data(), z.data(), n, 2 * rl, PeriodicBox{}, nullptr, nullptr, id.data(), n,
            r.data());
    listed = 0;
    for (std::uint64_t i = 0; i < n; ++i)
      listed += g.count(i);
  }
  st.SetItemsProcessed(std::int64_t(st.iterations() * n));
  st.counters["entries_per_particle"] = double(listed) / double(n);
}
BENCHMARK(BM_NeighbourBuild)->Unit(benchmark::kMillisecond);

// A kick-like loop over 48 columns of 1e6 doubles (24 read, 24 updated), the columns allocated
// plainly (Arg 0: every one at the same page offset) or by ColumnAllocator (Arg 1: staggered).
template <class V> static void column_streams(benchmark::State& st) {
  const std::size_t n = 1'000'000, nc = 48;
  std::vector<V> c(nc, V(n, 1.0));
  std::vector<double*> p(nc);
  for (std::size_t k = 0; k < nc; ++k)
    p[k] = c[k].data();
  for (auto _ : st) {
    for (std::size_t i = 0; i < n; ++i) {
      double s = 0;
      for (std::size_t k = 0; k < nc / 2; ++k)
        s += p[k][i];
      for (std::size_t k = nc / 2; k < nc; ++k)
        p[k][i] = 0.5 * p[k][i] + 1e-3 * s;
    }
    benchmark::DoNotOptimize(p[nc - 1][n - 1]);
  }
  st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(n));
}
static void BM_ColumnStreams(benchmark::State& st) {
  if (st.range(0) == 0)
    column_streams<std::vector<double>>(st);
  else
    column_streams<sph::ColumnVec<double>>(st);
}
BENCHMARK(BM_ColumnStreams)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

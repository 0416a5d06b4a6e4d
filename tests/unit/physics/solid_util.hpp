// Helpers of the solid-mechanics validation tests (test_solid_*.cpp): scenes from TOML text,
// per-layer profiles of laterally periodic slabs (uniaxial strain), wave-front positions, and a
// connected-components count of a particle set (union-find over a cell list).
#pragma once
#include "common/core/columns.hpp"
#include "common/core/particles.hpp"
#include "common/physics/solver.hpp"
#include "common/scene/scene.hpp"

#include "sim_util.hpp"

#include <algorithm>
#include <chrono>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace sph::testing {

/// Wall seconds since t0 (for the tests' report lines).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Flyer of nf layers at +v (z < 0) onto a target of nt layers at rest (z > 0), both lat x lat
/// particles of spacing dx across.
inline ParticleStore flyer_on_target(double rho0, int nf, int nt, double v, double dx, int lat) {
  ParticleStore ps;
  const double L = lat * dx;
  add_block(ps, {0, 0, -nf * dx}, {L, L, 0}, dx, rho0, {0, 0, v}, 0, 0);
  add_block(ps, {0, 0, 0}, {L, L, nt * dx}, dx, rho0, {0, 0, 0}, 1, 0);
  ps.meta.body_names = {"flyer", "target"};
  return ps;
}

/// Scene text: one box body per (name, material) (the shapes are placeholders: the particles
/// are built in code), then `[physics]` and `[run]` with the given lines, then `extra` (e.g.
/// `[materials.X]` tables).
inline std::string solid_scene(const std::vector<std::pair<std::string, std::string>>& bodies,
                               const std::string& physics, const std::string& run,
                               const std::string& extra = "",
                               const std::string& spacing = "0.1 mm") {
  std::string s =
      "[scene]\nname = \"solid-validation\"\n[discretization]\nspacing = \"" + spacing + "\"\n";
  for (const auto& [name, mat] : bodies)
    s += "[[body]]\nname = \"" + name + "\"\nmaterial = \"" + mat +
         "\"\nshape = { type = \"box\", min = [0, 0, 0], max = [0.001, 0.001, 0.001] }\n";
  s += "[physics]\n" + physics + "\n[run]\n" + run + "\n" + extra + "\n";
  return s;
}

/// `[run]` lines of a slab periodic in x and y over [0, L)^2.
inline std::string periodic_xy_run(double L, const std::string& more = "") {
  char b[256];
  std::snprintf(b, sizeof b,
                "end_time = 1\nperiodic = [\"x\", \"y\"]\nperiodic_min = [0, 0, 0]\n"
                "periodic_max = [%.17g, %.17g, 0]\n",
                L, L);
  return std::string(b) + more;
}

/// Layer-mean state of a laterally periodic slab, the layers indexed by the initial z0.
struct Layer {
  double z0 = 0;    ///< initial position of the layer (m)
  double z = 0;     ///< mean current position
  double vz = 0;    ///< mean axial velocity
  double p = 0;     ///< mean pressure
  double szz = 0;   ///< mean deviatoric S_zz
  double sigzz = 0; ///< mean axial stress -p + S_zz (compression negative)
  double eps_p = 0; ///< mean plastic strain
  int n = 0, failed = 0;
};

/// Profile over the layers of z0 in [zlo, zlo + nlayers dx) (layer k holds z0 in
/// [zlo + k dx, zlo + (k+1) dx)). Reads p as stored: call refresh_output_fields() first.
inline std::vector<Layer> layer_profile(const ParticleStore& ps, double zlo, double dx,
                                        int nlayers) {
  std::vector<Layer> L(nlayers);
  const double* z0 = ps.f64(col::z0);
  const double* z = ps.f64(col::z);
  const double* vz = ps.f64(col::vz);
  const double* p = ps.f64(col::p);
  const double* szz = ps.has(col::szz) ? ps.f64(col::szz) : nullptr;
  const double* ep = ps.has(col::eps_p) ? ps.f64(col::eps_p) : nullptr;
  const std::uint8_t* f = ps.has(col::failed) ? ps.u8(col::failed) : nullptr;
  for (std::uint64_t i = 0; i < ps.size(); ++i) {
    const int k = int(std::floor((z0[i] - zlo) / dx));
    if (k < 0 || k >= nlayers) continue;
    Layer& l = L[k];
    l.z += z[i];
    l.vz += vz[i];
    l.p += p[i];
    if (szz) l.szz += szz[i];
    if (ep) l.eps_p += ep[i];
    if (f && f[i]) ++l.failed;
    ++l.n;
  }
  for (int k = 0; k < nlayers; ++k) {
    Layer& l = L[k];
    l.z0 = zlo + (k + 0.5) * dx;
    if (l.n == 0) continue;
    l.z /= l.n, l.vz /= l.n, l.p /= l.n, l.szz /= l.n, l.eps_p /= l.n;
    l.sigzz = -l.p + l.szz;
  }
  return L;
}

/// Lagrangian position (z0) of a wave front running toward +z: scanning from the last layer
/// (undisturbed, ahead of the wave) toward the first, the first crossing of `level` by `field`,
/// linearly interpolated between the two layers that bracket it. NaN when there is none.
template <class F> double front_z0(const std::vector<Layer>& L, F field, double level) {
  for (int k = int(L.size()) - 1; k > 0; --k) {
    const double a = field(L[k - 1]), b = field(L[k]);
    if ((a - level) * (b - level) <= 0.0 && a != b) {
      const double t = (level - a) / (b - a);
      return L[k - 1].z0 + t * (L[k].z0 - L[k - 1].z0);
    }
  }
  return std::nan("");
}

/// Union-find with path halving.
struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t a) {
    while (parent[a] != a)
      a = parent[a] = parent[parent[a]];
    return a;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

/// Connected components of the particles: two particles are linked when closer than rc
/// (minimum image along the axes with period[a] > 0). Returns the component label of each
/// particle (0 .. count-1, ordered by first appearance) and the count.
struct Components {
  int count = 0;
  std::vector<int> label;
  std::vector<std::uint64_t> sizes;
};

inline Components connected_components(const ParticleStore& ps, double rc,
                                       const std::array<double, 3>& period = {0, 0, 0}) {
  const std::uint64_t n = ps.size();
  const double* X[3] = {ps.f64(col::x), ps.f64(col::y), ps.f64(col::z)};
  std::array<double, 3> lo{}, hi{};
  for (int a = 0; a < 3; ++a) {
    lo[a] = *std::min_element(X[a], X[a] + n);
    hi[a] = *std::max_element(X[a], X[a] + n);
  }
  // Cell list with cells of size >= rc; periodic axes are wrapped into [lo, lo + period).
  std::array<int, 3> nc{};
  std::array<double, 3> cell{};
  for (int a = 0; a < 3; ++a) {
    const double ext = period[a] > 0 ? period[a] : hi[a] - lo[a] + rc;
    nc[a] = std::max(1, int(std::floor(ext / rc)));
    cell[a] = ext / nc[a];
  }
  auto wrap = [&](int a, double v) {
    if (period[a] > 0)
      v = lo[a] + std::fmod(std::fmod(v - lo[a], period[a]) + period[a], period[a]);
    return v;
  };
  auto cidx = [&](int a, double v) {
    return std::clamp(int(std::floor((wrap(a, v) - lo[a]) / cell[a])), 0, nc[a] - 1);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> cells;
  auto key = [&](int i, int j, int k) {
    return (std::int64_t(i) * nc[1] + j) * std::int64_t(nc[2]) + k;
  };
  for (std::uint64_t p = 0; p < n; ++p)
    cells[key(cidx(0, X[0][p]), cidx(1, X[1][p]), cidx(2, X[2][p]))].push_back(std::uint32_t(p));
  UnionFind uf(n);
  const double rc2 = rc * rc;
  for (const auto& [k0, members] : cells) {
    const int ci = int(k0 / (std::int64_t(nc[1]) * nc[2]));
    const int cj = int((k0 / nc[2]) % nc[1]);
    const int ck = int(k0 % nc[2]);
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          int c[3] = {ci + di, cj + dj, ck + dk};
          bool skip = false;
          for (int a = 0; a < 3; ++a) {
            if (c[a] < 0 || c[a] >= nc[a]) {
              if (period[a] > 0)
                c[a] = (c[a] + nc[a]) % nc[a];
              else
                skip = true;
            }
          }
          if (skip) continue;
          auto it = cells.find(key(c[0], c[1], c[2]));
          if (it == cells.end()) continue;
          for (std::uint32_t p : members)
            for (std::uint32_t q : it->second) {
              if (q <= p) continue;
              double d2 = 0;
              for (int a = 0; a < 3; ++a) {
                double d = X[a][p] - X[a][q];
                if (period[a] > 0) d -= period[a] * std::nearbyint(d / period[a]);
                d2 += d * d;
              }
              if (d2 < rc2) uf.unite(p, q);
            }
        }
  }
  Components out;
  out.label.assign(n, -1);
  std::unordered_map<std::uint32_t, int> root_label;
  for (std::uint64_t p = 0; p < n; ++p) {
    const std::uint32_t r = uf.find(std::uint32_t(p));
    auto [it, fresh] = root_label.emplace(r, out.count);
    if (fresh) {
      ++out.count;
      out.sizes.push_back(0);
    }
    out.label[p] = it->second;
    ++out.sizes[it->second];
  }
  return out;
}

} // namespace sph::testing

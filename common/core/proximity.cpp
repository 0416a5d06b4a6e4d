#include "common/core/proximity.hpp"

#include "common/core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <vector>

namespace sph {

namespace {

inline std::uint64_t cell_key(std::int64_t i, std::int64_t j, std::int64_t k) {
  // 21 bits per axis, wrapping: distinct nearby cells never collide; far cells that collide
  // only cost a distance test.
  const std::uint64_t m = (1ull << 21) - 1;
  return (static_cast<std::uint64_t>(i) & m) | ((static_cast<std::uint64_t>(j) & m) << 21) |
         ((static_cast<std::uint64_t>(k) & m) << 42);
}

} // namespace

UnionFind link_points(std::size_t n, const double* x, const double* y, const double* z,
                      const double* s, double factor, const std::uint8_t* unlinked) {
  UnionFind uf(n);
  if (n == 0) return uf;
  if (n > 0xffffffffull) throw RuntimeFailure("link_points: too many points");
  if (!(factor > 0)) throw InputError("link factor must be positive");
  double smax = 0;
  for (std::size_t a = 0; a < n; ++a)
    smax = std::max(smax, s[a]);
  const double inv = 1.0 / (factor * smax);

  // Sort the points by cell key; a hash map from key to the range of its points.
  std::vector<std::uint64_t> key(n);
  std::vector<std::array<std::int64_t, 3>> cidx(n);
  for (std::size_t a = 0; a < n; ++a) {
    cidx[a] = {static_cast<std::int64_t>(std::floor(x[a] * inv)),
               static_cast<std::int64_t>(std::floor(y[a] * inv)),
               static_cast<std::int64_t>(std::floor(z[a] * inv))};
    key[a] = cell_key(cidx[a][0], cidx[a][1], cidx[a][2]);
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return key[a] < key[b]; });
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells;
  cells.reserve(n);
  for (std::uint32_t b = 0; b < n;) {
    std::uint32_t e = b;
    while (e < n && key[order[e]] == key[order[b]])
      ++e;
    cells.emplace(key[order[b]], std::make_pair(b, e));
    b = e;
  }

  const double f2 = factor * factor;
  for (std::size_t a = 0; a < n; ++a)
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj)
        for (int dk = -1; dk <= 1; ++dk) {
          auto it = cells.find(cell_key(cidx[a][0] + di, cidx[a][1] + dj, cidx[a][2] + dk));
          if (it == cells.end()) continue;
          for (std::uint32_t c = it->second.first; c < it->second.second; ++c) {
            const std::uint32_t b = order[c];
            if (b <= a) continue;
            if (unlinked && unlinked[a] && unlinked[b]) continue;
            const double dx = x[a] - x[b], dy = y[a] - y[b], dz = z[a] - z[b];
            const double sm = std::max(s[a], s[b]);
            if (dx * dx + dy * dy + dz * dz <= f2 * sm * sm)
              uf.unite(static_cast<std::uint32_t>(a), b);
          }
        }
  return uf;
}

} // namespace sph

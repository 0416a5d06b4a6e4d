#include "common/analysis/pieces.hpp"
#include "common/core/proximity.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <unordered_map>
#include <vector>

namespace sph {

Pieces find_pieces(const ParticleStore& ps, const std::vector<std::uint64_t>& subset,
                   const std::vector<double>& spacing, const PieceOptions& opt) {
  Pieces out;
  out.piece_of.assign(ps.size(), -1);
  const std::size_t n = subset.size();
  if (n == 0) return out;
  if (n > 0xffffffffull) throw RuntimeFailure("find_pieces: too many particles");
  if (!(opt.link_factor > 0)) throw InputError("link factor must be positive");
  const double* x = ps.f64(col::x);
  const double* y = ps.f64(col::y);
  const double* z = ps.f64(col::z);
  const double* m = ps.f64(col::mass);
  const double* vx = ps.has(col::vx) ? ps.f64(col::vx) : nullptr;
  const double* vy = ps.has(col::vy) ? ps.f64(col::vy) : nullptr;
  const double* vz = ps.has(col::vz) ? ps.f64(col::vz) : nullptr;
  const std::int32_t* body = ps.has(col::body) ? ps.i32(col::body) : nullptr;
  const std::uint8_t* failed =
      (opt.break_failed && ps.has(col::failed)) ? ps.u8(col::failed) : nullptr;

  // The subset's coordinates in one block, linked by proximity.
  std::vector<double> px(n), py(n), pz(n), sp(n);
  std::vector<std::uint8_t> fl(failed ? n : 0);
  for (std::size_t a = 0; a < n; ++a) {
    const auto i = subset[a];
    px[a] = x[i];
    py[a] = y[i];
    pz[a] = z[i];
    sp[a] = spacing[i];
    if (failed) fl[a] = failed[i];
  }
  UnionFind uf = link_points(n, px.data(), py.data(), pz.data(), sp.data(), opt.link_factor,
                             failed ? fl.data() : nullptr);

  // Gather pieces per root.
  std::unordered_map<std::uint32_t, std::uint32_t> root_piece;
  std::vector<Piece> raw;
  std::vector<std::uint32_t> first;
  std::vector<std::map<int, double>> body_mass;
  std::vector<std::uint32_t> piece_of_sub(n);
  for (std::size_t a = 0; a < n; ++a) {
    auto r = uf.find(static_cast<std::uint32_t>(a));
    auto [it, inserted] = root_piece.emplace(r, static_cast<std::uint32_t>(raw.size()));
    if (inserted) {
      raw.emplace_back();
      first.push_back(static_cast<std::uint32_t>(a));
      body_mass.emplace_back();
    }
    const auto p = it->second;
    piece_of_sub[a] = p;
    const auto i = subset[a];
    Piece& pc = raw[p];
    pc.count++;
    pc.mass += m[i];
    pc.centroid = pc.centroid + m[i] * Vec3{x[i], y[i], z[i]};
    if (vx && vy && vz) pc.momentum = pc.momentum + m[i] * Vec3{vx[i], vy[i], vz[i]};
    if (body) body_mass[p][body[i]] += m[i];
  }
  for (std::size_t p = 0; p < raw.size(); ++p) {
    if (raw[p].mass > 0) raw[p].centroid = (1.0 / raw[p].mass) * raw[p].centroid;
    double best = -1;
    for (auto& [b, bm] : body_mass[p])
      if (bm > best) {
        best = bm;
        raw[p].main_body = b;
      }
  }
  std::vector<std::uint32_t> rank(raw.size());
  std::iota(rank.begin(), rank.end(), 0u);
  std::sort(rank.begin(), rank.end(), [&](auto a, auto b) {
    if (raw[a].mass != raw[b].mass) return raw[a].mass > raw[b].mass;
    if (raw[a].count != raw[b].count) return raw[a].count > raw[b].count;
    return first[a] < first[b];
  });
  std::vector<std::int64_t> new_id(raw.size());
  out.pieces.reserve(raw.size());
  for (std::size_t r = 0; r < rank.size(); ++r) {
    new_id[rank[r]] = static_cast<std::int64_t>(r);
    out.pieces.push_back(raw[rank[r]]);
  }
  for (std::size_t a = 0; a < n; ++a)
    out.piece_of[subset[a]] = new_id[piece_of_sub[a]];
  return out;
}

} // namespace sph

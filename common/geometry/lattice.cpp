#include "common/geometry/lattice.hpp"

#include "common/core/error.hpp"
#include "common/geometry/glass.hpp"

#include <algorithm>
#include <cmath>

namespace sph::geom {

LatticeKind parse_lattice(const std::string& name, const std::string& key) {
  if (name == "cubic") return LatticeKind::cubic;
  if (name == "hcp") return LatticeKind::hcp;
  if (name == "glass") return LatticeKind::glass;
  throw InputError(key + " = \"" + name + "\": unknown lattice (valid: cubic, hcp, glass)");
}

const char* lattice_name(LatticeKind k) {
  return k == LatticeKind::cubic ? "cubic" : k == LatticeKind::hcp ? "hcp" : "glass";
}

double volume_per_site(LatticeKind k, double dx) {
  return k == LatticeKind::hcp ? dx * dx * dx / std::sqrt(2.0) : dx * dx * dx;
}

Vec3 lattice_pitch(LatticeKind k, double dx) {
  if (k != LatticeKind::hcp) return {dx, dx, dx};
  return {dx, dx * std::sqrt(3.0) / 2.0, dx * std::sqrt(2.0 / 3.0)};
}

Vec3 BodyLattice::local(std::int32_t i, std::int32_t j, std::int32_t k) const {
  Vec3 l{(i - center_index[0]) * pitch[0], (j - center_index[1]) * pitch[1],
         (k - center_index[2]) * pitch[2]};
  if (kind == LatticeKind::hcp) {
    // Rows alternate by dx/2 along u; layers B shift by a third of the row pitch along v.
    // The shifts are centred (-dx/4, -pitch_v/6) so the pattern stays centred on the body.
    l[0] += (((j + k) & 1) ? 0.5 : 0.0) * dx - 0.25 * dx;
    l[1] += ((k & 1) ? 1.0 / 3.0 : 0.0) * pitch[1] - pitch[1] / 6.0;
  }
  return l;
}

double estimate_sites(const ShapeSpec& s, double dx, LatticeKind k) {
  return shape_volume(s) / volume_per_site(k, dx);
}

BodyLattice lattice_layout(const ShapeSpec& s, double dx, LatticeKind kind, double rotation) {
  if (!(dx > 0) || !std::isfinite(dx)) throw InputError("lattice spacing must be positive");
  if (!std::isfinite(rotation)) throw InputError("lattice rotation must be finite");
  BodyLattice L;
  L.kind = kind;
  L.dx = dx;
  L.vol_per_site = volume_per_site(kind, dx);
  L.frame = shape_frame(s);
  L.pitch = lattice_pitch(kind, dx);
  Vec3 ext = shape_extents(s);
  if (rotation != 0) {
    // Turn the frame's first two axes about the third; the index box covers the shape's
    // extents seen along the turned axes.
    const double c = std::cos(rotation), sn = std::sin(rotation);
    const Vec3 e0 = L.frame.e[0], e1 = L.frame.e[1];
    for (int a = 0; a < 3; ++a) {
      L.frame.e[0][a] = c * e0[a] + sn * e1[a];
      L.frame.e[1][a] = -sn * e0[a] + c * e1[a];
    }
    const double u = std::abs(c) * ext[0] + std::abs(sn) * ext[1];
    const double v = std::abs(sn) * ext[0] + std::abs(c) * ext[1];
    ext[0] = u;
    ext[1] = v;
    L.rotation = rotation;
  }
  for (int a = 0; a < 3; ++a) {
    double m = std::round(ext[a] / L.pitch[a]);
    if (m < 1) m = 1;
    if (m > 2e9) throw InputError("lattice spacing too small for the body");
    // One extra index on each side (hcp shifts may put sites there); kept only if inside.
    L.n[a] = static_cast<std::int32_t>(m) + 2;
    L.center_index[a] = 1.0 + (m - 1.0) / 2.0;
  }
  return L;
}

Vec3 symmetry_offset(const BodyLattice& L, const std::array<bool, 3>& planes, const Vec3& point,
                     const std::string& key) {
  Vec3 off{};
  for (int a = 0; a < 3; ++a) {
    if (!planes[a]) continue;
    const char ax = char('x' + a);
    if (L.kind != LatticeKind::cubic)
      throw InputError(key + ": a symmetry plane (run.symmetry = \"" + std::string(1, ax) +
                       "\") needs the cubic lattice (discretization.lattice = \"cubic\")");
    int k = -1;
    for (int q = 0; q < 3; ++q)
      if (std::abs(std::abs(L.frame.e[q][a]) - 1.0) < 1e-12) k = q;
    if (k < 0)
      throw InputError(
          key + ": its lattice axes are not aligned with the symmetry plane normal " +
          std::string(1, ax) +
          " (a tilted cylinder or a lattice_rotation_deg off a multiple of 90 cannot be cut by "
          "the plane)");
    // Any site's coordinate along a, e.g. that of index (0, 0, 0), fixes the phase.
    const double c = L.frame.to_world(L.local(0, 0, 0))[a];
    double phase = (c - point[a]) / L.dx;
    phase -= std::floor(phase); // in [0, 1)
    off[a] = (0.5 - phase) * L.dx;
  }
  return off;
}

namespace {
// Calls f(i, j, k, p) for every site inside the shape in the lattice rows q = k n[1] + j of
// [q0, q1), in (k, j, i) order.
template <class F>
void walk_rows(const ShapeSpec& s, const BodyLattice& L, const Vec3& offset, std::int64_t q0,
               std::int64_t q1, F&& f) {
  const std::int64_t rows = std::int64_t(L.n[1]) * L.n[2];
  for (std::int64_t q = std::max<std::int64_t>(q0, 0); q < std::min(q1, rows); ++q) {
    const std::int32_t k = std::int32_t(q / L.n[1]), j = std::int32_t(q % L.n[1]);
    for (std::int32_t i = 0; i < L.n[0]; ++i) {
      Vec3 p = L.frame.to_world(L.local(i, j, k));
      for (int a = 0; a < 3; ++a)
        p[a] += offset[a];
      if (shape_contains(s, p)) f(i, j, k, p);
    }
  }
}
template <class F>
void walk_layers(const ShapeSpec& s, const BodyLattice& L, const Vec3& offset, std::int32_t k0,
                 std::int32_t k1, F&& f) {
  walk_rows(s, L, offset, std::int64_t(k0) * L.n[1], std::int64_t(k1) * L.n[1], f);
}
} // namespace

void fill_layers(const ShapeSpec& s, BodyLattice& L, const Vec3& offset, std::int32_t k0,
                 std::int32_t k1) {
  walk_layers(s, L, offset, k0, k1,
              [&](std::int32_t i, std::int32_t j, std::int32_t k, const Vec3& p) {
                L.pos.push_back(p);
                L.ijk.push_back({i, j, k});
              });
}

std::size_t count_sites(const ShapeSpec& s, double dx, LatticeKind kind, const Vec3& offset,
                        double rotation) {
  const LatticeKind k = kind == LatticeKind::glass ? LatticeKind::cubic : kind;
  const BodyLattice L = lattice_layout(s, dx, k, rotation);
  std::size_t n = 0;
  walk_layers(s, L, offset, 0, L.n[2],
              [&](std::int32_t, std::int32_t, std::int32_t, const Vec3&) { ++n; });
  return n;
}

SlabWalk::SlabWalk(const ShapeSpec& s, const BodyLattice& layout, const Vec3& offset,
                   std::uint64_t slab_sites)
    : shape_(s), layout_(layout), offset_(offset) {
  layout_.pos = {};
  layout_.ijk = {};
  rows_ = std::int64_t(std::max(1.0, std::floor(double(slab_sites) / double(layout_.n[0]))));
  const std::int64_t rows = std::int64_t(layout_.n[1]) * layout_.n[2];
  for (std::int64_t q0 = 0; q0 < rows; q0 += rows_) {
    std::size_t n = 0;
    walk_rows(s, layout_, offset_, q0, std::min(rows, q0 + rows_),
              [&](std::int32_t, std::int32_t, std::int32_t, const Vec3&) { ++n; });
    slab_sites_.push_back(n);
    sites_ += n;
  }
  s1_ = slab_sites_.size();
}

void SlabWalk::set_share(std::size_t s0, std::size_t s1) {
  s1_ = std::min(s1, slab_sites_.size());
  s0_ = std::min(s0, s1_);
}

void SlabWalk::each(const std::function<void(const BodyLattice&, std::size_t)>& f) const {
  BodyLattice slab = layout_;
  std::size_t first = 0;
  for (std::size_t b = 0; b < s0_; ++b)
    first += slab_sites_[b];
  const std::int64_t rows = std::int64_t(layout_.n[1]) * layout_.n[2];
  for (std::size_t b = s0_; b < s1_; ++b) {
    if (slab_sites_[b] == 0) continue;
    const std::int64_t q0 = std::int64_t(b) * rows_;
    slab.pos.clear();
    slab.ijk.clear();
    walk_rows(shape_, slab, offset_, q0, std::min(rows, q0 + rows_),
              [&](std::int32_t i, std::int32_t j, std::int32_t k, const Vec3& p) {
                slab.pos.push_back(p);
                slab.ijk.push_back({i, j, k});
              });
    f(slab, first);
    first += slab.size();
  }
}

BodyLattice fill_shape(const ShapeSpec& s, double dx, LatticeKind kind, const Vec3& offset,
                       double rotation, std::uint64_t glass_seed) {
  BodyLattice L = lattice_layout(s, dx, kind, rotation);
  double est = estimate_sites(s, dx, kind);
  L.pos.reserve(static_cast<std::size_t>(est * 1.02 + 64));
  L.ijk.reserve(static_cast<std::size_t>(est * 1.02 + 64));
  fill_layers(s, L, offset, 0, L.n[2]);
  if (kind == LatticeKind::glass) {
    GlassOptions o;
    o.seed = glass_seed;
    relax_glass(L, s, o);
  }
  return L;
}

std::array<std::vector<std::array<int, 3>>, 4> neighbour_offsets(const BodyLattice& L) {
  std::array<std::vector<std::array<int, 3>>, 4> out;
  double r2 = (1.01 * L.dx) * (1.01 * L.dx);
  for (int kp = 0; kp < 2; ++kp)
    for (int jp = 0; jp < 2; ++jp) {
      // A representative interior index with the wanted parity.
      std::int32_t j0 = 2 + jp, k0 = 2 + kp, i0 = 2;
      Vec3 p0 = L.local(i0, j0, k0);
      auto& v = out[2 * kp + jp];
      for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            if (!di && !dj && !dk) continue;
            Vec3 q = L.local(i0 + di, j0 + dj, k0 + dk);
            double d2 = 0;
            for (int a = 0; a < 3; ++a)
              d2 += (q[a] - p0[a]) * (q[a] - p0[a]);
            if (d2 <= r2) v.push_back({di, dj, dk});
          }
    }
  return out;
}

} // namespace sph::geom

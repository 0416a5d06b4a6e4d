// Particle lattices that fill a body: simple cubic (volume dx^3 per site) or hexagonal close
// packed (nearest-neighbour distance dx, volume dx^3/sqrt(2) per site), laid out in the body's
// frame and centred on the body so that it is filled symmetrically.
#pragma once
#include "common/geometry/shapes.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace sph::geom {

/// glass: the cubic lattice's sites relaxed into an arrangement without rows (glass.hpp).
enum class LatticeKind { cubic, hcp, glass };

/// "cubic" | "hcp" | "glass"; InputError naming `key` otherwise.
LatticeKind parse_lattice(const std::string& name, const std::string& key);
const char* lattice_name(LatticeKind k);
/// Volume per lattice site: dx^3 (cubic, glass), dx^3/sqrt(2) (hcp).
double volume_per_site(LatticeKind k, double dx);
/// Distance between lattice rows/layers along the frame axes: cubic (dx, dx, dx);
/// hcp (dx, dx*sqrt(3)/2, dx*sqrt(2/3)) (close-packed layers stacked along the third axis).
Vec3 lattice_pitch(LatticeKind k, double dx);

/// The sites of one body. Site (i, j, k) of an index box n[0] x n[1] x n[2] sits at
/// local[a] = (idx[a] - c[a]) * pitch[a] (+ the hcp row and layer shifts), c[a] chosen so that
/// the lattice is centred on the frame origin; only sites inside the shape are kept, in
/// (k, j, i) order (i fastest).
struct BodyLattice {
  LatticeKind kind = LatticeKind::cubic;
  double dx = 0;
  double rotation = 0; ///< radians about the frame's third axis
  double vol_per_site = 0;
  Frame frame;
  std::array<std::int32_t, 3> n{};
  Vec3 pitch{}, center_index{};
  std::vector<Vec3> pos;                        ///< world positions
  std::vector<std::array<std::int32_t, 3>> ijk; ///< index of each site in the box

  std::size_t size() const { return pos.size(); }
  /// Local (frame) coordinates of index (i, j, k), whether or not it lies in the shape.
  Vec3 local(std::int32_t i, std::int32_t j, std::int32_t k) const;
  /// Linear index into the n[0]*n[1]*n[2] box.
  std::int64_t cell(std::int32_t i, std::int32_t j, std::int32_t k) const {
    return (std::int64_t(k) * n[1] + j) * n[0] + i;
  }
};

/// Number of sites a fill would give, estimated from the volume (for size checks).
double estimate_sites(const ShapeSpec& s, double dx, LatticeKind k);
/// Fills the shape with the lattice of spacing dx (dx > 0), the sites shifted by `offset`
/// (world, m) from the layout centred on the frame origin. `rotation` (radians) turns the
/// lattice about the body frame's third axis (the index box grows to cover the shape). A glass
/// is the cubic fill relaxed by relax_glass with `glass_seed`.
BodyLattice fill_shape(const ShapeSpec& s, double dx, LatticeKind k, const Vec3& offset = {},
                       double rotation = 0, std::uint64_t glass_seed = 1);
/// The sites of index layers k in [k0, k1) of fill_shape's lattice (same positions, same order),
/// appended to `L` (a lattice_layout of the shape). No glass relaxation.
void fill_layers(const ShapeSpec& s, BodyLattice& L, const Vec3& offset, std::int32_t k0,
                 std::int32_t k1);
/// The number of sites fill_shape would keep (without storing them; a glass has the cubic's).
std::size_t count_sites(const ShapeSpec& s, double dx, LatticeKind k, const Vec3& offset = {},
                        double rotation = 0);
/// The layout fill_shape uses (frame, pitch, index box, centre index), without sites.
BodyLattice lattice_layout(const ShapeSpec& s, double dx, LatticeKind k, double rotation = 0);
/// The offset that puts the sites of a cubic lattice half a spacing off each symmetry plane
/// (`planes[a]`: the plane normal to world axis a through `point`), so that no site sits on
/// its own mirror image. InputError naming `key` when the lattice is hcp or its axes are not
/// aligned with a plane's normal.
Vec3 symmetry_offset(const BodyLattice& layout, const std::array<bool, 3>& planes,
                     const Vec3& point, const std::string& key);

/// A body's lattice walked in slabs (foamgen --stream): slab after slab the sites of fill_shape
/// (no glass), in its order, without holding more than one slab. A slab is a run of whole
/// lattice rows (the sites of one (j, k), along the first frame axis) of about `slab_sites`
/// index-box positions, at least one row: the rows of a layer, then the next layer's.
class SlabWalk {
public:
  SlabWalk(const ShapeSpec& s, const BodyLattice& layout, const Vec3& offset,
           std::uint64_t slab_sites);
  /// Sites of the whole lattice (counted by the constructor).
  std::size_t sites() const { return sites_; }
  const BodyLattice& layout() const { return layout_; }
  const ShapeSpec& shape() const { return shape_; }
  std::int64_t rows_per_slab() const { return rows_; }
  /// Sites of each slab, in order (counted by the constructor).
  const std::vector<std::size_t>& slab_sites() const { return slab_sites_; }
  /// Restricts each() to slabs [s0, s1) (one MPI rank's share; all slabs by default).
  void set_share(std::size_t s0, std::size_t s1);
  /// Calls f(slab, first) for each non-empty slab of the share in order: `slab` is the layout
  /// with the sites of the slab's rows, `first` the lattice index of its first site.
  void each(const std::function<void(const BodyLattice& slab, std::size_t first)>& f) const;

private:
  ShapeSpec shape_;
  BodyLattice layout_;
  Vec3 offset_{};
  std::int64_t rows_ = 1;
  std::size_t sites_ = 0;
  std::vector<std::size_t> slab_sites_;
  std::size_t s0_ = 0, s1_ = 0;
};

/// Index offsets (di, dj, dk) in [-1, 1]^3 \ {0} of the lattice neighbours within
/// 1.01 dx of a site, for each of the four (j, k) parity classes: [2*(k&1) + (j&1)].
/// Cubic: the 6 face neighbours; hcp: the 12 close-packed neighbours.
std::array<std::vector<std::array<int, 3>>, 4> neighbour_offsets(const BodyLattice& L);

} // namespace sph::geom

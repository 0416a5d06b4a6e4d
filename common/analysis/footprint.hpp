// Footprint of particles seen along a plate normal: every particle covers the square of its
// lattice cell (side = spacing x scale) centred on its projection onto the plane (u, v), with
// a height w = x.n. Queries: coverage and top surface at a point, and the first footprint a
// ray from a point hits (exact ray/square intersection walked through a hashed 2-D cell grid).
#pragma once
#include "common/analysis/geom.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <vector>

namespace sph {

class Footprint {
public:
  using P2 = std::array<double, 2>;
  struct Square {
    double u, v;   ///< centre in the plane
    double half;   ///< half side
    double top;    ///< height of the square's top face along n (w + half side)
    double bottom; ///< height of its bottom face
  };

  /// Squares of the particles `idx` of `ps` seen along frame.n, at their current positions
  /// (or at their initial positions x0, y0, z0 when `initial`).
  Footprint(const ParticleStore& ps, const std::vector<std::uint64_t>& idx,
            const std::vector<double>& spacing, const PlaneFrame& frame, double scale = 1.0,
            bool initial = false);

  bool empty() const { return sq_.empty(); }
  const std::vector<Square>& squares() const { return sq_; }
  /// Whether any square contains p (closed squares, with a tolerance of 1e-9 of a side).
  bool covered(const P2& p) const;
  /// Whether a square comes within `tol` of p (its sides grown by tol): p lies at most in a seam
  /// or gap 2 tol wide (measure_hole: a seam between lattice columns is not a hole).
  bool covered_within(const P2& p, double tol) const;
  /// Highest top face over p, or -inf when p is not covered.
  double top(const P2& p) const;
  /// Distance along the unit direction d from p to the first square boundary hit; 0 when p
  /// is covered; +inf when the ray leaves the footprint's bounding box without a hit.
  /// With `tol` > 0 the squares are grown by tol (seams and gaps up to 2 tol wide are closed).
  double cast(const P2& p, const P2& d, double tol = 0.0) const;
  /// Bounding box of all squares: {umin, vmin, umax, vmax}.
  const std::array<double, 4>& bbox() const { return bbox_; }
  double cell() const { return cell_; }

private:
  std::uint64_t key(std::int64_t i, std::int64_t j) const {
    return (static_cast<std::uint64_t>(i) << 32) ^ (static_cast<std::uint64_t>(j) & 0xffffffffull);
  }
  const std::vector<std::uint32_t>* cell_list(std::int64_t i, std::int64_t j) const {
    auto it = cells_.find(key(i, j));
    return it == cells_.end() ? nullptr : &it->second;
  }
  std::vector<Square> sq_;
  double cell_ = 1, eps_ = 0;
  std::array<double, 4> bbox_{0, 0, 0, 0};
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_; ///< sorted by top, desc
};

} // namespace sph

// Connected sets of points (pieces, fragments, a plate and its debris): points closer than
// factor x the larger of their two lattice spacings are linked; union-find over a hashed cell
// grid (no dense grid, so a cloud spread over a large domain costs only its point count).
#pragma once
#include "common/core/union_find.hpp"

#include <cstddef>
#include <cstdint>

namespace sph {

/// Links the points a, b (of n) with |x_a - x_b| <= factor * max(s_a, s_b). With `unlinked`
/// given, two points that are both flagged are not linked (e.g. two failed particles).
UnionFind link_points(std::size_t n, const double* x, const double* y, const double* z,
                      const double* s, double factor, const std::uint8_t* unlinked = nullptr);

} // namespace sph

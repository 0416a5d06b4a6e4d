// A relaxed, glass-like particle arrangement: the sites of a cubic lattice (same count, so the
// same volume and mass per particle), shaken at random and then moved down the gradient of
// their number density (a pair push that grows as pairs close) until it is nearly uniform, the particles kept half a spacing
// inside the body's surface. No row or plane of particles survives, so cracks find no lattice
// axis to run along (issue 29.4). docs/foam-model.md, "Particles of a body".
#pragma once
#include "common/geometry/lattice.hpp"

#include <cstdint>

namespace sph::geom {

struct GlassOptions {
  std::uint64_t seed = 1; ///< the shake's random stream
  double shake = 0.5;     ///< initial random displacement per axis, in [-shake, shake] dx
  int iterations = 100;   ///< relaxation sweeps
  double step = 0.2;      ///< sweep step as a fraction of dx (per unit push sum)
};

/// Relaxes the positions of `L` (filled as a cubic lattice) in place. The arrangement depends
/// only on the sites, the shape and the options (not on the thread count).
void relax_glass(BodyLattice& L, const ShapeSpec& s, const GlassOptions& o = {});

/// Diagnostics of an arrangement: for particles at least `depth` inside the surface, the
/// relative standard deviation of the kernel number density (cubic spline, h = 1.2 dx,
/// normalised by its mean) and the share of nearest-neighbour bonds within 5 degrees of a
/// frame axis (1 for a cubic lattice).
struct ArrangementStats {
  std::size_t interior = 0;
  double density_rsd = 0;
  double axis_bond_share = 0;
  double min_distance = 0; ///< smallest pair distance / dx over all particles
};
ArrangementStats arrangement_stats(const BodyLattice& L, const ShapeSpec& s, double depth);

} // namespace sph::geom

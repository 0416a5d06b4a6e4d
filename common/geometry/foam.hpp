// Cutting the pores out of a body's lattice (paper section 3), solving the density factor
// alpha of eq. 1 for a requested relative density, and the foam's structure report: density
// by particle count and by Monte Carlo over the pores, pore sizes, open-cell share,
// connectivity of the solid and wall resolution. docs/foam-model.md.
#pragma once
#include "common/geometry/lattice.hpp"
#include "common/geometry/pore_index.hpp"
#include "common/geometry/pores.hpp"
#include "common/parallel/comm.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace sph::geom {

/// Result of cutting the pores out of a lattice.
struct FoamCut {
  double alpha = 0;                  ///< density factor used (given or solved)
  bool solved = false;               ///< alpha solved from a target relative density
  std::optional<double> target;      ///< requested relative density
  std::vector<double> radii;         ///< pore radii at alpha (m), same order as PoreSet
  std::vector<std::uint8_t> removed; ///< per lattice site: 1 = inside a pore (removed)
  std::size_t total = 0, kept = 0;
  double density_count = 0; ///< kept / total
  int tree_passes = 0;      ///< full passes of the lattice through the kd-tree
};

/// Cuts the pores out of `L`: with a given alpha one exact pass; with a target density the
/// critical alpha of every site (the alpha below which it falls in a pore) is found in one
/// kd-tree pass, the count density is then a known step function of alpha, alpha is chosen
/// between two distinct critical values nearest the target, and the exact pass follows.
/// InputError naming `key` when the target cannot be met within `tolerance` (absolute).
FoamCut cut_foam(const BodyLattice& L, const PoreSet& P, const FoamParams& fp,
                 const std::string& key, double tolerance = 0.005);

/// cut_foam over a lattice walked in slabs (foamgen --stream): the same alpha, radii, counts and
/// errors as cut_foam of the whole lattice, `removed` left empty; holds one slab (and, for the
/// alpha solve, the order statistics near the target: a few 1e5 values) at a time. Each pass of
/// the lattice through the kd-tree refills the slabs: a solve takes two to five such passes
/// where cut_foam takes one, plus the exact cut (tree_passes counts them all).
/// Collective over `comm` when W walks one rank's share of the slabs (set_share): counts and
/// histograms are summed and the collected values gathered, so every rank gets the same cut.
FoamCut cut_foam_slabs(const SlabWalk& W, const PoreSet& P, const FoamParams& fp,
                       const std::string& key, double tolerance = 0.005, const Comm& comm = Comm());

/// The edge (in lattice steps) of the site cubes cut_foam queries the kd-tree with.
int pore_block_edge(const PoreSet& P, const BodyLattice& L);
/// removed[s] = 1 where site s of `slab` lies strictly inside a sphere of `idx` (the exact test
/// of cut_foam, with idx at the cut's radii).
void cut_slab(const BodyLattice& slab, const PoreIndex& idx, int edge,
              std::vector<std::uint8_t>& removed);

/// The lattice's sites grouped in cubes of `edge` x `edge` x `edge` index steps, for the
/// block queries of PoreIndex.
PointBlocks lattice_blocks(const BodyLattice& L, int edge);

struct FoamStatsOptions {
  std::uint64_t mc_samples = 400000; ///< Monte Carlo points for the void-volume estimate
  int histogram_bins = 12;
};

struct FoamStats {
  double density_count = 0;
  double density_mc = 0, density_mc_stderr = 0; ///< 1 - void volume / body volume (MC)
  std::uint64_t mc_samples = 0;
  std::size_t pores_in_body = 0;     ///< spheres that intersect the body
  std::size_t pores_cut_surface = 0; ///< of those, spheres crossing its surface
  double pore_d_mean = 0, pore_d_std = 0, pore_d_min = 0, pore_d_max = 0; ///< m (diameters)
  std::vector<double> hist_edges; ///< m, bins of the pore-diameter histogram
  std::vector<std::uint64_t> hist_counts;
  std::size_t void_sites = 0, solid_sites = 0;
  double open_share = 0;          ///< void sites connected to the outside / void sites
  std::size_t closed_voids = 0;   ///< void regions not connected to the outside
  double open_share_pores = 0;    ///< same from the sphere-overlap graph, by sphere volume
  double largest_piece_share = 0; ///< solid sites in the largest connected piece / solid
  std::size_t solid_pieces = 0;
  double wall_particles_median = 0; ///< median over solid sites of the fewest consecutive
                                    ///< solid sites through it along a lattice line
  double thin_wall_share = 0;       ///< solid sites in walls one particle thick
  bool holds_together = false;      ///< largest_piece_share >= 0.99
  /// Irregularity of the pore arrangement (pores whose centre lies in the body). Distances are
  /// in units of the pore pitch d. Nearest-neighbour distance of the pore centres: 1 for every
  /// pore of a regular lattice, spread out and shorter on average for a random arrangement.
  double nn_mean = 0, nn_cv = 0, nn_p05 = 0, nn_p50 = 0, nn_p95 = 0;
  /// Windows: the circle where two overlapping pores meet (radius a of the lens between the
  /// spheres), as a diameter 2a / d; per pore, how many windows it opens (coordination).
  std::size_t windows = 0;
  double window_mean = 0, window_cv = 0, window_p05 = 0, window_p95 = 0, windows_per_pore = 0;
  /// Void autocorrelation at a lag of one and of two pitches along the body's axes u, v, w
  /// (w: the shape's third axis, a plate's thickness): (P(void at x and at x + L e) - phi^2) /
  /// (phi - phi^2), by Monte Carlo inside the body. 1: the pores repeat exactly at that lag
  /// (straight pore columns; a staggered pattern repeats at two pitches); 0: no memory of it.
  std::array<double, 3> void_corr_pitch{}, void_corr_two_pitches{};
  std::vector<std::string> warnings;
  /// false for foam_pore_stats: the lattice fields (void and solid sites, open share, closed
  /// voids, solid pieces, walls, site_class) were not computed.
  bool lattice_stats = true;
  /// Per lattice site: 0 solid, 1 void connected to the outside, 2 closed void.
  std::vector<std::uint8_t> site_class;
};

FoamStats foam_stats(const BodyLattice& L, const ShapeSpec& s, const PoreSet& P, const FoamCut& cut,
                     const FoamParams& fp, const FoamStatsOptions& opt = {});

/// The statistics that need only the pores (densities by count and Monte Carlo, pores in the
/// body, sizes, irregularity, the pore-graph open share) without the lattice: a streamed
/// generation's report (lattice_stats = false).
FoamStats foam_pore_stats(const ShapeSpec& s, const PoreSet& P, const FoamCut& cut,
                          const FoamParams& fp, const FoamStatsOptions& opt = {});

/// Connected pieces of a site set on the lattice (neighbours within 1.01 dx): label per site
/// (-1 for sites not in the set) and the piece sizes. Exposed for tests.
struct Pieces {
  std::vector<std::int32_t> label;
  std::vector<std::uint64_t> size;
};
Pieces connected_pieces(const BodyLattice& L, const std::vector<std::uint8_t>& in_set);

} // namespace sph::geom

// foamgen's core: the scene's bodies turned into particles (lattice fill, foam pores, cuts
// between overlapping bodies) in one ParticleStore with the standard columns, plus a record
// of each body (lattice, pores, foam report) for the report, the VTK file and the picture; or
// the same particles slab by slab into a sink (foamgen --stream, docs/foam-model.md "At scale").
#pragma once
#include "common/core/particles.hpp"
#include "common/geometry/foam.hpp"
#include "common/geometry/lattice.hpp"
#include "common/parallel/comm.hpp"
#include "common/scene/scene.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace sph::geom {

struct BodyResult {
  std::string name;
  std::string material;
  int material_index = 0;
  double spacing = 0, smoothing_length = 0;
  double spacing_nominal = 0;      ///< before fit_spacing (= spacing without it)
  BodyLattice lattice;             ///< kept for foam bodies (picture), emptied otherwise
  std::size_t lattice_sites = 0;   ///< sites of the full (pore-free) lattice
  std::size_t particles = 0;       ///< particles written
  std::size_t removed_by_cuts = 0; ///< removed because another body cuts this one
  double mass = 0;                 ///< kg
  double volume = 0;               ///< m^3 analytic volume of the shape
  std::optional<FoamParams> foam;
  std::optional<PoreSet> pores;
  std::optional<FoamCut> cut;
  std::optional<FoamStats> stats;
  /// foam.model = "p-alpha": a full lattice at the foam's mean density rho0 / alpha0 (no pores
  /// cut; foam, pores and cut stay empty). 1 for every other body.
  double alpha0 = 1;
  double density = 0; ///< kg/m^3 the homogenised foam's mean density (alpha0 density = rho0)
  double seconds_lattice = 0, seconds_foam = 0, seconds_stats = 0;
};

struct GenerateOptions {
  bool foam_stats = true;
  FoamStatsOptions stats;
  double max_particles = 2.0e9; ///< InputError beyond this (estimated before filling)
};

struct Generation {
  ParticleStore store; ///< the particles; generate_streamed: the columns and metadata, no rows
  std::vector<BodyResult> bodies;
  std::vector<std::string> warnings;
  std::uint64_t count = 0; ///< particles made
  bool streamed = false;   ///< by generate_streamed (no lattice sites kept, no lattice stats)
  double seconds = 0;
};

/// generate_streamed's slabs: about this many index-box positions of a body's lattice at once.
struct StreamOptions {
  std::uint64_t slab_sites = 1000000;
  /// On several MPI ranks each walks its share of the slabs (all bodies' slabs in one sequence,
  /// split by sites, so a rank's particles are one range of the file's rows); the counts, the
  /// alpha solve and the checks are collective, so every rank gets the same bodies and errors.
  Comm comm;
};

/// Where generate_streamed puts the particles: `begin` once, with the file's columns and
/// metadata (no rows) and the total count, then `rows` for each slab's particles in file order
/// (the same columns; ids continue).
struct StreamSink {
  std::function<void(const ParticleStore& layout, std::uint64_t total)> begin;
  std::function<void(const ParticleStore& rows)> rows;
};

/// Makes the particles of every body of the scene, in scene order. Columns: id, x, y, z,
/// x0, y0, z0, vx, vy, vz, mass (rho0 * lattice volume per site), rho (rho0), e (0), h, vol0,
/// spacing, body, material, T (the body's temperature). meta.body_names follow the scene's
/// bodies, meta.material_names the scene's materials (map order). Bodies that overlap are an
/// InputError naming both unless one lists the other in `cuts` (then the cut body loses its
/// particles inside the cutter's shape).
Generation generate(const Scene& scene, const GenerateOptions& opt = {});

/// The particles of generate, the same rows in the same order with the same metadata, made
/// slab by slab (layers of each body's lattice along its third axis, StreamOptions) and handed
/// to `sink` without ever holding more than one slab: memory is one slab, the pores (foam
/// bodies: centres, sizes and the kd-tree) and a fixed overhead, whatever the particle count.
/// The lattice is walked several times (counting, the alpha solve, the cut, the rows). The
/// bodies' records hold no lattice sites; foam statistics are foam_pore_stats (no lattice
/// connectivity or walls). InputError (before `begin`) for what needs every site at once:
/// lattice = "glass". On several ranks (so.comm) `sink.rows` gets only this rank's rows, in
/// order, their ids not yet the file's (the caller renumbers: write_outputs_streamed).
Generation generate_streamed(const Scene& scene, const StreamSink& sink,
                             const StreamOptions& so = {}, const GenerateOptions& opt = {});

/// "<file>: body 'name'" for messages.
std::string body_key(const Scene& scene, const BodySpec& b);

} // namespace sph::geom

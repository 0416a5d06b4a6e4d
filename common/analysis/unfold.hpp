// States of runs with symmetry planes (run.symmetry) made whole for analysis and ParaView: each
// particle is joined by its mirror images, one per combination of the planes, so that every
// metric, picture and VTK file sees the complete problem, as if it had been run in full.
#pragma once
#include "common/core/particles.hpp"
#include "common/scene/scene.hpp"

#include <string>

namespace sph {

/// The particles and their mirror images across the planes of `run` (a copy of `ps` when it has
/// none). Positions, initial positions, reference positions and velocities are reflected, the
/// deviatoric stress components that mix a reflected and an unreflected axis change sign, all
/// other columns are copied; an image's id is its source's id with the plane combination in
/// bits 61-63.
ParticleStore unfold_symmetry(const ParticleStore& ps, const RunSpec& run);

/// The planes of the scene stored in the state (meta.scene_toml), when it has any.
bool stored_symmetry(const ParticleStore& ps, RunSpec& run);

/// read_particles, then unfold_symmetry with the state's own scene.
ParticleStore read_state(const std::string& path);

} // namespace sph

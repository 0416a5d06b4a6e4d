// foamgen's outputs beside the particle file: the resolved scene (<stem>.scene.toml), the
// foam report (<stem>.foam.json), the VTK file (<stem>.vtu) and a cross-section picture of the
// foam bodies (<stem>.section.png). All are staged under temporary names and renamed only
// when every one was written, so an error leaves nothing half-written.
#pragma once
#include "common/geometry/generate.hpp"
#include "common/geometry/section_image.hpp"

#include <optional>
#include <string>

namespace sph::geom {

struct OutputPaths {
  std::string particles, scene, report, vtu, png;
};
/// Paths next to the particle file: "out/particles.h5" -> "out/particles.scene.toml", ...
OutputPaths output_paths(const std::string& particle_file);

/// The foam report as JSON: every body (particles, mass, volume) and, for foam bodies, the
/// densities, pores, size histogram, open share, connectivity, wall resolution, warnings.
std::string foam_report_json(const Scene& scene, const Generation& g);
/// A short human summary for the terminal.
std::string foam_summary(const Generation& g);
/// The cross-section picture: per foam body (one row each) the sections normal to its 3rd
/// frame axis through its centre and half a pore pitch off it, and normal to its 2nd frame
/// axis half a pitch off the centre. Colours: solid grey, void open to the outside dark,
/// closed void red, outside white.
/// Returns false (and writes nothing) when the scene has no foam body.
/// The foam sections of every foam body (three panels per body, each captioned) under a title,
/// with a legend of the colours and a scale bar; nothing without foams.
std::optional<Image> section_picture(const Generation& g);
bool write_section_picture(const std::string& path, const Generation& g);

/// Writes all outputs (see above); the picture only when there is a foam body.
/// `producer` goes into the particle file's metadata.
OutputPaths write_outputs(const Scene& scene, Generation& g, const std::string& particle_file,
                          const std::string& producer);

/// foamgen --stream: generate_streamed into `g` with the particle file written slab by slab
/// (ParticleFileWriter), then the resolved scene and the report; no VTK file and no section
/// picture (they need every particle at once). Staged and renamed like write_outputs.
OutputPaths write_outputs_streamed(const Scene& scene, Generation& g,
                                   const std::string& particle_file, const std::string& producer,
                                   const StreamOptions& so, const GenerateOptions& opt = {});

} // namespace sph::geom

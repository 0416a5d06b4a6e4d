// foamgen SCENE.toml -o particles.h5: the scene's bodies as particles (lattices, foam pores),
// written as the HDF5 particle file with the resolved scene, a foam report (JSON), a VTK file
// and a cross-section picture beside it. Thin front end over common/geometry.
#include "common/cli/cli.hpp"
#include "common/core/error.hpp"
#include "common/geometry/generate.hpp"
#include "common/geometry/output.hpp"
#include "common/parallel/comm.hpp"
#include "common/scene/scene.hpp"

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <omp.h>
#include <sph/version.hpp>

int main(int argc, char** argv) {
  sph::MpiSession mpi(argc, argv); // only under mpirun / srun (docs/mpi.md, "foamgen at scale")
  const sph::Comm comm = sph::Comm::world();
  CLI::App app{"foamgen: turns a scene's bodies (spheres, boxes, cylinders, foams) into SPH "
               "particles.\nWrites OUTPUT (HDF5) and, beside it, <stem>.scene.toml (resolved "
               "scene), <stem>.foam.json (report), <stem>.vtu (ParaView) and "
               "<stem>.section.png (foam cross-sections).",
               "foamgen"};
  std::string scene_path, output = "particles.h5";
  std::vector<std::string> sets;
  bool quiet = false, stream = false;
  int threads = 0;
  std::uint64_t slab_sites = sph::geom::StreamOptions{}.slab_sites;
  app.add_option("SCENE", scene_path, "scene file (TOML)")->required();
  app.add_option("-o,--output", output, "particle file to write (default particles.h5)");
  app.add_flag("-q,--quiet", quiet, "print nothing but errors and warnings");
  app.add_flag("--stream", stream,
               "make the particles in slabs and write them to OUTPUT as they come: memory stays "
               "at one slab plus the pores, whatever the particle count (same file; no .vtu, no "
               "section picture, no lattice statistics in the report; docs/foam-model.md)");
  app.add_option("--slab-sites", slab_sites,
                 "with --stream: lattice positions per slab (default 1000000; at least one "
                 "row of the body's lattice)")
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", threads, "OpenMP threads; 0 = all cores (default)")
      ->check(CLI::NonNegativeNumber);
  sph::add_common_options(app, "foamgen", sets);
  if (int prc = sph::parse_cli(app, argc, argv); prc >= 0) return prc;
  if (threads > 0) omp_set_num_threads(threads);
  bool clean = false;
  const int rc = sph::run_tool("foamgen", [&]() {
    if (comm.distributed() && !stream)
      throw sph::InputError("foamgen on " + std::to_string(comm.size()) +
                            " MPI ranks: only --stream splits the work (each rank a range of "
                            "the slabs); add --stream or run one process");
    sph::Scene scene = sph::load_scene(scene_path, sets);
    const std::string producer = std::string("foamgen ") + SPH_VERSION;
    sph::geom::Generation g;
    sph::geom::OutputPaths paths;
    if (stream) {
      sph::geom::StreamOptions so;
      so.slab_sites = slab_sites;
      so.comm = comm;
      paths = sph::geom::write_outputs_streamed(scene, g, output, producer, so);
    } else {
      g = sph::geom::generate(scene);
      paths = sph::geom::write_outputs(scene, g, output, producer);
    }
    const bool lead = comm.rank() == 0;
    if (!quiet && lead) {
      std::printf("foamgen: scene '%s'\n%s", scene.name.c_str(),
                  sph::geom::foam_summary(g).c_str());
      std::string files = paths.particles + ", " + paths.scene + ", " + paths.report;
      for (const std::string* f : {&paths.vtu, &paths.png})
        if (!f->empty()) files += ", " + *f;
      std::printf("  wrote %s\n", files.c_str());
    }
    for (const auto& w : g.warnings)
      if (lead) std::fprintf(stderr, "foamgen: warning: %s\n", w.c_str());
    clean = true;
    return 0;
  });
  // An error on one rank leaves the others waiting in a collective call: end them all.
  if (!clean && comm.distributed()) comm.abort(rc);
  return rc;
}

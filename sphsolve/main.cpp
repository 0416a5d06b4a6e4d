// sphsolve: integrates a particle file from foamgen under the scene's physics.
#include "common/analysis/metrics.hpp"
#include "common/cli/cli.hpp"
#include "common/core/error.hpp"
#include "common/parallel/comm.hpp"
#include "common/run/run.hpp"
#include "common/scene/scene.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  // Line by line even into a pipe or a file (a case's `| tee log.sphsolve`): the run.stop probes'
  // lines are in the log as they happen, and a killed run's log keeps them.
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  sph::MpiSession mpi(argc, argv); // only under mpirun / srun (docs/mpi.md)
  const sph::Comm comm = sph::Comm::world();
  CLI::App app{"sphsolve: SPH solver for hypervelocity impact on metals and foams.\n"
               "sphsolve SCENE.toml PARTICLES.h5 -o RUN/ runs a new simulation; "
               "sphsolve SCENE.toml -o RUN/ --restart continues one.",
               "sphsolve"};
  std::string scene_path, particles, out = "run";
  std::vector<std::string> sets;
  sph::RunOptions opt;
  app.add_option("scene", scene_path, "scene file (TOML)")->required();
  app.add_option("particles", particles, "particle file from foamgen (HDF5)");
  app.add_option("-o,--output", out, "run directory (snapshots, checkpoints, log)")
      ->capture_default_str();
  app.add_option("--threads", opt.threads, "OpenMP threads per process; 0 = all cores (default)")
      ->check(CLI::NonNegativeNumber);
  auto* restart = app.add_flag("--restart", opt.restart,
                               "continue from the last checkpoint in the run directory");
  app.add_flag("--overwrite", opt.overwrite,
               "a new run into a directory that holds another run: remove that run's files "
               "(only those sphsolve writes) first; without it such a run is refused")
      ->excludes(restart);
  bool quiet = false;
  app.add_flag("-q,--quiet", quiet, "no progress line");
  sph::add_common_options(app, "sphsolve", sets);
  if (int rc = sph::parse_cli(app, argc, argv); rc >= 0) return rc;
  opt.comm = comm;
  bool clean = false;
  const int rc = sph::run_tool("sphsolve", [&] {
    sph::Scene scene = sph::load_scene(scene_path, sets);
    if (!opt.restart && particles.empty())
      throw sph::InputError("a particle file is required (or --restart)");
    opt.particles = particles;
    opt.out_dir = out;
    opt.progress = !quiet;
    // Settling metrics (run.stop, body.retire_when), measured as sphpost measures them.
    if (scene.run.stop) sph::check_settling_metric(scene, *scene.run.stop);
    for (const auto& b : scene.bodies)
      if (b.retire_when) sph::check_settling_metric(scene, *b.retire_when);
    opt.settle_metric = [&scene](const sph::ParticleStore& ps, const sph::StopSpec& st) {
      return sph::settling_metric(ps, scene, st);
    };
    opt.wall_state = [&scene](const sph::ParticleStore& ps, const sph::StopSpec& st) {
      const sph::WallOutcome w = sph::wall_outcome(ps, scene, st);
      return sph::RunOptions::WallState{w.perforated, w.at_rest, w.text()};
    };
    sph::RunSummary s = sph::run_simulation(scene, opt);
    clean = true;
    return s.interrupted ? 1 : 0;
  });
  // An error on one rank leaves the others waiting in a collective call: end them all.
  if (!clean && comm.distributed()) comm.abort(rc);
  return rc;
}

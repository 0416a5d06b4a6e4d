#include "common/run/run.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/fileutil.hpp"
#include "common/core/progress.hpp"
#include "common/io/h5file.hpp"
#include "common/physics/solver.hpp"
#include "common/scene/geometry_record.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <omp.h>
#include <optional>
#include <sstream>

namespace sph {

namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int s) {
  g_signal.store(s);
}

std::string csv_header() {
  return "step,time,dt,dt_limiter,n_particles,n_active,mass,px,py,pz,e_kin,e_int,e_total,"
         "removed_count,removed_mass,removed_e_kin,removed_e_int,v_max\n";
}

std::string csv_row(const Diagnostics& d) {
  char b[512];
  std::snprintf(b, sizeof b,
                "%lld,%.17g,%.17g,%s,%llu,%llu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%llu,"
                "%.17g,%.17g,%.17g,%.17g\n",
                (long long)d.step, d.time, d.dt, d.dt_limiter.c_str(), (unsigned long long)d.n,
                (unsigned long long)d.n_active, d.mass, d.px, d.py, d.pz, d.e_kin, d.e_int,
                d.e_total(), (unsigned long long)d.removed_count, d.removed_mass, d.removed_e_kin,
                d.removed_e_int, d.v_max);
  return b;
}

// Keeps the header and the rows up to `step` (a restart continues the log exactly). A row cut
// short (by a full disk or a kill during the write) has fewer fields than the header: dropped.
void truncate_csv(const std::string& path, std::int64_t step) {
  std::ifstream in(path);
  std::string line, out;
  bool first = true;
  std::ptrdiff_t fields = 0;
  while (std::getline(in, line)) {
    if (first) {
      out += line + "\n";
      fields = std::count(line.begin(), line.end(), ',');
      first = false;
      continue;
    }
    if (line.empty() || std::count(line.begin(), line.end(), ',') != fields) continue;
    long long s = std::atoll(line.c_str());
    if (s <= step) out += line + "\n";
  }
  if (first) out = csv_header();
  write_text_atomic(path, out);
}

// Whether the solver's store holds its own particles only (one process, no mirror images),
// so that it can be written or measured as it is; otherwise gather() (collective with MPI)
// gives the state one process would write.
bool store_is_state(const Solver& s) {
  return !s.comm().distributed() && s.particles().size() == s.owned_count();
}

// Wall time of reading the input (or checkpoint) and of writing the states (snapshots,
// checkpoints, final state) in this process: the I/O figures of docs/mpi-scaling.md.
struct IoTimes {
  double read = 0, write = 0;
  long files = 0;
};

// Writes the solver's state as one process would: as it is on one process, or, on several ranks,
// each rank its share of one process's row order (no rank holds all particles; docs/mpi.md).
void write_state(const Solver& s, const std::string& path, unsigned mask, IoTimes& io) {
  const auto t0 = std::chrono::steady_clock::now();
  struct Count { // counted also when the write throws (the run ends then anyway)
    std::chrono::steady_clock::time_point t0;
    IoTimes& io;
    ~Count() {
      io.write += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++io.files;
    }
  } count{t0, io};
  if (store_is_state(s)) {
    write_particles(path, s.particles(), mask);
  } else if (s.comm().distributed()) {
    std::uint64_t first = 0, total = 0;
    const ParticleStore share = s.output_share(first, total);
    write_particles_parts(path, share, first, total, s.comm(), mask);
  } else { // one process with mirror images: gather() keeps the particles, not the images
    write_particles(path, s.gather(), mask);
  }
}

// Writes the state with p, c and T evaluated at the end-of-step (rho, e), leaving the
// solver's own values (used by the next step) untouched.
void write_output(Solver& s, const std::string& path, IoTimes& io) {
  ParticleStore& ps = s.particles();
  const std::uint64_t n = ps.size();
  const char* cols[3] = {col::p, col::cs, col::temperature};
  std::vector<double> keep[3];
  for (int k = 0; k < 3; ++k)
    keep[k].assign(ps.f64(cols[k]), ps.f64(cols[k]) + n);
  // Snapshots and final states carry no restart bookkeeping (solver.*, run.*): it belongs to
  // the checkpoint, and here it would be whatever the last checkpoint left, which differs
  // between a run and the same run restarted.
  auto attrs = ps.meta.attrs;
  std::erase_if(ps.meta.attrs, [](const auto& kv) {
    return kv.first.rfind("solver.", 0) == 0 || kv.first.rfind("run.", 0) == 0;
  });
  struct Restore { // the solver's own p, c, T and attributes come back, even if the write throws
    ParticleStore& ps;
    const char* const* cols;
    std::vector<double>* keep;
    std::map<std::string, double>& saved;
    ~Restore() {
      for (int k = 0; k < 3; ++k)
        std::copy(keep[k].begin(), keep[k].end(), ps.f64(cols[k]));
      ps.meta.attrs = std::move(saved);
    }
  } restore{ps, cols, keep, attrs};
  s.refresh_output_fields();
  ps.meta.time = s.time();
  ps.meta.step = s.step_count();
  write_state(s, path, kWrite, io);
}

std::string snap_name(const std::string& dir, long long k) {
  char b[32];
  std::snprintf(b, sizeof b, "snap_%06lld.h5", k);
  return dir + "/" + b;
}

// "3 snapshots, checkpoint.h5, final.h5" for a message.
std::string describe_run_files(const std::vector<std::string>& files) {
  std::size_t snaps = 0;
  std::string others;
  for (const auto& f : files) {
    if (f.rfind("snap_", 0) == 0 && f.find(".tmp.") == std::string::npos)
      ++snaps;
    else
      others += (others.empty() ? "" : ", ") + f;
  }
  std::string out;
  if (snaps) out = std::to_string(snaps) + (snaps == 1 ? " snapshot" : " snapshots");
  if (!others.empty()) out += (out.empty() ? "" : ", ") + others;
  return out;
}

// Particles made from another scene (another spacing, speed, plate, body names) would run
// without complaint and answer another question: refused, naming what differs. A file written
// before foamgen kept the record can only be warned about.
void check_particles_match(const Scene& scene, const ParticleMeta& meta, const std::string& path,
                           bool print) {
  const std::string scene_name = scene.source_file.empty() ? "the scene" : scene.source_file;
  if (meta.geometry.empty()) {
    if (print)
      std::fprintf(stderr,
                   "sphsolve: warning: particle file '%s' has no record of the scene it was made "
                   "from (an older foamgen wrote it): not checked against %s\n",
                   path.c_str(), scene_name.c_str());
    return;
  }
  const auto diff = geometry_differences(meta.geometry, geometry_record(scene));
  if (diff.empty()) return;
  std::string msg = "particle file '" + path + "' was made from another scene than " + scene_name +
                    " with its --set options: ";
  const std::size_t shown = std::min<std::size_t>(diff.size(), 12);
  for (std::size_t k = 0; k < shown; ++k)
    msg += (k ? "; " : "") + diff[k];
  if (diff.size() > shown) msg += "; and " + std::to_string(diff.size() - shown) + " more";
  msg += ". Remake the particles with foamgen from this scene and the same --set options (run, "
         "physics and post keys may differ)";
  throw InputError(msg);
}

} // namespace

bool is_run_file(const std::string& name_in) {
  std::string name = name_in;
  // The temporary of an atomic write: "<name>.tmp.<pid>" (common/core/fileutil.hpp).
  if (auto k = name.rfind(".tmp."); k != std::string::npos && k + 5 < name.size() &&
                                    std::all_of(name.begin() + std::ptrdiff_t(k + 5), name.end(),
                                                [](unsigned char c) { return std::isdigit(c); }))
    name.resize(k);
  if (name == "checkpoint.h5" || name == "final.h5" || name == "diagnostics.csv" ||
      name == "scene.resolved.toml")
    return true;
  auto ends_h5 = [&](std::size_t prefix) {
    return name.size() > prefix + 3 && name.compare(name.size() - 3, 3, ".h5") == 0;
  };
  if (name.rfind("snap_", 0) == 0 && ends_h5(5))
    return std::all_of(name.begin() + 5, name.end() - 3,
                       [](unsigned char c) { return std::isdigit(c); });
  if (name == "failed_state.h5") return true;
  if (name.rfind("failed_state_rank", 0) == 0 && ends_h5(17))
    return std::all_of(name.begin() + 17, name.end() - 3,
                       [](unsigned char c) { return std::isdigit(c); });
  return name.rfind("retired_", 0) == 0 && ends_h5(8);
}

std::vector<std::string> run_files(const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) && is_run_file(name)) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

namespace {
/// The sampling state of a settling metric (run.stop, body.retire_when): the next sample time
/// and the last value, kept in a checkpoint under two attribute names.
struct Settling {
  double next = 0, last = NAN;
  Settling(const StopSpec& w, const std::map<std::string, double>& attrs, bool restart,
           const std::string& next_key, const std::string& last_key)
      : next(std::max(w.after, w.every)) {
    if (!restart) return;
    if (auto it = attrs.find(next_key); it != attrs.end()) next = it->second;
    if (auto it = attrs.find(last_key); it != attrs.end()) last = it->second;
  }
  /// Takes the sample v at time t (due: t >= next): moves `next` past t and tells whether the
  /// metric has settled (within `tolerance` of the previous sample).
  bool sample(const StopSpec& w, double t, double v) {
    while (next <= t)
      next += w.every;
    const bool settled =
        !std::isnan(last) && std::isfinite(v) && v > 0 && std::fabs(v - last) <= w.tolerance * v;
    last = v;
    return settled;
  }
  void save(std::map<std::string, double>& attrs, const std::string& next_key,
            const std::string& last_key) const {
    attrs[next_key] = next;
    if (!std::isnan(last)) attrs[last_key] = last;
  }
};
} // namespace

namespace {

// The files of a run that a new run would find in its directory: refused unless --overwrite
// (which removes them, once the input has been checked), so two runs never mix in one directory.
std::vector<std::string> old_run_files(const RunOptions& opt) {
  if (opt.restart) return {};
  std::vector<std::string> old_run = run_files(opt.out_dir);
  if (!old_run.empty() && !opt.overwrite)
    throw InputError("run directory '" + opt.out_dir + "' already holds a run (" +
                     describe_run_files(old_run) +
                     "): continue it with --restart, or replace it with --overwrite (removes "
                     "those files first), or choose another -o directory");
  return old_run;
}

// This rank's share of the particle file, or of the checkpoint with --restart, checked against
// the scene; the time it took goes to io.read.
ParticleStore read_input(const Scene& scene, const RunOptions& opt, const std::string& ckpt,
                         IoTimes& io) {
  const auto read0 = std::chrono::steady_clock::now();
  const Comm& comm = opt.comm;
  ParticleStore ps;
  if (opt.restart) {
    if (!std::filesystem::exists(ckpt))
      throw InputError("--restart: no checkpoint '" + ckpt + "' to continue from");
    ps = read_particles_share(ckpt, comm);
    if (!ps.meta.attrs.count("solver.restart"))
      throw InputError("'" + ckpt + "' is not a sphsolve checkpoint (no solver state)");
    if (!ps.has(col::rl))
      throw InputError("'" + ckpt +
                       "' lacks the column 'rl' (list radii): it was written by an "
                       "older sphsolve; start the run again from its particle file");
  } else {
    ps = read_particles_share(opt.particles, comm);
    // A fresh run starts with no restart bookkeeping; foamgen's porous.alpha0.<body> (a
    // homogenised foam's initial distension) stays.
    std::erase_if(ps.meta.attrs,
                  [](const auto& kv) { return kv.first.rfind(col::kPorousAlpha0Attr, 0) != 0; });
    check_particles_match(scene, ps.meta, opt.particles, comm.rank() == 0);
    ps.meta.geometry.clear(); // foamgen's record; sphsolve's files carry the whole scene
  }
  io.read = std::chrono::duration<double>(std::chrono::steady_clock::now() - read0).count();
  return ps;
}

// SIGINT and SIGTERM set g_signal while a run steps; the previous handlers come back after.
struct SignalScope {
  using Handler = void (*)(int);
  Handler old_int, old_term;
  SignalScope()
      : old_int(std::signal(SIGINT, on_signal)), old_term(std::signal(SIGTERM, on_signal)) {
    g_signal.store(0);
  }
  ~SignalScope() {
    std::signal(SIGINT, old_int);
    std::signal(SIGTERM, old_term);
  }
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;
};

// One run of run_simulation: the solver, the run directory's files and the schedule of
// snapshots, checkpoints, probes (run.stop, body.retire_when) and retirements.
class RunDriver {
public:
  RunDriver(const Scene& scene, const RunOptions& opt);
  RunSummary run();

private:
  void restore_schedule(const ParticleMeta& meta);
  void open_outputs(const std::vector<std::string>& old_run, const std::string& resolved);
  void log_row(const Diagnostics& d) {
    if (root_) csvf_ << csv_row(d);
  }
  void flush_csv();
  void write_checkpoint();
  template <class R, class F> R measure(F&& f);
  bool probe(Settling& st, const StopSpec& w, const char* settled_note);
  bool probe_wall(Settling& st, const StopSpec& w);
  void emit_snapshot();
  void step_or_save_failed();
  void retire_due_bodies();
  bool stop_due();
  bool checkpoint_due(std::chrono::steady_clock::time_point& last_ckpt_wall);
  void finish(std::chrono::steady_clock::time_point t0, std::int64_t step0);
  void report() const;

  const Scene& scene_;
  const RunOptions& opt_;
  const Comm& comm_;
  const bool root_;
  const std::string ckpt_, csv_;
  const double t_end_;
  const bool snaps_;
  IoTimes io_;
  long long snap_index_ = 0;
  double next_snap_ = 0, next_ckpt_ = 0;
  std::optional<Settling> stop_probe_;
  std::vector<int> retired_;
  std::vector<std::optional<Settling>> retire_probe_;
  std::optional<Solver> solver_;
  std::ofstream csvf_;
  std::int64_t last_snap_step_ = -1; // the step of the last snapshot written by this process
  double psteps_ = 0, ghost_steps_ = 0;
  RunSummary sum_;
};

RunDriver::RunDriver(const Scene& scene, const RunOptions& opt)
    : scene_(scene), opt_(opt), comm_(opt.comm), root_(opt.comm.rank() == 0),
      ckpt_(opt.out_dir + "/checkpoint.h5"), csv_(opt.out_dir + "/diagnostics.csv"),
      t_end_(scene.run.end_time), snaps_(scene.run.snapshot_interval > 0) {
  const std::vector<std::string> old_run = old_run_files(opt);
  ParticleStore ps = read_input(scene, opt, ckpt_, io_);
  // On several ranks each has read a contiguous range of the file's rows (read_particles_share);
  // the solver then moves every particle to the rank owning its region.
  restore_schedule(ps.meta);
  ps.meta.scene_toml = scene.resolved_toml();
  ps.meta.producer = "sphsolve";
  const std::string resolved = ps.meta.scene_toml;
  // The solver checks the particles against the scene; only then is anything written, so bad
  // input leaves no run directory behind.
  solver_.emplace(scene, std::move(ps), comm_);
  open_outputs(old_run, resolved);
}

// The schedule kept in a checkpoint (snapshot index, next snapshot and checkpoint times, the
// probes' sampling, retired bodies), or a fresh run's.
void RunDriver::restore_schedule(const ParticleMeta& meta) {
  const bool restart = opt_.restart;
  const auto& A0 = meta.attrs;
  auto at = [&A0](const std::string& k) {
    const auto it = A0.find(k);
    return it == A0.end() ? 0.0 : it->second;
  };
  snap_index_ = restart ? (long long)at("run.snapshot_index") : 0;
  next_snap_ = restart ? at("run.next_snapshot") : 0.0;
  next_ckpt_ = restart ? at("run.next_checkpoint") : scene_.run.checkpoint_interval;
  if (scene_.run.stop)
    stop_probe_.emplace(*scene_.run.stop, A0, restart, "run.next_probe", "run.last_probe");
  retired_.assign(meta.body_names.size(), 0);
  for (std::size_t b = 0; b < retired_.size(); ++b)
    retired_[b] = A0.count("run.retired." + meta.body_names[b]) ? 1 : 0;
  // body.retire_when: per body, the sampling of its metric.
  retire_probe_.resize(retired_.size());
  for (std::size_t b = 0; b < retired_.size(); ++b) {
    const int bi = scene_.body_index(meta.body_names[b]);
    if (bi < 0 || !scene_.bodies[bi].retire_when) continue;
    const std::string& k = meta.body_names[b];
    retire_probe_[b].emplace(*scene_.bodies[bi].retire_when, A0, restart, "run.retire_next." + k,
                             "run.retire_last." + k);
  }
}

// Rank 0: the old run's files removed (--overwrite), the directory, the resolved scene and the
// diagnostics log (cut back to the checkpoint's step on a restart) opened for appending.
void RunDriver::open_outputs(const std::vector<std::string>& old_run, const std::string& resolved) {
  if (!root_) return;
  for (const auto& f : old_run) { // --overwrite: the old run goes, other files stay
    std::error_code ec;
    std::filesystem::remove(std::filesystem::path(opt_.out_dir) / f, ec);
    if (ec)
      throw RuntimeFailure("--overwrite: cannot remove '" + opt_.out_dir + "/" + f +
                           "': " + ec.message());
  }
  make_dirs(opt_.out_dir);
  write_text_atomic(opt_.out_dir + "/scene.resolved.toml", resolved);
  if (opt_.restart) {
    truncate_csv(csv_, solver_->step_count());
  } else {
    write_text_atomic(csv_, csv_header());
  }
  csvf_.open(csv_, std::ios::app);
  if (!csvf_) throw RuntimeFailure("cannot append to '" + csv_ + "'");
}

// The log must be complete on disk before a checkpoint refers to it (a full disk shows here).
void RunDriver::flush_csv() {
  if (!root_) return;
  csvf_.flush();
  if (!csvf_)
    throw RuntimeFailure("cannot write '" + csv_ + "': " + std::strerror(errno ? errno : EIO));
}

void RunDriver::write_checkpoint() {
  Solver& solver = *solver_;
  solver.store_restart_attrs();
  auto& A = solver.particles().meta.attrs;
  A["run.snapshot_index"] = double(snap_index_);
  A["run.next_snapshot"] = next_snap_;
  A["run.next_checkpoint"] = next_ckpt_;
  if (stop_probe_) stop_probe_->save(A, "run.next_probe", "run.last_probe");
  for (std::size_t b = 0; b < retired_.size(); ++b) {
    const std::string& k = solver.particles().meta.body_names[b];
    if (retired_[b]) A["run.retired." + k] = 1;
    if (retire_probe_[b]) retire_probe_[b]->save(A, "run.retire_next." + k, "run.retire_last." + k);
  }
  flush_csv();
  write_state(solver, ckpt_, kWrite | kCheckpoint, io_);
  A.erase("solver.restart");
}

// f(state) of the state one process holds: on rank 0 from the gathered state with several
// ranks (broadcast to every rank by the caller), without the mirror images with symmetry planes.
// R is the result; with several ranks only rank 0's is meaningful.
template <class R, class F> R RunDriver::measure(F&& f) {
  const Solver& solver = *solver_;
  if (comm_.distributed()) {
    ParticleStore all = solver.gather();
    return root_ ? f(all) : R{};
  }
  if (store_is_state(solver)) return f(solver.particles());
  return f(solver.gather());
}

// Samples the metric w of the state; prints the sample; whether it has settled. Every rank gets
// the value.
bool RunDriver::probe(Settling& st, const StopSpec& w, const char* settled_note) {
  double v = measure<double>([&](const ParticleStore& ps) { return opt_.settle_metric(ps, w); });
  if (comm_.distributed()) comm_.broadcast(&v, sizeof v);
  const bool settled = st.sample(w, solver_->time(), v);
  if (opt_.verbose && root_)
    std::printf("sphsolve: t = %.4g us: %s of %s = %.6g mm%s\n", solver_->time() * 1e6,
                w.metric.c_str(), w.body.c_str(), v * 1e3, settled ? settled_note : "");
  return settled;
}

// run.stop metric "perforation": the wall's state at a sample; the run ends when it is
// perforated, or at rest at two successive samples (one could fall on a turning point of the
// wall's vibration). `last` of the sampling state holds whether the previous one was at rest.
bool RunDriver::probe_wall(Settling& st, const StopSpec& w) {
  RunOptions::WallState ws = measure<RunOptions::WallState>(
      [&](const ParticleStore& ps) { return opt_.wall_state(ps, w); });
  if (comm_.distributed()) {
    double f[2] = {ws.perforated ? 1.0 : 0.0, ws.at_rest ? 1.0 : 0.0};
    comm_.broadcast(f, sizeof f);
    ws.perforated = f[0] != 0, ws.at_rest = f[1] != 0;
  }
  const double t = solver_->time();
  const bool rest_before = st.last == 1.0;
  while (st.next <= t)
    st.next += w.every;
  st.last = ws.at_rest ? 1.0 : 0.0;
  std::string why;
  if (ws.perforated)
    why = "perforated";
  else if (ws.at_rest && rest_before)
    why = "not perforated, at rest at two successive samples";
  if (opt_.verbose && root_)
    std::printf("sphsolve: t = %.4g us: %s: %s%s\n", t * 1e6, w.body.c_str(), ws.text.c_str(),
                why.empty() ? "" : (" (" + why + ": ending the run)").c_str());
  if (!why.empty()) {
    char b[64];
    std::snprintf(b, sizeof b, " at t = %.4g us", t * 1e6);
    sum_.stop_reason = why + b;
  }
  return !why.empty();
}

void RunDriver::emit_snapshot() {
  write_output(*solver_, snap_name(opt_.out_dir, snap_index_), io_);
  last_snap_step_ = solver_->step_count();
  ++snap_index_;
  next_snap_ = snaps_ ? next_snap_ + scene_.run.snapshot_interval : 2 * t_end_ + 1;
}

// One step; a step that fails leaves the state it failed in (failed_state*.h5) and the last
// log row before the error goes on.
void RunDriver::step_or_save_failed() {
  Solver& solver = *solver_;
  try {
    const auto s0 = std::chrono::steady_clock::now();
    solver.step();
    sum_.step_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
  } catch (const RuntimeFailure&) {
    try {
      if (comm_.distributed()) { // this rank's own particles; no collective call here
        ParticleStore mine = solver.particles();
        std::vector<std::uint8_t> own(mine.size(), 0);
        std::fill(own.begin(), own.begin() + std::ptrdiff_t(solver.owned_count()), 1);
        mine.keep(own);
        write_particles(opt_.out_dir + "/failed_state_rank" + std::to_string(comm_.rank()) + ".h5",
                        mine, kWrite);
      } else if (store_is_state(solver)) {
        write_particles(opt_.out_dir + "/failed_state.h5", solver.particles(), kWrite);
      } else { // one process with mirror images: gather() is local here
        write_particles(opt_.out_dir + "/failed_state.h5", solver.gather(), kWrite);
      }
    } catch (...) {
    }
    if (!comm_.distributed()) log_row(solver.diagnostics());
    throw;
  }
}

// Stages: retire bodies whose time has come or whose metric has settled.
void RunDriver::retire_due_bodies() {
  Solver& solver = *solver_;
  for (std::size_t b = 0; b < retired_.size(); ++b) {
    const int bi = scene_.body_index(solver.particles().meta.body_names[b]);
    if (retired_[b] || bi < 0) continue;
    const BodySpec& body = scene_.bodies[bi];
    bool due = body.retire_time && solver.time() >= *body.retire_time;
    if (!due && retire_probe_[b] && opt_.settle_metric && solver.time() >= retire_probe_[b]->next)
      due = probe(*retire_probe_[b], *body.retire_when, " (settled: retiring the body)");
    if (!due) continue;
    std::uint64_t debris = 0;
    ParticleStore gone = solver.retire_body(int(b), &debris);
    if (opt_.verbose && root_)
      std::printf("sphsolve: t = %.4g us: %s retired (%llu particles, its main piece); %llu "
                  "detached particles stay in the run as debris\n",
                  solver.time() * 1e6, body.name.c_str(), (unsigned long long)gone.size(),
                  (unsigned long long)debris);
    if (root_) write_particles(opt_.out_dir + "/retired_" + body.name + ".h5", gone, kWrite);
    retired_[b] = 1;
  }
}

// Whether run.stop ends the run at this step (its probe due and its outcome known).
bool RunDriver::stop_due() {
  const auto& stop = scene_.run.stop;
  if (!stop_probe_ || solver_->time() < stop_probe_->next) return false;
  const bool done =
      stop->metric == "perforation"
          ? opt_.wall_state && probe_wall(*stop_probe_, *stop)
          : opt_.settle_metric && probe(*stop_probe_, *stop, " (settled: ending the run)");
  if (done) {
    sum_.settled = true;
    if (sum_.stop_reason.empty()) sum_.stop_reason = "settled";
  }
  return done;
}

// A checkpoint when one is due (simulated-time interval, wall clock) or a signal came; whether
// a signal ends the run (every rank takes the same decision).
bool RunDriver::checkpoint_due(std::chrono::steady_clock::time_point& last_ckpt_wall) {
  const double t = solver_->time();
  auto now = std::chrono::steady_clock::now();
  bool wall_due =
      std::chrono::duration<double>(now - last_ckpt_wall).count() >= scene_.run.checkpoint_wall;
  int signal_seen = g_signal.load();
  if (comm_.distributed()) {
    double f[2] = {wall_due ? 1.0 : 0.0, double(signal_seen)};
    comm_.allreduce(f, 2, Comm::Op::max);
    wall_due = f[0] != 0, signal_seen = int(f[1]);
  }
  const bool sim_due = scene_.run.checkpoint_interval > 0 && t >= next_ckpt_;
  if (sim_due)
    while (next_ckpt_ <= t)
      next_ckpt_ += scene_.run.checkpoint_interval;
  if ((sim_due || wall_due) && t < t_end_) {
    write_checkpoint();
    last_ckpt_wall = now;
  }
  if (!signal_seen) return false;
  write_checkpoint();
  sum_.interrupted = true;
  if (root_)
    std::fprintf(stderr, "\nsphsolve: signal %d: checkpoint written to %s at step %lld\n",
                 signal_seen, ckpt_.c_str(), (long long)solver_->step_count());
  return true;
}

RunSummary RunDriver::run() {
  Solver& solver = *solver_;
  SignalScope signals;
  Progress progress("sphsolve", t_end_, opt_.progress && root_, "us", 1e6);
  const auto t0 = std::chrono::steady_clock::now();
  auto last_ckpt_wall = t0;
  const std::int64_t step0 = solver.step_count();
  const int diag_every = 10;
  if (!opt_.restart) {
    emit_snapshot(); // the initial state is snapshot 0
    next_snap_ = snaps_ ? scene_.run.snapshot_interval : 2 * t_end_ + 1;
  }
  while (solver.time() < t_end_ && solver.step_count() < scene_.run.max_steps) {
    step_or_save_failed();
    psteps_ += double(solver.global_count());
    ghost_steps_ += double(solver.ghost_count());
    if ((solver.step_count() % diag_every) == 0 || solver.time() >= t_end_)
      log_row(solver.diagnostics());
    retire_due_bodies();
    if (solver.time() >= next_snap_ && solver.time() < t_end_) emit_snapshot();
    if (stop_due()) break;
    if (checkpoint_due(last_ckpt_wall)) break;
    if (progress.active()) {
      char extra[160];
      std::snprintf(extra, sizeof extra, "dt %.3g ns (%s)  active %.0f%%", solver.last_dt() * 1e9,
                    solver.dt_limiter().c_str(),
                    100.0 * double(solver.active_count()) / double(solver.global_count()));
      progress.update(solver.step_count(), solver.time(), extra);
    }
  }
  finish(t0, step0);
  progress.finish();
  report();
  return sum_;
}

// The summary's figures; the last snapshot, the final state and the last checkpoint unless a
// signal ended the run.
void RunDriver::finish(std::chrono::steady_clock::time_point t0, std::int64_t step0) {
  Solver& solver = *solver_;
  flush_csv();
  const auto t1 = std::chrono::steady_clock::now();
  sum_.wall_seconds = std::chrono::duration<double>(t1 - t0).count();
  sum_.steps = solver.step_count() - step0;
  sum_.time = solver.time();
  sum_.particles = solver.global_count();
  sum_.particle_steps_per_second = sum_.wall_seconds > 0 ? psteps_ / sum_.wall_seconds : 0;
  if (sum_.interrupted) return;
  // The last state is a snapshot too, unless the last step wrote one already (a run that ends
  // by run.stop or run.max_steps on a snapshot time).
  if (snaps_ && last_snap_step_ != solver.step_count())
    write_output(solver, snap_name(opt_.out_dir, snap_index_), io_);
  write_output(solver, opt_.out_dir + "/final.h5", io_);
  write_checkpoint();
}

// The summary lines (rank 0) and, with several ranks, the communication share (docs/mpi.md).
void RunDriver::report() const {
  const Solver& solver = *solver_;
  const Diagnostics d = solver.diagnostics();
  const double pair_evals = comm_.sum(double(solver.pair_evaluations()));
  const double ev = comm_.sum(solver.evaluated_particle_steps());
  const double bw = comm_.sum(solver.binned_particle_steps());
  if (opt_.verbose && root_) {
    std::printf("sphsolve: %s at t = %.6g us after %lld steps (%lld this run) in %.1f s: "
                "%.3g particle-steps/s, %llu particles, %.3g pair evaluations, %llu list "
                "rebuilds; stepping %.2f s, %.3g particle-steps/s\n",
                sum_.interrupted ? "interrupted"
                : sum_.settled   ? ("stopped by run.stop (" + sum_.stop_reason + ")").c_str()
                                 : "finished",
                sum_.time * 1e6, (long long)solver.step_count(), (long long)sum_.steps,
                sum_.wall_seconds, sum_.particle_steps_per_second,
                (unsigned long long)sum_.particles, pair_evals,
                (unsigned long long)solver.list_rebuilds(), sum_.step_seconds,
                sum_.step_seconds > 0 ? psteps_ / sum_.step_seconds : 0.0);
    std::printf("sphsolve: mass %.9g kg, momentum (%.6g, %.6g, %.6g) kg m/s, energy kin %.6g J "
                "int %.6g J total %.9g J; removed %llu particles\n",
                d.mass, d.px, d.py, d.pz, d.e_kin, d.e_int, d.e_total(),
                (unsigned long long)d.removed_count);
    if (ev > 0)
      std::printf("sphsolve: time bins: %.4g particle evaluations this run; power-of-two time "
                  "bins (each particle at its own step, no neighbour limiter) would need %.4g "
                  "(%.1f %%)\n",
                  ev, bw, 100.0 * bw / ev);
    std::printf("sphsolve: files: input read in %.3g s; %ld states written in %.3g s (%.3g s "
                "each%s)\n",
                io_.read, io_.files, io_.write, io_.files ? io_.write / io_.files : 0.0,
                !comm_.distributed()     ? ""
                : writes_through_mpiio() ? "; the ranks at once, MPI-IO"
                                         : "; the ranks in turn");
  }
  if (!comm_.distributed()) return;
  double c[6] = {comm_.stats().seconds,
                 comm_.stats().seconds,
                 double(comm_.stats().bytes),
                 double(comm_.stats().messages),
                 double(comm_.stats().reductions),
                 ghost_steps_};
  comm_.allreduce(c, 1, Comm::Op::min);
  comm_.allreduce(c + 1, 1, Comm::Op::max);
  comm_.allreduce(c + 2, 4, Comm::Op::sum);
  const double rs = double(std::max<std::int64_t>(sum_.steps, 1)) * comm_.size();
  if (opt_.verbose && root_)
    std::printf("sphsolve: %d ranks: communication %.3g-%.3g s per rank (%.1f-%.1f %% of the "
                "run), %.4g MB in %.0f messages; per rank and step: %.0f bytes, %.2f messages, "
                "%.2f collectives, %.0f ghosts\n",
                comm_.size(), c[0], c[1], 100.0 * c[0] / sum_.wall_seconds,
                100.0 * c[1] / sum_.wall_seconds, c[2] / 1e6, c[3], c[2] / rs, c[3] / rs, c[4] / rs,
                c[5] / rs);
}

} // namespace

RunSummary run_simulation(const Scene& scene, const RunOptions& opt) {
  require_run_control(scene, "sphsolve");
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  RunDriver driver(scene, opt);
  return driver.run();
}

} // namespace sph

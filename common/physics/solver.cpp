// Construction of the SPH solver (solver.hpp): the particle file checked against the scene, the
// materials and body interactions resolved, the solver's columns added and bound to the raw
// pointers of the hot loops. The rest of the solver: integrator.cpp (the step), pair_loops.cpp
// and pair/ (the pair loops), lists.cpp (neighbour lists), checkpoint.cpp (restart), stages.cpp
// (dormant and retired bodies), diagnostics.cpp, distributed.cpp (MPI), symmetry.cpp.
#include "common/physics/solver.hpp"
#include "common/physics/solver_columns.hpp"
#include "common/physics/solver_ptrs.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <tuple>
#include <unistd.h>

namespace sph {

bool any_porous(const Scene& sc) {
  for (const BodySpec& b : sc.bodies)
    if (b.foam && b.foam->model != "resolved") return true;
  return false;
}

bool needed(Need n, const Scene& sc) {
  switch (n) {
  case Need::always:
    return true;
  case Need::strength:
    return sc.physics.strength;
  case Need::strength_friction:
    return sc.physics.strength && sc.run.any_wall_friction();
  case Need::failure:
    return sc.physics.failure;
  case Need::variable_h:
    return sc.physics.variable_h;
  case Need::xsph:
    return bool(sc.physics.xsph);
  case Need::friction:
    return sc.run.any_wall_friction();
  case Need::balsara:
    return sc.physics.balsara;
  case Need::artificial_stress:
    return bool(sc.physics.artificial_stress);
  case Need::porous:
    return any_porous(sc);
  }
  return false;
}

namespace {

using P = Solver::Ptrs;
constexpr ColumnType F = ColumnType::f64, U8 = ColumnType::u8;

/// A scalar f64 column bound to `f`.
SolverColumn scalar(const char* name, unsigned flags, const char* unit, Need need,
                    double* P::*f = nullptr, unsigned travel = 0) {
  SolverColumn c{name, F, flags, unit, need};
  c.f64 = f;
  c.travel = travel;
  return c;
}

/// A u8 column bound to `f`.
SolverColumn flag(const char* name, unsigned flags, Need need, std::uint8_t* P::*f,
                  unsigned travel = 0) {
  SolverColumn c{name, U8, flags, "1", need};
  c.u8 = f;
  c.travel = travel;
  return c;
}

/// A column the particle file holds (checked by check_input).
SolverColumn file(const char* name, ColumnType type, const char* unit, unsigned travel = 0) {
  SolverColumn c{name, type, kPersist, unit, Need::always, Init::file};
  c.travel = travel;
  return c;
}

} // namespace

/// Every column the solver reads or adds: the particle file's, then the solver's own in the
/// order they are added. Columns that start from the file's state (spacing, x0, h0, fbal) are
/// added only when the file lacks them.
const std::vector<SolverColumn>& solver_columns() {
  static const std::vector<SolverColumn> t = [] {
    std::vector<SolverColumn> c;
    // Three components of a vector (kind position or vector) along x, y, z.
    auto three = [&](const char* const(&names)[3], ColumnType type, unsigned flags,
                     const char* unit, Need need, Mirror kind, double* P::*const(&f)[3],
                     unsigned travel, Init init = Init::zero, const char* const* from = nullptr) {
      for (int a = 0; a < 3; ++a) {
        SolverColumn r{names[a], type, flags, unit, need, init, from ? from[a] : nullptr};
        r.f64 = f[a];
        r.mirror = kind;
        r.axis = a;
        r.travel = travel;
        c.push_back(r);
      }
    };
    auto six = [&](const char* const(&names)[6], unsigned flags, const char* unit, Need need,
                   double*(P::*arr)[6], unsigned travel = 0) {
      for (int k = 0; k < 6; ++k) {
        SolverColumn r{names[k], F, flags, unit, need};
        r.f64x6 = arr;
        r.mirror = Mirror::tensor;
        r.axis = k;
        r.travel = travel;
        c.push_back(r);
      }
    };
    static const char* const X[3] = {col::x, col::y, col::z};
    static const char* const V[3] = {col::vx, col::vy, col::vz};
    static const char* const X0[3] = {col::x0, col::y0, col::z0};
    static const char* const Xr[3] = {col::xr, col::yr, col::zr};
    static const char* const A[3] = {"ax", "ay", "az"};
    static const char* const Xs[3] = {"xsx", "xsy", "xsz"};
    static const char* const Af[3] = {"afx", "afy", "afz"};
    static const char* const S[6] = {col::sxx, col::syy, col::szz, col::sxy, col::sxz, col::syz};
    static const char* const dS[6] = {"dsxx", "dsyy", "dszz", "dsxy", "dsxz", "dsyz"};
    static const char* const Sp[6] = {"spxx", "spyy", "spzz", "spxy", "spxz", "spyz"};
    static const char* const R[6] = {"arxx", "aryy", "arzz", "arxy", "arxz", "aryz"};
    constexpr double* P::*none[3] = {nullptr, nullptr, nullptr};
    constexpr unsigned kBuild = kAtBuild;

    // The particle file's: identity, motion, what a ghost or image needs from its build on.
    SolverColumn id = file(col::id, ColumnType::u64, "1", kBuild);
    id.u64 = &P::id;
    id.mirror = Mirror::id;
    c.push_back(id);
    three(X, F, kPersist, "m", Need::always, Mirror::position, {&P::x, &P::y, &P::z},
          kBuild | kRound1 | kOnCrossing, Init::file);
    three(V, F, kPersist, "m/s", Need::always, Mirror::vector, {&P::vx, &P::vy, &P::vz},
          kRound1 | kOnCrossing, Init::file);
    for (auto [name, unit, f, travel] :
         {std::tuple{col::mass, "kg", &P::m, kBuild}, std::tuple{col::rho, "kg/m^3", &P::rho, 0u},
          std::tuple{col::h, "m", &P::h, 0u}}) {
      SolverColumn r = file(name, F, unit, travel);
      r.f64 = f;
      c.push_back(r);
    }
    for (auto [name, f] : {std::pair{col::body, &P::body}, std::pair{col::material, &P::mat}}) {
      SolverColumn r = file(name, ColumnType::i32, "1", kBuild);
      r.i32 = f;
      c.push_back(r);
    }
    // The solver's, from here on in the order setup_columns adds them.
    c.push_back(scalar(col::e, kPersist, "J/kg", Need::always, &P::e));
    // p for pressure-only pairs (pair/contact.hpp), beside the packed rows.
    c.push_back(scalar(col::p, kPersist, "Pa", Need::always, &P::p, kRound2));
    c.push_back(scalar(col::cs, kPersist, "m/s", Need::always, &P::cs));
    c.push_back(scalar(col::temperature, kPersist, "K", Need::always, &P::T));
    { // a file without it: the spacing of the scene's body (contact reads it at ghosts)
      SolverColumn r = scalar(col::spacing, kPersist, "m", Need::always, &P::sp, kBuild);
      r.init = Init::body_spacing;
      c.push_back(r);
    }
    three(X0, F, kPersist, "m", Need::always, Mirror::position, none, 0, Init::copy, X);
    six(S, kPersist, "Pa", Need::strength, &P::S, kOnCrossing);
    c.push_back(scalar(col::eps_p, kPersist, "1", Need::strength, &P::eps_p));
    six(dS, kCheckpoint, "Pa/s", Need::strength, &P::dS, kOnCrossing);
    six(Sp, kScratch, "Pa", Need::strength_friction, &P::Sp);
    c.push_back(scalar("edot", kCheckpoint, "1/s", Need::strength, &P::edot));
    c.push_back(scalar("cl", kCheckpoint, "m/s", Need::strength, &P::cl));
    // Set by prepare before the force loop reads it.
    c.push_back(scalar("rf", kScratch, "1", Need::strength, &P::rf));
    c.push_back(scalar(col::damage, kPersist, "1", Need::failure, &P::dmg));
    c.push_back(flag(col::failed, kPersist, Need::failure, &P::failed));
    three(A, F, kCheckpoint, "m/s^2", Need::always, Mirror::vector, {&P::ax, &P::ay, &P::az},
          kOnCrossing);
    c.push_back(scalar("drho", kCheckpoint, "kg/m^3/s", Need::always, &P::drho));
    c.push_back(scalar("Q", kCheckpoint, "W/kg", Need::always, &P::Q));
    c.push_back(scalar("Cc", kCheckpoint, "W/kg/s", Need::always, &P::Cc));
    c.push_back(scalar("erate", kCheckpoint, "W/kg", Need::always, &P::erate));
    // The positions of the last list build, which the lists, regions, ghosts and images use.
    three(Xr, F, kCheckpoint, "m", Need::always, Mirror::position, {&P::xr, &P::yr, &P::zr},
          kBuild);
    // max_j of c_j - beta_s min(0, v_ij . x_ij/r_ij)
    c.push_back(scalar(col::vsig, kCheckpoint, "m/s", Need::always, &P::vsig));
    // The list radius at the build.
    c.push_back(scalar(col::rl, kCheckpoint, "m", Need::always, &P::rl, kBuild));
    // What the activity test reads of a neighbour.
    c.push_back(flag("disturbed", kCheckpoint, Need::always, &P::disturbed, kRound1));
    c.push_back(flag("active", kScratch, Need::always, &P::active));
    // No neighbour within the kernel support.
    c.push_back(flag("lone", kCheckpoint, Need::always, &P::lone));
    c.push_back(scalar("B", kScratch, "W/kg", Need::always, &P::B));
    c.push_back(scalar("Dd", kScratch, "W/kg/s", Need::always, &P::Dd));
    c.push_back(scalar("dh", kCheckpoint, "m/s", Need::variable_h, &P::dh));
    {
      SolverColumn r = scalar("h0", kCheckpoint, "m", Need::variable_h, &P::h0);
      r.init = Init::copy, r.from = col::h;
      c.push_back(r);
    }
    three(Xs, F, kCheckpoint, "m/s", Need::xsph, Mirror::vector, {&P::xsx, &P::xsy, &P::xsz},
          kOnCrossing);
    // The wall friction's part of a (symmetry.cpp).
    three(Af, F, kCheckpoint, "m/s^2", Need::friction, Mirror::vector, {&P::afx, &P::afy, &P::afz},
          kOnCrossing);
    { // full viscosity until the first pass
      SolverColumn r = scalar("fbal", kCheckpoint, "1", Need::balsara, &P::fbal);
      r.init = Init::one;
      c.push_back(r);
    }
    six(R, kScratch, "m^2/s^2", Need::artificial_stress, &P::R);
    c.push_back(scalar("wdp", kScratch, "1/m^3", Need::artificial_stress, &P::wdp));
    // Written by foamgen (Solver::resolve_porosity refuses a file without it).
    c.push_back(scalar(col::alpha, kPersist, "1", Need::porous, &P::alpha));
    return c;
  }();
  return t;
}

MaterialParams make_material_params(const Material& m, const PhysicsSpec& ph) {
  Material mm = m;
  if (ph.eos) mm.eos = *ph.eos;
  if (ph.strength_model) mm.strength_model = *ph.strength_model;
  if (!ph.strength) mm.strength_model = "none";
  if (!ph.failure) mm.failure_model = "none";
  MaterialParams p;
  p.eos = make_eos_params(mm);
  p.strength = make_strength_params(mm);
  p.failure = make_failure_params(mm);
  p.thermal = make_thermal_params(mm, p.eos);
  return p;
}

Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;

Solver::Solver(const Scene& scene, ParticleStore particles, Comm comm)
    : scene_(scene), ps_(std::move(particles)), comm_(std::move(comm)),
      p_(std::make_unique<Ptrs>()) {
  n_own_ = ps_.size();
  next_id0_ = ps_.next_id();
  compatible_ = scene_.run.energy_update == "compatible";
  { // the pair-term store may take a quarter of the machine's memory (shared by the ranks)
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    const double bytes = pages > 0 && page > 0 ? double(pages) * double(page) : 4e9;
    const double blocks = bytes / 4.0 / double(std::max(1, comm_.size())) / sizeof(PairT);
    tstore_budget_ = std::uint64_t(std::min(blocks, double(kNoStore - 1)));
  }
  check_input();
  resolve_materials();
  check_rows();
  resolve_interactions();
  resolve_porosity();
  set_periodic_box();
  const bool restart = ps_.meta.attrs.count("solver.restart") != 0;
  // Checkpoints of older versions lack the list radii (rl) or the time step's signal velocities
  // (vsig, since 2026-12-19): refused rather than restarted on guesses.
  for (const char* c : {col::rl, col::vsig})
    if (restart && !ps_.has(c))
      throw InputError(std::string("checkpoint lacks the column '") + c +
                       "': it was written by an older sphsolve; start the run again from its "
                       "particle file");
  setup_columns();
  bind();
  if (restart)
    restore_checkpoint();
  else
    start_fresh();
}

// The particle file's required columns and a particle at all.
void Solver::check_input() {
  for (const SolverColumn& c : solver_columns())
    if (c.init == Init::file && (!ps_.has(c.name) || ps_.column(c.name).type != c.type))
      throw InputError(std::string("particle file lacks the ") + type_name(c.type) + " column '" +
                       c.name + "'");
  n_global_ = comm_.sum(std::uint64_t(ps_.size()));
  if (n_global_ == 0) throw InputError("particle file holds no particles");
}

// Materials of the file, resolved through the scene (which may override values).
void Solver::resolve_materials() {
  for (const auto& name : ps_.meta.material_names) {
    auto it = scene_.materials.find(name);
    if (it == scene_.materials.end()) {
      std::string valid;
      for (const auto& [k, v] : scene_.materials)
        valid += (valid.empty() ? "" : ", ") + k;
      throw InputError("particle file uses material '" + name +
                       "' which no body of the scene uses (scene materials: " + valid + ")");
    }
    mats_.push_back(make_material_params(it->second, scene_.physics));
    bulk_.push_back(mats_.back().eos.rho0 * mats_.back().eos.c0 * mats_.back().eos.c0);
    rho_floor_.push_back(scene_.physics.density_floor * mats_.back().eos.rho0);
  }
}

// Each body's porosity model: a homogenised one (foam.model = "p-alpha") needs the file's
// distension column and its initial distension (attribute porous.alpha0.<body>, foamgen's), and
// a file made for one cannot run a scene that resolves that foam (its particles carry the foam's
// mean density), nor the other way round.
void Solver::resolve_porosity() {
  const auto& A = ps_.meta.attrs;
  const bool need = any_porous(scene_);
  if (need && (!ps_.has(col::alpha) || ps_.column(col::alpha).type != ColumnType::f64))
    throw InputError("particle file lacks the f64 column 'alpha' that foam.model = \"p-alpha\" "
                     "needs: make it with foamgen from this scene");
  for (const std::string& name : ps_.meta.body_names) {
    const int b = scene_.body_index(name);
    const auto it = A.find(std::string(col::kPorousAlpha0Attr) + name);
    const BodySpec* bs = b >= 0 ? &scene_.bodies[std::size_t(b)] : nullptr;
    const bool homogenised = bs && bs->foam && bs->foam->model != "resolved";
    if (homogenised && it == A.end())
      throw InputError("body." + name + ".foam.model = \"" + bs->foam->model +
                       "\", but the particle file was made for the resolved foam (it lacks the "
                       "attribute " +
                       col::kPorousAlpha0Attr + name + "): run foamgen again");
    if (!homogenised && it != A.end() && bs)
      throw InputError("body '" + name + "': the particle file holds it homogenised " +
                       "(foam.model = \"p-alpha\", alpha0 = " + std::to_string(it->second) +
                       "), the scene does not: run foamgen again");
    porous_.push_back(homogenised
                          ? make_porous_params(scene_.materials.at(bs->material), bs->foam->model,
                                               it->second, "materials." + bs->material)
                          : PorousParams{});
  }
}

// Every row's material and body index in range, its mass, density and h positive.
void Solver::check_rows() const {
  const std::uint64_t n = ps_.size();
  const std::int32_t* mat = ps_.i32(col::material);
  const std::int32_t* body = ps_.i32(col::body);
  for (std::uint64_t i = 0; i < n; ++i) {
    if (mat[i] < 0 || std::size_t(mat[i]) >= mats_.size())
      throw InputError("particle " + std::to_string(ps_.u64(col::id)[i]) + ": material index " +
                       std::to_string(mat[i]) + " out of range");
    if (body[i] < 0 || std::size_t(body[i]) >= ps_.meta.body_names.size())
      throw InputError("particle " + std::to_string(ps_.u64(col::id)[i]) + ": body index " +
                       std::to_string(body[i]) + " out of range");
  }
  const double* m = ps_.f64(col::mass);
  const double* rho = ps_.f64(col::rho);
  const double* h = ps_.f64(col::h);
  for (std::uint64_t i = 0; i < n; ++i)
    if (!(m[i] > 0) || !(rho[i] > 0) || !(h[i] > 0))
      throw InputError("particle " + std::to_string(ps_.u64(col::id)[i]) +
                       ": mass, density and smoothing length must be positive (mass " +
                       std::to_string(m[i]) + ", rho " + std::to_string(rho[i]) + ", h " +
                       std::to_string(h[i]) + ")");
}

// Body pairs that interact through pressure only (physics.interaction, pair/contact.hpp).
void Solver::resolve_interactions() {
  const std::size_t nb = ps_.meta.body_names.size();
  pressure_only_.assign(nb * nb, 0);
  for (const auto& it : scene_.physics.interactions) {
    auto find = [&](const std::string& b) {
      for (std::size_t k = 0; k < nb; ++k)
        if (ps_.meta.body_names[k] == b) return int(k);
      return -1;
    };
    int a = find(it.body_a), b = find(it.body_b);
    if (a < 0 || b < 0) continue; // body not in this file (retired or absent)
    std::uint8_t v = it.mode == "pressure" ? 1 : 0;
    pressure_only_[a * nb + b] = pressure_only_[b * nb + a] = v;
    any_pressure_only_ |= v != 0;
  }
}

// The periodic box (run.periodic). At the start every particle must lie in it (a restart may
// hold particles that drifted out since the last list rebuild wraps them): one outside would be
// wrapped onto material already there.
void Solver::set_periodic_box() {
  for (int a = 0; a < 3; ++a) {
    box_.on[a] = scene_.run.periodic[a];
    box_.lo[a] = scene_.run.periodic_min[a];
    box_.hi[a] = scene_.run.periodic_max[a];
  }
  if (ps_.meta.attrs.count("solver.restart")) return;
  const std::uint64_t n = ps_.size();
  for (int a = 0; a < 3; ++a) {
    if (!box_.on[a]) continue;
    const double* c = ps_.f64(a == 0 ? col::x : a == 1 ? col::y : col::z);
    const double tol = 1e-9 * box_.length(a);
    for (std::uint64_t i = 0; i < n; ++i)
      if (!(c[i] >= box_.lo[a] - tol && c[i] <= box_.hi[a] + tol)) {
        std::ostringstream o;
        o << "particle " << ps_.u64(col::id)[i] << " of body '"
          << ps_.meta.body_names[ps_.i32(col::body)[i]] << "' lies at " << char('x' + a) << " = "
          << c[i] << " m, outside the periodic box run.periodic_min .. "
          << "run.periodic_max = " << box_.lo[a] << " .. " << box_.hi[a] << " m";
        throw InputError(o.str());
      }
  }
}

// A run from its particle file: the symmetry side checked, negative zero velocities made +0 (so
// quiet skipping stays exact), the domain the particles' bounding box plus run.domain_margin.
void Solver::start_fresh() {
  check_symmetry_side();
  const std::uint64_t n = ps_.size();
  double* v[3] = {p_->vx, p_->vy, p_->vz};
  for (int a = 0; a < 3; ++a)
    for (std::uint64_t i = 0; i < n; ++i)
      if (v[a][i] == 0.0) v[a][i] = 0.0; // no negative zeros: quiet skipping stays exact
  // The run's initial kinetic energy, in the solver's metadata (so in the run.stop probes' states
  // and the checkpoints, which carry it over a restart): what the probes measure the debris
  // against, whatever has left the run since (particles out of the domain, retired bodies).
  double ek = 0;
  for (std::uint64_t i = 0; i < n; ++i)
    ek += 0.5 * p_->m[i] * (v[0][i] * v[0][i] + v[1][i] * v[1][i] + v[2][i] * v[2][i]);
  // Rounded to 30 significant bits: the ranks' partial sums differ from one process's sum in the
  // last bits, and the files must not differ with the number of ranks (tests/mpi/ranks.sh).
  ek = comm_.sum(ek);
  if (ek > 0) {
    int ex;
    std::frexp(ek, &ex);
    ek = std::ldexp(std::round(std::ldexp(ek, 30 - ex)), ex - 30);
  }
  ps_.meta.attrs[kInitialKineticEnergy] = ek;
  double lo[3], hi[3];
  global_bounds(lo, hi);
  for (int a = 0; a < 3; ++a) {
    dom_lo_[a] = lo[a] - scene_.run.domain_margin;
    dom_hi_[a] = hi[a] + scene_.run.domain_margin;
  }
}

void Solver::setup_columns() {
  std::vector<double> body_spacing; // Init::body_spacing: each body's spacing in the scene
  for (const auto& name : ps_.meta.body_names) {
    const int b = scene_.body_index(name);
    body_spacing.push_back(b < 0 ? -1.0 : scene_.bodies[std::size_t(b)].spacing);
  }
  for (const SolverColumn& c : solver_columns()) {
    if (c.init == Init::file || !needed(c.need, scene_)) continue;
    if (c.init == Init::zero) { // zeros, or the file's values
      ps_.add(c.name, c.type, c.flags, c.unit);
      continue;
    }
    if (ps_.has(c.name)) continue; // starts from the file's state: added only when it lacks it
    ps_.add(c.name, c.type, c.flags, c.unit);
    double* v = ps_.f64(c.name);
    if (c.init == Init::copy) {
      std::memcpy(v, ps_.f64(c.from), ps_.size() * sizeof(double));
    } else if (c.init == Init::one) {
      std::fill(v, v + ps_.size(), 1.0);
    } else { // Init::body_spacing
      const std::int32_t* body = ps_.i32(col::body);
      for (std::size_t b = 0; b < body_spacing.size(); ++b)
        if (body_spacing[b] < 0)
          throw InputError(std::string("particle file lacks the column '") + c.name +
                           "' and its body '" + ps_.meta.body_names[b] +
                           "' is not in the scene to take it from");
      for (std::uint64_t i = 0; i < ps_.size(); ++i)
        v[i] = body_spacing[std::size_t(body[i])];
    }
  }
}

void Solver::bind() {
  Ptrs& P = *p_;
  P.n = n_own_;
  P.nt = ps_.size();
  for (const SolverColumn& c : solver_columns()) {
    if (!needed(c.need, scene_)) continue;
    if (c.f64) P.*c.f64 = ps_.f64(c.name);
    if (c.f64x6) (P.*c.f64x6)[c.axis] = ps_.f64(c.name);
    if (c.u8) P.*c.u8 = ps_.u8(c.name);
    if (c.i32) P.*c.i32 = ps_.i32(c.name);
    if (c.u64) P.*c.u64 = ps_.u64(c.name);
  }
}

std::uint64_t Solver::memory_bytes() const {
  std::uint64_t b = grid_.memory_bytes();
  for (const auto& c : ps_.columns())
    std::visit([&](const auto& v) { b += v.capacity() * sizeof(v[0]); }, c.data);
  return b;
}

} // namespace sph

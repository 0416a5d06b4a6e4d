// Construction of the SPH solver (solver.hpp): the particle file checked against the scene, the
// materials and body interactions resolved, the solver's columns added and bound to the raw
// pointers of the hot loops. The rest of the solver: integrator.cpp (the step), pair_loops.cpp
// and pair/ (the pair loops), lists.cpp (neighbour lists), checkpoint.cpp (restart), stages.cpp
// (dormant and retired bodies), diagnostics.cpp, distributed.cpp (MPI), symmetry.cpp.
#include "common/physics/solver.hpp"
#include "common/physics/solver_ptrs.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <unistd.h>

namespace sph {

namespace {

/// Which effects need a solver column.
enum class Need {
  always,
  strength,
  strength_friction,
  failure,
  variable_h,
  xsph,
  friction,
  balsara,
  artificial_stress,
  porous
};

/// A body of the scene is homogenised (foam.model = "p-alpha").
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

/// How a column that the particle file lacks starts: zeros, a copy of h, or ones.
enum class Init { zero, copy_h, one };

/// One column the solver adds to the particle store: its name, type, flags (written,
/// checkpointed), unit, the effect that needs it, how it starts when the file lacks it, and the
/// hot loops' pointer it binds to (a scalar member, or component k of a 6-component tensor).
struct SolverColumn {
  const char* name;
  ColumnType type;
  unsigned flags;
  const char* unit;
  Need need;
  double* Solver::Ptrs::*f64 = nullptr;
  double* (Solver::Ptrs::*f64x6)[6] = nullptr;
  int k = 0;
  std::uint8_t* Solver::Ptrs::*u8 = nullptr;
  Init init = Init::zero;
};

using P = Solver::Ptrs;
constexpr ColumnType F = ColumnType::f64, U8 = ColumnType::u8;

/// The solver's columns beyond the particle file's, in the order they are added. Columns that
/// start from the file's state (h0, fbal) are added only when the file lacks them.
const std::vector<SolverColumn>& solver_columns() {
  static const std::vector<SolverColumn> t = [] {
    std::vector<SolverColumn> c;
    auto six = [&](const char* const(&names)[6], unsigned flags, const char* unit, Need need,
                   double*(P::*arr)[6]) {
      for (int k = 0; k < 6; ++k)
        c.push_back({names[k], F, flags, unit, need, nullptr, arr, k});
    };
    static const char* const S[6] = {col::sxx, col::syy, col::szz, col::sxy, col::sxz, col::syz};
    static const char* const dS[6] = {"dsxx", "dsyy", "dszz", "dsxy", "dsxz", "dsyz"};
    static const char* const Sp[6] = {"spxx", "spyy", "spzz", "spxy", "spxz", "spyz"};
    static const char* const R[6] = {"arxx", "aryy", "arzz", "arxy", "arxz", "aryz"};
    six(S, kPersist, "Pa", Need::strength, &P::S);
    c.push_back({col::eps_p, F, kPersist, "1", Need::strength, &P::eps_p});
    six(dS, kCheckpoint, "Pa/s", Need::strength, &P::dS);
    six(Sp, kScratch, "Pa", Need::strength_friction, &P::Sp);
    c.push_back({"edot", F, kCheckpoint, "1/s", Need::strength, &P::edot});
    c.push_back({"cl", F, kCheckpoint, "m/s", Need::strength, &P::cl});
    // Set by prepare before the force loop reads it.
    c.push_back({"rf", F, kScratch, "1", Need::strength, &P::rf});
    c.push_back({col::damage, F, kPersist, "1", Need::failure, &P::dmg});
    c.push_back({col::failed, U8, kPersist, "1", Need::failure, nullptr, nullptr, 0, &P::failed});
    c.push_back({"ax", F, kCheckpoint, "m/s^2", Need::always, &P::ax});
    c.push_back({"ay", F, kCheckpoint, "m/s^2", Need::always, &P::ay});
    c.push_back({"az", F, kCheckpoint, "m/s^2", Need::always, &P::az});
    c.push_back({"drho", F, kCheckpoint, "kg/m^3/s", Need::always, &P::drho});
    c.push_back({"Q", F, kCheckpoint, "W/kg", Need::always, &P::Q});
    c.push_back({"Cc", F, kCheckpoint, "W/kg/s", Need::always, &P::Cc});
    c.push_back({"erate", F, kCheckpoint, "W/kg", Need::always, &P::erate});
    c.push_back({col::xr, F, kCheckpoint, "m", Need::always, &P::xr});
    c.push_back({col::yr, F, kCheckpoint, "m", Need::always, &P::yr});
    c.push_back({col::zr, F, kCheckpoint, "m", Need::always, &P::zr});
    // max_j of c_j - beta_s min(0, v_ij . x_ij/r_ij)
    c.push_back({col::vsig, F, kCheckpoint, "m/s", Need::always, &P::vsig});
    c.push_back({col::rl, F, kCheckpoint, "m", Need::always, &P::rl}); // list radius at the build
    c.push_back(
        {"disturbed", U8, kCheckpoint, "1", Need::always, nullptr, nullptr, 0, &P::disturbed});
    c.push_back({"active", U8, kScratch, "1", Need::always, nullptr, nullptr, 0, &P::active});
    // No neighbour within the kernel support.
    c.push_back({"lone", U8, kCheckpoint, "1", Need::always, nullptr, nullptr, 0, &P::lone});
    c.push_back({"B", F, kScratch, "W/kg", Need::always, &P::B});
    c.push_back({"Dd", F, kScratch, "W/kg/s", Need::always, &P::Dd});
    c.push_back({"dh", F, kCheckpoint, "m/s", Need::variable_h, &P::dh});
    c.push_back(
        {"h0", F, kCheckpoint, "m", Need::variable_h, &P::h0, nullptr, 0, nullptr, Init::copy_h});
    c.push_back({"xsx", F, kCheckpoint, "m/s", Need::xsph, &P::xsx});
    c.push_back({"xsy", F, kCheckpoint, "m/s", Need::xsph, &P::xsy});
    c.push_back({"xsz", F, kCheckpoint, "m/s", Need::xsph, &P::xsz});
    // The wall friction's part of a (symmetry.cpp).
    c.push_back({"afx", F, kCheckpoint, "m/s^2", Need::friction, &P::afx});
    c.push_back({"afy", F, kCheckpoint, "m/s^2", Need::friction, &P::afy});
    c.push_back({"afz", F, kCheckpoint, "m/s^2", Need::friction, &P::afz});
    // Full viscosity until the first pass.
    c.push_back(
        {"fbal", F, kCheckpoint, "1", Need::balsara, &P::fbal, nullptr, 0, nullptr, Init::one});
    six(R, kScratch, "m^2/s^2", Need::artificial_stress, &P::R);
    c.push_back({"wdp", F, kScratch, "1/m^3", Need::artificial_stress, &P::wdp});
    // Written by foamgen (Solver::resolve_porosity refuses a file without it).
    c.push_back({col::alpha, F, kPersist, "1", Need::porous, &P::alpha});
    return c;
  }();
  return t;
}

} // namespace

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
  const char* need[] = {col::x,  col::y,    col::z,   col::vx, col::vy,
                        col::vz, col::mass, col::rho, col::h};
  for (const char* c : need)
    if (!ps_.has(c) || ps_.column(c).type != ColumnType::f64)
      throw InputError(std::string("particle file lacks the f64 column '") + c + "'");
  for (const char* c : {col::body, col::material})
    if (!ps_.has(c) || ps_.column(c).type != ColumnType::i32)
      throw InputError(std::string("particle file lacks the i32 column '") + c + "'");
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
  double lo[3], hi[3];
  global_bounds(lo, hi);
  for (int a = 0; a < 3; ++a) {
    dom_lo_[a] = lo[a] - scene_.run.domain_margin;
    dom_hi_[a] = hi[a] + scene_.run.domain_margin;
  }
}

void Solver::setup_columns() {
  auto f64 = [&](const char* name, unsigned flags, const char* unit) {
    ps_.add(name, ColumnType::f64, flags, unit);
  };
  if (!ps_.has(col::e)) f64(col::e, kPersist, "J/kg");
  f64(col::e, kPersist, "J/kg");
  f64(col::p, kPersist, "Pa");
  f64(col::cs, kPersist, "m/s");
  f64(col::temperature, kPersist, "K");
  if (!ps_.has(col::spacing)) { // a file without it: the spacing of the scene's body
    std::vector<double> body_spacing;
    for (const auto& name : ps_.meta.body_names) {
      const int b = scene_.body_index(name);
      if (b < 0)
        throw InputError("particle file lacks the column 'spacing' and its body '" + name +
                         "' is not in the scene to take it from");
      body_spacing.push_back(scene_.bodies[std::size_t(b)].spacing);
    }
    f64(col::spacing, kPersist, "m");
    double* sp = ps_.f64(col::spacing);
    const std::int32_t* body = ps_.i32(col::body);
    for (std::uint64_t i = 0; i < ps_.size(); ++i)
      sp[i] = body_spacing[std::size_t(body[i])];
  }
  for (const char* c : {col::x0, col::y0, col::z0})
    if (!ps_.has(c)) {
      f64(c, kPersist, "m");
      const char* src = c == col::x0 ? col::x : (c == col::y0 ? col::y : col::z);
      std::memcpy(ps_.f64(c), ps_.f64(src), ps_.size() * sizeof(double));
    }
  for (const SolverColumn& c : solver_columns()) {
    if (!needed(c.need, scene_)) continue;
    if (c.init != Init::zero) { // starts from the file's state: added only when it lacks it
      if (ps_.has(c.name)) continue;
      ps_.add(c.name, c.type, c.flags, c.unit);
      double* v = ps_.f64(c.name);
      if (c.init == Init::copy_h)
        std::memcpy(v, ps_.f64(col::h), ps_.size() * sizeof(double));
      else
        std::fill(v, v + ps_.size(), 1.0);
      continue;
    }
    ps_.add(c.name, c.type, c.flags, c.unit);
  }
}

void Solver::bind() {
  Ptrs& P = *p_;
  P.n = n_own_;
  P.nt = ps_.size();
  P.id = ps_.u64(col::id);
  P.x = ps_.f64(col::x), P.y = ps_.f64(col::y), P.z = ps_.f64(col::z);
  P.vx = ps_.f64(col::vx), P.vy = ps_.f64(col::vy), P.vz = ps_.f64(col::vz);
  P.m = ps_.f64(col::mass), P.rho = ps_.f64(col::rho), P.e = ps_.f64(col::e);
  P.h = ps_.f64(col::h), P.p = ps_.f64(col::p), P.cs = ps_.f64(col::cs);
  P.T = ps_.f64(col::temperature), P.sp = ps_.f64(col::spacing);
  P.body = ps_.i32(col::body), P.mat = ps_.i32(col::material);
  for (const SolverColumn& c : solver_columns()) {
    if (!needed(c.need, scene_)) continue;
    if (c.f64) P.*c.f64 = ps_.f64(c.name);
    if (c.f64x6) (P.*c.f64x6)[c.k] = ps_.f64(c.name);
    if (c.u8) P.*c.u8 = ps_.u8(c.name);
  }
}

std::uint64_t Solver::memory_bytes() const {
  std::uint64_t b = grid_.memory_bytes();
  for (const auto& c : ps_.columns())
    std::visit([&](const auto& v) { b += v.capacity() * sizeof(v[0]); }, c.data);
  return b;
}

} // namespace sph

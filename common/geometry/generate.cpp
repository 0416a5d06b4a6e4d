#include "common/geometry/generate.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

namespace sph::geom {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
bool lists(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}
// Kept particles of body a that lie in the shape of body b.
std::vector<std::uint8_t> inside_other(const BodyResult& a, const std::vector<std::uint8_t>& keep,
                                       const ShapeSpec& sb, std::size_t& count) {
  const std::int64_t n = static_cast<std::int64_t>(a.lattice.size());
  std::vector<std::uint8_t> in(n, 0);
  std::size_t c = 0;
#pragma omp parallel for schedule(static) reduction(+ : c)
  for (std::int64_t i = 0; i < n; ++i)
    if (keep[i] && shape_contains(sb, a.lattice.pos[i])) {
      in[i] = 1;
      ++c;
    }
  count = c;
  return in;
}

// A body's checks and lattice layout: everything before its sites are made (both paths).
struct BodyPlan {
  BodyResult R;
  LatticeKind kind = LatticeKind::cubic;
  double rotation = 0;
  Vec3 offset{};
  Clock::time_point t0; ///< when the body's lattice began (the spacing fit counts)
};

BodyPlan plan_body(const Scene& scene, std::size_t bi, const GenerateOptions& opt,
                   double& estimate) {
  const BodySpec& b = scene.bodies[bi];
  std::string key = body_key(scene, b);
  BodyResult R;
  R.name = b.name;
  R.material = b.material;
  auto mit = scene.materials.find(b.material);
  if (mit == scene.materials.end())
    throw InputError(key + ": material = \"" + b.material + "\" is not defined");
  R.material_index = int(std::distance(scene.materials.begin(), mit));
  if (!(mit->second.rho0 > 0))
    throw InputError(key + ": material '" + b.material + "' has no density rho0");
  validate_shape(b.shape, key + " shape");
  // The scene parser resolves each body's spacing and smoothing length (parse_scene): they
  // are taken as they are.
  R.spacing = b.spacing;
  if (!(R.spacing > 0) || !std::isfinite(R.spacing))
    throw InputError(key + ": spacing = " + num(R.spacing) + " m must be positive");
  std::string lat = b.lattice.empty() ? scene.discretization.lattice : b.lattice;
  LatticeKind kind = parse_lattice(lat, key + " lattice");
  R.smoothing_length = b.smoothing_length;
  if (!(R.smoothing_length > 0) || !std::isfinite(R.smoothing_length))
    throw InputError(key + ": smoothing length = " + num(R.smoothing_length) +
                     " m must be positive");
  for (const auto& c : b.cuts)
    if (std::none_of(scene.bodies.begin(), scene.bodies.end(),
                     [&](const BodySpec& o) { return o.name == c; }))
      throw InputError(key + ": cuts names an unknown body '" + c + "'");
  estimate += estimate_sites(b.shape, R.spacing, kind);
  if (estimate > opt.max_particles)
    throw InputError(key + ": spacing = " + num(R.spacing) + " m gives about " + num(estimate) +
                     " particles in all (limit " + num(opt.max_particles) + ")");
  R.volume = shape_volume(b.shape);

  auto t0 = Clock::now();
  {
    // A body thinner than its lattice spacing cannot be resolved: its lattice puts one site
    // (or one layer) where the body is and the mass comes out wrong by any factor.
    const Vec3 ext = shape_extents(b.shape);
    const double extent = std::min({ext[0], ext[1], ext[2]});
    if (extent < R.spacing * (1 - 1e-9))
      throw InputError(key + ": spacing = " + num(R.spacing * 1e3) + " mm is larger than the " +
                       "body (" + num(extent * 1e3) + " mm across where thinnest): the " +
                       "lattice cannot resolve it; use a finer spacing");
    // Along a periodic axis the body must lie inside the periodic box: a part outside would
    // be wrapped onto the material already there.
    const Aabb bb = shape_bounds(b.shape);
    const auto& run = scene.run;
    for (int a = 0; a < 3; ++a) {
      if (!run.periodic[a]) continue;
      const double tol = 1e-9 * (run.periodic_max[a] - run.periodic_min[a]);
      if (bb.lo[a] < run.periodic_min[a] - tol || bb.hi[a] > run.periodic_max[a] + tol)
        throw InputError(key + ": reaches from " + num(bb.lo[a] * 1e3) + " to " +
                         num(bb.hi[a] * 1e3) + " mm along periodic axis " + char('x' + a) +
                         ", outside the periodic box run.periodic_min .. run.periodic_max = " +
                         num(run.periodic_min[a] * 1e3) + " .. " + num(run.periodic_max[a] * 1e3) +
                         " mm");
    }
  }
  const double rotation = b.lattice_rotation_deg * M_PI / 180.0;
  R.spacing_nominal = R.spacing;
  if (b.fit_spacing) {
    // The spacing within 3 % of the nominal one (steps of 0.1 %, nearest first) whose lattice
    // volume (sites x volume per site, whole body) is closest to the shape's: the body's mass
    // then matches rho0 V.
    const LatticeKind count_kind = kind == LatticeKind::glass ? LatticeKind::cubic : kind;
    auto volume_error = [&](double dx) {
      Vec3 off{};
      if (scene.run.any_symmetry())
        off = symmetry_offset(lattice_layout(b.shape, dx, count_kind, rotation), scene.run.symmetry,
                              scene.run.symmetry_point, key);
      const double sites = double(count_sites(b.shape, dx, count_kind, off, rotation));
      return std::abs(sites * volume_per_site(count_kind, dx) - R.volume) / R.volume;
    };
    double best = R.spacing, err = volume_error(R.spacing);
    for (int k = 1; k <= 30 && err > 1e-4; ++k)
      for (int sgn : {-1, 1}) {
        const double dx = R.spacing * (1 + 0.001 * sgn * k);
        const double e = volume_error(dx);
        if (e < err - 1e-12) err = e, best = dx;
      }
    R.smoothing_length *= best / R.spacing;
    R.spacing = best;
  }
  Vec3 offset{};
  if (scene.run.any_symmetry())
    offset = symmetry_offset(
        lattice_layout(b.shape, R.spacing, kind, b.lattice_rotation_deg * M_PI / 180.0),
        scene.run.symmetry, scene.run.symmetry_point, key);
  if (kind == LatticeKind::glass && b.foam)
    throw InputError(key + ": lattice = \"glass\" with a foam: the foam's report walks "
                           "lattice rows; use cubic or hcp for a foam body");
  BodyPlan plan;
  plan.kind = kind;
  plan.rotation = rotation;
  plan.offset = offset;
  plan.t0 = t0;
  plan.R = std::move(R);
  return plan;
}

void volume_warning(const BodySpec& b, const BodyResult& R, std::vector<std::string>& warnings) {
  double vp = double(R.lattice_sites) * R.lattice.vol_per_site;
  double dev = (vp - R.volume) / R.volume;
  if (std::abs(dev) > 0.02)
    warnings.push_back(
        "body '" + b.name + "': the particles' lattice volume differs from the " +
        "shape's volume by " + num(100 * dev) + " % (the spacing " + num(R.spacing * 1e3) +
        " mm does not divide the body well); its " + "mass differs alike" +
        (b.fit_spacing ? std::string(" (fit_spacing found no better spacing within 3 %)")
                       : std::string(": fit_spacing = true on the body fits the spacing")));
}

// A homogenised foam of relative density rel: its bulk density and initial distension.
void homogenise(const Scene& scene, const BodySpec& b, const std::string& fkey, double rel,
                BodyResult& R) {
  if (!(rel > 0 && rel < 1))
    throw InputError(fkey + ": the pores of this foam leave a relative density of " +
                     std::to_string(rel) + ", outside (0, 1): nothing to homogenise");
  // The bulk density, and alpha0 with alpha0 rho00 = rho0 exactly in floating point (a few
  // ulps from 1/rel): the matrix is then at rest at its reference density, P = 0 exactly,
  // and the body's untouched particles stay quiet (docs/solver.md "Quiet particles").
  const double rho0 = scene.materials.at(b.material).rho0;
  R.density = rho0 * rel;
  R.alpha0 = rho0 / R.density;
  for (int k = 0; k < 8 && R.alpha0 * R.density != rho0; ++k)
    R.alpha0 = std::nextafter(R.alpha0, R.alpha0 * R.density < rho0 ? 2 * R.alpha0 : 0.0);
}

// A homogenised foam (foam.model = "p-alpha"): the full lattice at the foam's mean density, the
// requested one, or with the density factor of eq. 1 the count density of the pores that factor
// cuts (`cut`: the resolved foam of the same keys, in memory or in slabs); its time goes to
// R.seconds_foam.
template <class Cut>
void homogenised_foam(const Scene& scene, const BodySpec& b, const std::string& key, BodyResult& R,
                      Cut&& cut) {
  const std::string fkey = key + " foam";
  const auto t0 = Clock::now();
  const FoamParams fp = validate_foam(*b.foam, fkey);
  const double rel = b.foam->relative_density ? *b.foam->relative_density
                                              : cut(fp, generate_pores(fp, b.shape), fkey);
  homogenise(scene, b, fkey, rel, R);
  R.seconds_foam = since(t0);
}

// A mirror plane through a foam makes its pores mirror-symmetric: the modelled foam is not the
// one eq. 3 draws, and a result compared with experiment must not rest on it.
void mirrored_foam_warning(const Scene& scene, const BodySpec& b,
                           std::vector<std::string>& warnings) {
  const Aabb fb = shape_bounds(b.shape);
  for (int a = 0; a < 3; ++a)
    if (scene.run.symmetry[a] && fb.lo[a] < scene.run.symmetry_point[a] &&
        fb.hi[a] > scene.run.symmetry_point[a])
      warnings.push_back("body '" + b.name + "': the symmetry plane normal to " +
                         std::string(1, char('x' + a)) +
                         " (run.symmetry) cuts this foam: its pores are mirrored there, "
                         "a foam no random draw gives; run it in full 3-D for results "
                         "compared with experiment");
}

// Bodies A and B overlap (nab of A's particles lie in B, nba of B's in A, not both 0): an
// InputError unless exactly one cuts the other. True when A cuts B (B loses its nba).
bool check_overlap(const Scene& scene, const BodySpec& A, const BodySpec& B, std::size_t nab,
                   std::size_t nba) {
  bool a_cuts_b = lists(A.cuts, B.name), b_cuts_a = lists(B.cuts, A.name);
  std::string base = (scene.source_file.empty() ? std::string("scene") : scene.source_file);
  if (a_cuts_b && b_cuts_a)
    throw InputError(base + ": bodies '" + A.name + "' and '" + B.name +
                     "' both list the other in cuts; only one may cut the other");
  if (!a_cuts_b && !b_cuts_a)
    throw InputError(base + ": bodies '" + A.name + "' and '" + B.name + "' overlap (" +
                     std::to_string(nab) + " particles of '" + A.name + "' lie inside '" + B.name +
                     "', " + std::to_string(nba) + " of '" + B.name + "' inside '" + A.name +
                     "'); move them apart or let one cut the other " + "(cuts = [\"" + B.name +
                     "\"] in body '" + A.name + "')");
  return a_cuts_b;
}

[[noreturn]] void no_particles_left(const Scene& scene, std::size_t bi, const BodyResult& R) {
  // every site removed: by the foam's pores or by the bodies that cut this one
  throw InputError(body_key(scene, scene.bodies[bi]) + ": no particles left: " +
                   (R.removed_by_cuts ? "every one lies inside a body that cuts it"
                    : scene.run.any_symmetry()
                        ? "the foam's pores or the symmetry planes (run.symmetry: only the + "
                          "side of each plane is modelled) remove every one"
                        : "the foam's pores remove every one"));
}

// Symmetry planes: only the part on their + side is modelled (the sites sit half a spacing off
// the planes, so none is on its own image).
bool modelled(const RunSpec& run, const Vec3& p) {
  for (int a = 0; a < 3; ++a)
    if (run.symmetry[a] && !(p[a] > run.symmetry_point[a])) return false;
  return true;
}

// The distension column only where a body is homogenised (docs/file-format.md), and each such
// body's initial distension as the attribute porous.alpha0.<body> (the solver's crush curve).
void add_alpha_column(ParticleStore& ps, const std::vector<BodyResult>& bodies) {
  for (const BodyResult& R : bodies)
    if (R.alpha0 != 1.0 && !ps.has(col::alpha)) ps.add(col::alpha, ColumnType::f64, kPersist, "1");
  for (const BodyResult& R : bodies)
    if (R.alpha0 != 1.0) ps.meta.attrs[std::string(col::kPorousAlpha0Attr) + R.name] = R.alpha0;
}

// The rows of one body's particles (both paths): set(w, p) fills row w for the site at p.
struct BodyRows {
  BodyRows(ParticleStore& ps, const Scene& scene, std::size_t bi, const BodyResult& R)
      : b(scene.bodies[bi]), R(R), bi(std::int32_t(bi)) {
    rho0 = R.alpha0 != 1.0 ? R.density : scene.materials.at(b.material).rho0;
    m = rho0 * R.lattice.vol_per_site;
    x = ps.f64(col::x), y = ps.f64(col::y), z = ps.f64(col::z);
    x0 = ps.f64(col::x0), y0 = ps.f64(col::y0), z0 = ps.f64(col::z0);
    vx = ps.f64(col::vx), vy = ps.f64(col::vy), vz = ps.f64(col::vz);
    mass = ps.f64(col::mass), rho = ps.f64(col::rho), e = ps.f64(col::e);
    h = ps.f64(col::h), vol = ps.f64(col::vol0), sp = ps.f64(col::spacing);
    T = ps.f64(col::temperature);
    bid = ps.i32(col::body), mid = ps.i32(col::material);
    alpha = ps.has(col::alpha) ? ps.f64(col::alpha) : nullptr;
  }
  void set(std::uint64_t w, const Vec3& p) const {
    x[w] = x0[w] = p[0];
    y[w] = y0[w] = p[1];
    z[w] = z0[w] = p[2];
    vx[w] = b.velocity[0];
    vy[w] = b.velocity[1];
    vz[w] = b.velocity[2];
    mass[w] = m;
    rho[w] = rho0;
    e[w] = 0.0;
    h[w] = R.smoothing_length;
    vol[w] = R.lattice.vol_per_site;
    sp[w] = R.spacing;
    bid[w] = bi;
    mid[w] = R.material_index;
    T[w] = b.temperature;
    if (alpha) alpha[w] = R.alpha0;
  }
  const BodySpec& b;
  const BodyResult& R;
  std::int32_t bi;
  double rho0 = 0, m = 0;
  double *x, *y, *z, *x0, *y0, *z0, *vx, *vy, *vz, *mass, *rho, *e, *h, *vol, *sp, *T;
  std::int32_t *bid, *mid;
  double* alpha;
};
} // namespace

std::string body_key(const Scene& scene, const BodySpec& b) {
  return (scene.source_file.empty() ? std::string("scene") : scene.source_file) + ": body '" +
         b.name + "'";
}

Generation generate(const Scene& scene, const GenerateOptions& opt) {
  auto t_all = Clock::now();
  Generation G;
  const std::size_t nb = scene.bodies.size();
  if (nb == 0)
    throw InputError((scene.source_file.empty() ? std::string("scene") : scene.source_file) +
                     ": the scene has no [[body]]");
  std::vector<std::string> mat_names;
  for (const auto& [name, m] : scene.materials)
    mat_names.push_back(name);

  std::vector<std::vector<std::uint8_t>> keep(nb);
  double estimate = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const BodySpec& b = scene.bodies[bi];
    const std::string key = body_key(scene, b);
    BodyPlan plan = plan_body(scene, bi, opt, estimate);
    BodyResult R = std::move(plan.R);
    const LatticeKind kind = plan.kind;
    const double rotation = plan.rotation;
    const Vec3 offset = plan.offset;
    auto t0 = plan.t0;
    R.lattice = fill_shape(b.shape, R.spacing, kind, offset, rotation, std::uint64_t(bi) + 1);
    R.lattice_sites = R.lattice.size();
    if (R.lattice_sites == 0)
      throw InputError(key + ": no particles: spacing = " + num(R.spacing * 1e3) +
                       " mm puts no lattice site inside the body; use a finer spacing");
    R.seconds_lattice = since(t0);
    volume_warning(b, R, G.warnings);
    keep[bi].assign(R.lattice.size(), 1);
    if (scene.run.any_symmetry())
      for (std::size_t s = 0; s < R.lattice.size(); ++s)
        keep[bi][s] = modelled(scene.run, R.lattice.pos[s]);
    if (b.foam && b.foam->model == "p-alpha") {
      homogenised_foam(scene, b, key, R,
                       [&](const FoamParams& fp, const PoreSet& ps, const std::string& fkey) {
                         return cut_foam(R.lattice, ps, fp, fkey).density_count;
                       });
    } else if (b.foam) {
      std::string fkey = key + " foam";
      mirrored_foam_warning(scene, b, G.warnings);
      t0 = Clock::now();
      R.foam = validate_foam(*b.foam, fkey);
      R.pores = generate_pores(*R.foam, b.shape);
      R.cut = cut_foam(R.lattice, *R.pores, *R.foam, fkey);
      for (std::size_t s = 0; s < R.lattice.size(); ++s)
        keep[bi][s] = keep[bi][s] && !R.cut->removed[s];
      R.seconds_foam = since(t0);
      if (opt.foam_stats) {
        t0 = Clock::now();
        R.stats = foam_stats(R.lattice, b.shape, *R.pores, *R.cut, *R.foam, opt.stats);
        R.seconds_stats = since(t0);
      }
    }
    G.bodies.push_back(std::move(R));
  }

  // Overlaps between bodies: an error unless one cuts the other.
  for (std::size_t a = 0; a < nb; ++a)
    for (std::size_t b = a + 1; b < nb; ++b) {
      const BodySpec& A = scene.bodies[a];
      const BodySpec& B = scene.bodies[b];
      if (!shape_bounds(A.shape).overlaps(shape_bounds(B.shape))) continue;
      std::size_t nab = 0, nba = 0;
      auto in_ab = inside_other(G.bodies[a], keep[a], B.shape, nab); // a's particles in B
      auto in_ba = inside_other(G.bodies[b], keep[b], A.shape, nba); // b's particles in A
      if (!nab && !nba) continue;
      const bool a_cuts_b = check_overlap(scene, A, B, nab, nba);
      if (a_cuts_b) {
        for (std::size_t s = 0; s < in_ba.size(); ++s)
          if (in_ba[s]) keep[b][s] = 0;
        G.bodies[b].removed_by_cuts += nba;
      } else {
        for (std::size_t s = 0; s < in_ab.size(); ++s)
          if (in_ab[s]) keep[a][s] = 0;
        G.bodies[a].removed_by_cuts += nab;
      }
    }

  // The particle store.
  ParticleStore& ps = G.store;
  add_particle_file_columns(ps);
  std::uint64_t total = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    std::size_t k = 0;
    for (auto v : keep[bi])
      k += v;
    G.bodies[bi].particles = k;
    total += k;
    if (k == 0) no_particles_left(scene, bi, G.bodies[bi]);
  }
  ps.resize(total);
  add_alpha_column(ps, G.bodies);
  std::uint64_t w = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    BodyResult& R = G.bodies[bi];
    const BodyRows rows(ps, scene, bi, R);
    const double m = rows.m;
    for (std::size_t s = 0; s < R.lattice.size(); ++s)
      if (keep[bi][s]) rows.set(w++, R.lattice.pos[s]);
    R.mass = m * double(R.particles);
    if (!R.foam) { // the lattice is only needed further for foam bodies (picture)
      R.lattice.pos = {};
      R.lattice.ijk = {};
    }
  }
  for (const auto& b : scene.bodies)
    ps.meta.body_names.push_back(b.name);
  ps.meta.material_names = mat_names;
  for (const auto& R : G.bodies)
    if (R.stats)
      for (const auto& wmsg : R.stats->warnings)
        G.warnings.push_back("body '" + R.name + "': " + wmsg);
  G.count = total;
  G.seconds = since(t_all);
  return G;
}

Generation generate_streamed(const Scene& scene, const StreamSink& sink, const StreamOptions& so,
                             const GenerateOptions& opt) {
  auto t_all = Clock::now();
  Generation G;
  G.streamed = true;
  const std::size_t nb = scene.bodies.size();
  if (nb == 0)
    throw InputError((scene.source_file.empty() ? std::string("scene") : scene.source_file) +
                     ": the scene has no [[body]]");
  std::vector<std::string> mat_names;
  for (const auto& [name, m] : scene.materials)
    mat_names.push_back(name);

  // Per body: its slabs, the pores at the cut's radii (foam bodies) and the sites its own
  // checks keep (symmetry planes, pores), before other bodies cut it.
  std::vector<SlabWalk> walks;
  walks.reserve(nb);
  const Comm& comm = so.comm;
  // On several ranks: every body's slabs up to the first body whose checks fail (it fails again
  // below, on every rank), in one sequence split among the ranks by sites.
  std::vector<std::optional<SlabWalk>> shared(nb);
  if (comm.distributed()) {
    double est = 0;
    std::uint64_t total_sites = 0;
    for (std::size_t bi = 0; bi < nb; ++bi) {
      try {
        const BodyPlan pl = plan_body(scene, bi, opt, est);
        if (pl.kind == LatticeKind::glass) break;
        shared[bi].emplace(
            scene.bodies[bi].shape,
            lattice_layout(scene.bodies[bi].shape, pl.R.spacing, pl.kind, pl.rotation), pl.offset,
            so.slab_sites);
        total_sites += shared[bi]->sites();
      } catch (const InputError&) {
        break;
      }
    }
    const std::uint64_t P = std::uint64_t(comm.size()), me = std::uint64_t(comm.rank());
    std::uint64_t before = 0;
    for (auto& W : shared) {
      if (!W) break;
      std::size_t s0 = 0, s1 = 0;
      bool any = false;
      for (std::size_t k = 0; k < W->slab_sites().size(); ++k) {
        const std::uint64_t owner =
            std::min(P - 1, before * P / std::max<std::uint64_t>(total_sites, 1));
        if (owner == me) {
          if (!any) s0 = k;
          any = true;
          s1 = k + 1;
        }
        before += W->slab_sites()[k];
      }
      W->set_share(s0, any ? s1 : s0);
    }
  }
  std::vector<std::unique_ptr<PoreIndex>> pores(nb);
  std::vector<int> edge(nb, 2);
  std::vector<std::size_t> base_kept(nb, 0);
  double estimate = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    const BodySpec& b = scene.bodies[bi];
    const std::string key = body_key(scene, b);
    BodyPlan plan = plan_body(scene, bi, opt, estimate);
    BodyResult R = std::move(plan.R);
    auto t0 = plan.t0;
    if (plan.kind == LatticeKind::glass)
      throw InputError(key + ": lattice = \"glass\": the glass relaxes the whole body at once " +
                       "(common/geometry/glass.cpp) and cannot be made in slabs (foamgen " +
                       "--stream); use cubic or hcp, or foamgen without --stream");
    R.lattice = lattice_layout(b.shape, R.spacing, plan.kind, plan.rotation);
    if (shared[bi])
      walks.push_back(std::move(*shared[bi]));
    else
      walks.emplace_back(b.shape, R.lattice, plan.offset, so.slab_sites);
    const SlabWalk& W = walks.back();
    R.lattice_sites = W.sites();
    if (R.lattice_sites == 0)
      throw InputError(key + ": no particles: spacing = " + num(R.spacing * 1e3) +
                       " mm puts no lattice site inside the body; use a finer spacing");
    R.seconds_lattice = since(t0);
    volume_warning(b, R, G.warnings);
    base_kept[bi] = R.lattice_sites;
    if (b.foam && b.foam->model == "p-alpha") {
      homogenised_foam(scene, b, key, R,
                       [&](const FoamParams& fp, const PoreSet& ps, const std::string& fkey) {
                         return cut_foam_slabs(W, ps, fp, fkey, 0.005, comm).density_count;
                       });
    } else if (b.foam) {
      std::string fkey = key + " foam";
      mirrored_foam_warning(scene, b, G.warnings);
      t0 = Clock::now();
      R.foam = validate_foam(*b.foam, fkey);
      R.pores = generate_pores(*R.foam, b.shape);
      R.cut = cut_foam_slabs(W, *R.pores, *R.foam, fkey, 0.005, comm);
      base_kept[bi] = R.cut->kept;
      R.seconds_foam = since(t0);
      if (opt.foam_stats) {
        t0 = Clock::now();
        R.stats = foam_pore_stats(b.shape, *R.pores, *R.cut, *R.foam, opt.stats);
        R.seconds_stats = since(t0);
      }
      // The pores at the cut's radii for the later walks (built after the statistics, whose
      // own index and pore pairs would otherwise sit beside it).
      pores[bi] = std::make_unique<PoreIndex>(R.pores->center, R.cut->radii);
      edge[bi] = pore_block_edge(*R.pores, R.lattice);
    }
    G.bodies.push_back(std::move(R));
  }

  // The bodies whose bounds overlap body t's, in index order: generate's pairs (a < b) reach
  // body t in that order, and each sees t's particles after the cuts of those before it.
  std::vector<std::vector<std::size_t>> others(nb);
  for (std::size_t t = 0; t < nb; ++t)
    for (std::size_t o = 0; o < nb; ++o)
      if (o != t &&
          shape_bounds(scene.bodies[t].shape).overlaps(shape_bounds(scene.bodies[o].shape)))
        others[t].push_back(o);
  auto cuts_it = [&](std::size_t o, std::size_t t) {
    return lists(scene.bodies[o].cuts, scene.bodies[t].name);
  };
  // Walks body t's sites slab by slab: f(slab, keep) with keep[s] = site s is kept (its own
  // checks and every body that cuts it), count(o) for each other body o its kept sites inside
  // o's shape at the time generate's pair with o sees them.
  std::vector<std::uint8_t> removed, keep;
  auto walk = [&](std::size_t t, auto&& f, std::vector<std::size_t>* inside) {
    const RunSpec& run = scene.run;
    walks[t].each([&](const BodyLattice& slab, std::size_t) {
      if (pores[t])
        cut_slab(slab, *pores[t], edge[t], removed);
      else
        removed.assign(slab.size(), 0);
      keep.assign(slab.size(), 0);
      for (std::size_t s = 0; s < slab.size(); ++s) {
        bool k = !removed[s] && (!run.any_symmetry() || modelled(run, slab.pos[s]));
        for (std::size_t q = 0; q < others[t].size() && k; ++q) {
          const std::size_t o = others[t][q];
          if (!shape_contains(scene.bodies[o].shape, slab.pos[s])) continue;
          if (inside) ++(*inside)[q];
          if (cuts_it(o, t)) k = false;
        }
        keep[s] = k;
      }
      f(slab, keep);
    });
  };

  // Counting: the sites each body keeps by its own checks and those in other bodies.
  std::vector<std::vector<std::size_t>> inside(nb);
  for (std::size_t t = 0; t < nb; ++t) {
    inside[t].assign(others[t].size(), 0);
    if (!scene.run.any_symmetry() && others[t].empty()) continue;
    std::size_t k = 0;
    const RunSpec& run = scene.run;
    walk(
        t,
        [&](const BodyLattice& slab, const std::vector<std::uint8_t>&) {
          for (std::size_t s = 0; s < slab.size(); ++s)
            k += !removed[s] && (!run.any_symmetry() || modelled(run, slab.pos[s]));
        },
        &inside[t]);
    base_kept[t] = std::size_t(comm.sum(std::uint64_t(k)));
    if (comm.distributed() && !inside[t].empty()) {
      std::vector<std::uint64_t> v(inside[t].begin(), inside[t].end());
      comm.allreduce(v.data(), int(v.size()), Comm::Op::sum);
      inside[t].assign(v.begin(), v.end());
    }
  }
  auto count_in = [&](std::size_t t, std::size_t o) {
    const auto it = std::find(others[t].begin(), others[t].end(), o);
    return inside[t][std::size_t(it - others[t].begin())];
  };
  // Overlaps between bodies, in generate's order: an error unless one cuts the other.
  for (std::size_t a = 0; a < nb; ++a)
    for (std::size_t b = a + 1; b < nb; ++b) {
      const BodySpec& A = scene.bodies[a];
      const BodySpec& B = scene.bodies[b];
      if (!shape_bounds(A.shape).overlaps(shape_bounds(B.shape))) continue;
      const std::size_t nab = count_in(a, b), nba = count_in(b, a);
      if (!nab && !nba) continue;
      if (check_overlap(scene, A, B, nab, nba))
        G.bodies[b].removed_by_cuts += nba;
      else
        G.bodies[a].removed_by_cuts += nab;
    }
  std::uint64_t total = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    BodyResult& R = G.bodies[bi];
    R.particles = base_kept[bi] - R.removed_by_cuts;
    total += R.particles;
    if (R.particles == 0) no_particles_left(scene, bi, R);
  }

  // The file's columns and metadata, then the rows slab by slab.
  ParticleStore& layout = G.store;
  add_particle_file_columns(layout);
  add_alpha_column(layout, G.bodies);
  for (const auto& b : scene.bodies)
    layout.meta.body_names.push_back(b.name);
  layout.meta.material_names = mat_names;
  layout.set_next_id(total);
  sink.begin(layout, total);
  ParticleStore rows;
  add_particle_file_columns(rows);
  add_alpha_column(rows, G.bodies);
  std::uint64_t w = 0;
  for (std::size_t bi = 0; bi < nb; ++bi) {
    BodyResult& R = G.bodies[bi];
    const std::uint64_t w_body = w;
    walk(
        bi,
        [&](const BodyLattice& slab, const std::vector<std::uint8_t>& kept) {
          std::uint64_t n = 0;
          for (auto v : kept)
            n += v;
          if (n == 0) return;
          rows.resize(0);
          rows.set_next_id(w);
          rows.resize(n);
          const BodyRows out(rows, scene, bi, R);
          std::uint64_t r = 0;
          for (std::size_t s = 0; s < slab.size(); ++s)
            if (kept[s]) out.set(r++, slab.pos[s]);
          sink.rows(rows);
          w += n;
        },
        nullptr);
    if (comm.sum(std::uint64_t(w - w_body)) != R.particles)
      throw RuntimeFailure("internal: body '" + R.name + "' gave " + std::to_string(w - w_body) +
                           " particles in slabs, " + std::to_string(R.particles) + " counted");
    const BodyRows out(rows, scene, bi, R);
    R.mass = out.m * double(R.particles);
  }
  for (const auto& R : G.bodies)
    if (R.stats)
      for (const auto& wmsg : R.stats->warnings)
        G.warnings.push_back("body '" + R.name + "': " + wmsg);
  G.count = total;
  G.seconds = since(t_all);
  return G;
}

} // namespace sph::geom

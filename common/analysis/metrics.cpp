#include "common/analysis/metrics.hpp"
#include "common/analysis/damage_pattern.hpp"

#include "common/analysis/balance.hpp"
#include "common/analysis/crater.hpp"
#include "common/analysis/debris.hpp"
#include "common/analysis/perforation.hpp"
#include "common/analysis/rod.hpp"
#include "common/analysis/unfold.hpp"
#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

namespace sph {

namespace {

constexpr double kMm = 1e3; // m -> mm
constexpr double kG = 1e3;  // kg -> g

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}
std::string fmtg(double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
std::string pct(double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%+.1f %%", 100 * v);
  return b;
}
Json vec_mm(const Vec3& v) {
  return Json::numbers({v[0] * kMm, v[1] * kMm, v[2] * kMm});
}
Json vec(const Vec3& v) {
  return Json::numbers({v[0], v[1], v[2]});
}

const std::set<std::string>& known_kinds() { // sorted, for the message
  static const std::set<std::string> k(metric_kinds().begin(), metric_kinds().end());
  return k;
}

bool has_particles(const ParticleStore& ps, const std::string& body) {
  int id = body_id(ps, body);
  if (id < 0 || !ps.has(col::body)) return false;
  const auto* b = ps.i32(col::body);
  for (std::uint64_t i = 0; i < ps.size(); ++i)
    if (b[i] == id) return true;
  return false;
}

struct Builder {
  MetricsReport& rep;
  void row(const std::string& section, const std::string& metric, const std::string& value,
           const std::string& exp = "", const std::string& err = "") {
    rep.rows.push_back({section, metric, value, exp, err});
  }
};

// measured vs experiment (both SI lengths) -> keys in `o`, a table row.
void compare_length(Json& o, Builder& b, const std::string& body, const std::string& key,
                    const std::string& label, double measured, const std::optional<double>& exp) {
  o[key + "_mm"] = measured * kMm;
  if (!exp) {
    b.row(body, label, fmt(measured * kMm, 3) + " mm");
    return;
  }
  o["experiment_" + key + "_mm"] = *exp * kMm;
  std::string err = "-";
  if (*exp != 0) {
    const double rel = (measured - *exp) / *exp;
    o[key + "_relative_error"] = rel;
    if (!o.contains("relative_error")) o["relative_error"] = rel;
    err = pct(rel);
  } else {
    o[key + "_absolute_error_mm"] = (measured - *exp) * kMm;
    err = fmt((measured - *exp) * kMm, 3) + " mm";
  }
  b.row(body, label, fmt(measured * kMm, 3) + " mm", fmt(*exp * kMm, 3) + " mm", err);
}

} // namespace

namespace {
/// The first body along the impact axis that is not the projectile ("" if none).
std::string first_target(const ParticleStore& state, const ImpactAxis& axis) {
  std::string best;
  if (!axis.known) return best;
  double first_t = std::numeric_limits<double>::infinity();
  for (const auto& b : state.meta.body_names) {
    if (b == axis.projectile || !has_particles(state, b)) continue;
    TargetGeometry g = target_geometry(state, b, axis);
    const double t = dot(g.impact_point - axis.origin, axis.direction);
    if (t > 0 && t < first_t) {
      first_t = t;
      best = b;
    }
  }
  return best;
}
} // namespace

double settling_metric(const ParticleStore& state, const Scene& scene, const StopSpec& st) {
  if (st.metric == "rod_length") // the anvil is a plane of the run: no images needed
    return measure_rod(state, st.body, scene.run, impact_axis(scene).direction).length;
  const HoleResult h = scene.run.any_symmetry()
                           ? scene_hole(unfold_symmetry(state, scene.run), scene, st.body)
                           : scene_hole(state, scene, st.body);
  return h.found ? h.outline.area_diameter : 0.0;
}

std::string WallOutcome::text() const {
  char b[400];
  std::snprintf(b, sizeof b,
                "perforated: %s (%s); rear face %.3g m/s (rest below %.3g m/s), debris approach "
                "energy %.3g %% of the initial %.4g J (rest below %.3g %%)%s",
                perforated ? "yes" : "no", reason.c_str(), rear_speed, rest_speed,
                100 * debris_fraction, initial_energy, 100 * debris_limit,
                at_rest ? ": at rest" : "");
  return b;
}

WallOutcome wall_outcome(const ParticleStore& state_in, const Scene& scene, const StopSpec& st) {
  const ParticleStore unfolded =
      scene.run.any_symmetry() ? unfold_symmetry(state_in, scene.run) : ParticleStore{};
  const ParticleStore& state = scene.run.any_symmetry() ? unfolded : state_in;
  ImpactAxis axis = impact_axis(scene);
  std::optional<Vec3> normal, point;
  PerforationCriteria crit;
  for (const auto& m : scene.metrics)
    if (m.body == st.body) {
      if (!normal && !point && (m.normal || m.impact_point)) {
        normal = m.normal;
        point = m.impact_point;
      }
      if (m.kind == "perforation") crit = m.perforation;
    }
  TargetGeometry g = target_geometry(state, st.body, axis, normal, point);
  HoleOptions ho;
  ho.plate.normal = g.normal;
  ho.impact_point = g.impact_point;
  const PlateView pv = make_plate_view(state, st.body, ho.plate);
  const HoleResult hole = measure_hole(state, pv, ho);
  const PerforationCall call = call_perforation(state, pv, hole, crit, ho.rays);
  WallOutcome w;
  w.perforated = call.perforated;
  w.reason = call.reason;

  const Vec3 n = pv.frame.n;
  const double* m = state.f64(col::mass);
  const double* vx = state.f64(col::vx);
  const double* vy = state.f64(col::vy);
  const double* vz = state.f64(col::vz);
  const Positions p0 = initial_positions(state);
  const Positions p = current_positions(state);
  // Rigid motion of the wall (the debris' momentum over the wall's mass) is not deformation.
  double mass = 0, mom = 0;
  for (auto i : pv.main) {
    mass += m[i];
    mom += m[i] * dot(Vec3{vx[i], vy[i], vz[i]}, n);
  }
  const double vmean = mass > 0 ? mom / mass : 0.0;
  for (auto i : pv.main) {
    const double w0 = dot(Vec3{p0.x[i], p0.y[i], p0.z[i]}, n);
    if (w0 > pv.rear0 + pv.spacing[i]) continue;
    w.rear_speed = std::max(w.rear_speed, std::abs(dot(Vec3{vx[i], vy[i], vz[i]}, n) - vmean));
  }
  // Initial kinetic energy from the scene's body velocities (of the particles still in the state,
  // for files that lack the run's record below); the largest of their speeds.
  const int wall = body_id(state, st.body);
  const std::int32_t* body = state.i32(col::body);
  std::vector<Vec3> v0(state.meta.body_names.size(), Vec3{0, 0, 0});
  double vmax = 0;
  for (std::size_t b = 0; b < v0.size(); ++b) {
    const int bi = scene.body_index(state.meta.body_names[b]);
    if (bi < 0) continue;
    v0[b] = scene.bodies[static_cast<std::size_t>(bi)].velocity;
    vmax = std::max(vmax, std::sqrt(dot(v0[b], v0[b])));
  }
  for (std::uint64_t i = 0; i < state.size(); ++i) {
    const auto b = static_cast<std::size_t>(body[i]);
    if (b < v0.size()) w.initial_energy += 0.5 * m[i] * dot(v0[b], v0[b]);
    if (body[i] == wall) continue;
    if (dot(Vec3{p.x[i], p.y[i], p.z[i]}, n) < pv.rear0) continue;
    const double u = vmean - dot(Vec3{vx[i], vy[i], vz[i]}, n); // relative to the wall
    if (u > 0) w.debris_energy += 0.5 * m[i] * u * u;
  }
  // The run's own record of it (runs of this version on): it counts what has left the run too.
  const auto ek0 = state.meta.attrs.find(kInitialKineticEnergy);
  if (ek0 != state.meta.attrs.end() && ek0->second > 0) w.initial_energy = ek0->second;
  w.rest_speed = st.rest_speed ? *st.rest_speed : st.rest_fraction * vmax;
  w.debris_limit = st.debris_energy_fraction;
  w.debris_fraction = w.initial_energy > 0 ? w.debris_energy / w.initial_energy : 0.0;
  w.at_rest = w.rear_speed < w.rest_speed && w.debris_fraction < w.debris_limit;
  return w;
}

void check_settling_metric(const Scene& scene, const StopSpec& st) {
  if (st.metric == "rod_length") anvil_axis(scene.run, impact_axis(scene).direction, st.body);
}

std::vector<MetricSpec> default_metrics(const ParticleStore& state, const ImpactAxis& axis) {
  std::vector<MetricSpec> out;
  for (const auto& b : state.meta.body_names) {
    if ((axis.known && b == axis.projectile) || !has_particles(state, b)) continue;
    TargetGeometry g = target_geometry(state, b, axis);
    MetricSpec m;
    m.body = b;
    m.kind = g.thin() ? "hole_diameter" : "crater_depth";
    out.push_back(m);
    m.kind = "perforation";
    out.push_back(m);
  }
  MetricSpec d;
  d.kind = "debris_cloud";
  d.body = first_target(state, axis);
  out.push_back(d);
  MetricSpec bal;
  bal.kind = "balance";
  out.push_back(bal);
  return out;
}

namespace {

/// What the metrics of one compute_metrics call share: the state, the report, and the plate and
/// rod analyses, one per body, that several metrics of a body read.
struct MetricRun {
  const ParticleStore& state;
  const MetricsContext& ctx;
  const MetricsOptions& opt;
  const std::vector<MetricSpec>& metrics;
  const ImpactAxis& axis;
  Json& root;
  Builder b;
  std::map<std::string, CraterResult> plates;
  std::map<std::string, TargetGeometry> geoms;
  std::map<std::string, CraterOptions> plate_opts;
  std::map<std::string, RodResult> rods;
  int debris_sections = 0;

  /// The plate analysis of the metric's body (hole, crater, perforation call), made once.
  const CraterResult& plate(const MetricSpec& ms) {
    auto it = plates.find(ms.body);
    if (it != plates.end()) return it->second;
    if (body_id(state, ms.body) < 0)
      throw InputError("metric '" + ms.kind + "': body '" + ms.body + "' is not in " +
                       ctx.state_name + " (its bodies: " + body_list(state) + ")");
    TargetGeometry g = target_geometry(state, ms.body, axis, ms.normal, ms.impact_point);
    geoms[ms.body] = g;
    CraterOptions co;
    co.plate = opt.plate;
    co.plate.normal = g.normal;
    co.impact_point = g.impact_point;
    co.rays = opt.rays;
    for (const auto& pm : metrics) // the criteria of the body's perforation metric
      if (pm.kind == "perforation" && pm.body == ms.body) {
        co.perforation = pm.perforation;
        break;
      }
    plate_opts[ms.body] = co;
    CraterResult r = measure_crater(state, ms.body, co);
    Json& o = root[ms.body];
    o["normal"] = vec(g.normal);
    o["impact_point_mm"] = vec_mm(g.impact_point);
    o["initial_thickness_mm"] = g.thickness * kMm;
    return plates.emplace(ms.body, std::move(r)).first->second;
  }

  /// The rod on an anvil (Taylor test) of the metric's body, measured once for both its metrics.
  const RodResult& rod(const MetricSpec& ms) {
    auto it = rods.find(ms.body);
    if (it != rods.end()) return it->second;
    RunSpec run;
    if (ctx.scene)
      run = ctx.scene->run;
    else
      stored_symmetry(state, run);
    RodResult r = measure_rod(state, ms.body, run, axis.direction);
    Json& o = root[ms.body];
    o["anvil_axis"] = std::string(1, "xyz"[r.wall_axis]);
    o["anvil_level_mm"] = r.wall * kMm;
    return rods.emplace(ms.body, std::move(r)).first->second;
  }
};

// One function a metric kind: its JSON keys under the body (or its section) and its table rows.
void metric_rod_length(MetricRun& run, const MetricSpec& ms) {
  Json& root = run.root;
  Builder& b = run.b;
  const RodResult& r = run.rod(ms);
  Json& o = root[ms.body];
  compare_length(o, b, ms.body, "rod_length", "rod length (from the anvil)", r.length,
                 ms.experiment);
  const double ratio = r.length / r.initial_length; // L0 >= half a spacing > 0
  o["initial_rod_length_mm"] = r.initial_length * kMm;
  o["rod_length_ratio"] = ratio;
  b.row(ms.body, "rod length / initial length", fmt(ratio, 3));
}

void metric_footprint_diameter(MetricRun& run, const MetricSpec& ms) {
  Json& root = run.root;
  Builder& b = run.b;
  const RodResult& r = run.rod(ms);
  Json& o = root[ms.body];
  compare_length(o, b, ms.body, "footprint_diameter", "footprint diameter (on the anvil)",
                 r.footprint_diameter, ms.experiment);
  o["rod_max_diameter_mm"] = r.max_diameter * kMm;
  o["initial_rod_diameter_mm"] = r.initial_diameter * kMm;
  b.row(ms.body, "largest diameter of the rod", fmt(r.max_diameter * kMm, 3) + " mm");
}

void metric_hole_diameter(MetricRun& run, const MetricSpec& ms) {
  Json& root = run.root;
  Builder& b = run.b;
  const CraterResult& c = run.plate(ms);
  const HoleResult& h = c.hole;
  Json& o = root[ms.body];
  o["hole_found"] = h.found;
  compare_length(o, b, ms.body, "hole_diameter", "hole diameter (area-equivalent)",
                 h.outline.area_diameter, ms.experiment);
  o["hole_diameter_min_mm"] = h.outline.feret_min * kMm;
  o["hole_diameter_max_mm"] = h.outline.feret_max * kMm;
  o["hole_diameter_profile_mean_mm"] = h.outline.profile_mean_diameter * kMm;
  o["hole_area_mm2"] = h.outline.area * kMm * kMm;
  o["hole_centre_mm"] = vec_mm(h.centre);
  o["hole_open"] = h.open;
  o["holes"] = static_cast<unsigned long>(h.holes);
  o["plate_mass_g"] = h.plate_mass * kG;
  o["detached_mass_g"] = h.detached_mass * kG;
  o["detached_particles"] = static_cast<unsigned long>(h.detached_particles);
  if (!h.note.empty()) o["hole_note"] = h.note;
  if (h.found) {
    b.row(ms.body, "hole diameter min / max (Feret)",
          fmt(h.outline.feret_min * kMm, 3) + " / " + fmt(h.outline.feret_max * kMm, 3) + " mm");
    b.row(ms.body, "hole diameter, mean of profile",
          fmt(h.outline.profile_mean_diameter * kMm, 3) + " mm");
  } else {
    b.row(ms.body, "hole", h.note);
  }
}

void metric_crater_depth(MetricRun& run, const MetricSpec& ms) {
  Json& root = run.root;
  Builder& b = run.b;
  const CraterResult& c = run.plate(ms);
  Json& o = root[ms.body];
  o["crater_found"] = c.found;
  compare_length(o, b, ms.body, "crater_depth", "crater depth", c.depth, ms.experiment);
  o["crater_depth_below_rim_mm"] = c.depth_below_rim * kMm;
  o["crater_diameter_mm"] = c.outline.area_diameter * kMm;
  o["crater_diameter_min_mm"] = c.outline.feret_min * kMm;
  o["crater_diameter_max_mm"] = c.outline.feret_max * kMm;
  o["crater_diameter_profile_mean_mm"] = c.outline.profile_mean_diameter * kMm;
  o["crater_volume_mm3"] = c.volume * kMm * kMm * kMm;
  o["crater_deepest_point_mm"] = vec_mm(c.deepest_point);
  if (!c.note.empty()) o["crater_note"] = c.note;
  if (c.found) {
    b.row(ms.body, "crater diameter (area-eq.; min / max)",
          fmt(c.outline.area_diameter * kMm, 3) + " mm (" + fmt(c.outline.feret_min * kMm, 2) +
              " / " + fmt(c.outline.feret_max * kMm, 2) + ")");
    b.row(ms.body, "crater volume", fmtg(c.volume * 1e9) + " mm3");
  }
}

void metric_perforation(MetricRun& run, const MetricSpec& ms) {
  const MetricsContext& ctx = run.ctx;
  Json& root = run.root;
  Builder& b = run.b;
  auto& plate_opts = run.plate_opts;
  CraterResult c = run.plate(ms);
  Json& o = root[ms.body];
  // A body that one can see through already in the first state (an open-cell foam's
  // channels) is perforated only by a through-hole wider than its initial see-through
  // opening by more than two lattice spacings (docs/metrics.md), or by detached spall.
  if (ctx.first && body_id(*ctx.first, ms.body) >= 0) {
    const CraterResult c0 = measure_crater(*ctx.first, ms.body, plate_opts[ms.body]);
    o["see_through_initially"] = c0.through_hole;
    if (c0.through_hole) {
      const double d0 = c0.hole.outline.area_diameter, d1 = c.hole.outline.area_diameter;
      const double sp = c0.spacing;
      o["initial_opening_mm"] = d0 * kMm;
      o["opening_mm"] = d1 * kMm;
      c.through_hole = c.through_hole && d1 > d0 + 2.0 * sp;
      c.perforated = c.through_hole || c.spall;
      if (!c.through_hole && c.call.through_hole) {
        c.call.through_hole = false;
        c.call.perforated = c.perforated;
        c.call.reason = c.spall ? c.call.reason.substr(c.call.reason.find("spall")) : "none";
      }
      b.row(ms.body, "see-through opening, first / this state",
            fmt(d0 * kMm, 3) + " / " + fmt(d1 * kMm, 3) + " mm (" +
                (c.through_hole ? "grown: perforated" : "not grown by 2 spacings") + ")");
    }
  }
  const PerforationCall& pc = c.call;
  o["perforated"] = c.perforated;
  o["perforation"] = c.perforated;
  o["perforation_reason"] = pc.reason;
  if (!pc.note.empty()) o["perforation_note"] = pc.note;
  o["through_hole"] = c.through_hole;
  o["through_gaps"] = static_cast<unsigned long>(pc.gaps);
  o["hole_width_mm"] = pc.hole_width * kMm;
  o["hole_min_width_mm"] = pc.hole_min_width * kMm;
  o["spall_detached"] = c.spall;
  o["spall_mass_g"] = c.spall_mass * kG;
  o["spall_fragments"] = static_cast<unsigned long>(c.spall_fragments);
  o["spall_min_mass_g"] = pc.spall_min_mass * kG;
  o["spall_min_particles"] = static_cast<long>(pc.spall_min_particles);
  o["loose_fragments_behind"] = static_cast<unsigned long>(pc.loose_fragments);
  o["loose_particles_behind"] = static_cast<unsigned long>(pc.loose_particles);
  o["loose_mass_behind_g"] = pc.loose_mass * kG;
  std::string v = c.perforated ? "yes (" + pc.reason + ")" : "no";
  if (!c.perforated && !pc.note.empty()) b.row(ms.body, "below the perforation limits", pc.note);
  if (ms.experiment_bool) {
    o["experiment_perforated"] = *ms.experiment_bool;
    o["perforation_matches"] = *ms.experiment_bool == c.perforated;
    b.row(ms.body, "perforated", v, *ms.experiment_bool ? "yes" : "no",
          *ms.experiment_bool == c.perforated ? "match" : "MISMATCH");
  } else {
    b.row(ms.body, "perforated", v);
  }
}

void metric_damage_pattern(MetricRun& run, const MetricSpec& ms) {
  const ParticleStore& state = run.state;
  Json& root = run.root;
  Builder& b = run.b;
  const auto& geoms = run.geoms;
  run.plate(ms); // the plate's normal and impact point
  const TargetGeometry& g = geoms.at(ms.body);
  const double sp = run.plate(ms).spacing;
  const DamagePatternResult d =
      measure_damage_pattern(state, ms.body, g.normal, g.impact_point, 0.5, 2.0 * sp);
  Json& o = root[ms.body];
  Json dp = Json::object();
  dp["damaged_particles"] = static_cast<unsigned long>(d.damaged);
  dp["radius_mean_mm"] = d.radius_mean * kMm;
  dp["radius_max_mm"] = d.radius_max * kMm;
  dp["noise_floor"] = d.noise_floor;
  for (int m = 2; m <= 6; m += 2) {
    dp["amplitude_" + std::to_string(m)] = d.amplitude[m];
    dp["phase_" + std::to_string(m) + "_deg"] = d.phase_deg[m];
  }
  o["damage_pattern"] = dp;
  b.row(ms.body, "damaged particles (D >= 0.5), mean / max radius",
        std::to_string(d.damaged) + ", " + fmt(d.radius_mean * kMm, 3) + " / " +
            fmt(d.radius_max * kMm, 3) + " mm");
  b.row(ms.body, "damage 4-fold / 6-fold amplitude (noise)",
        fmt(d.amplitude[4], 3) + " at " + fmt(d.phase_deg[4], 3) + " deg / " +
            fmt(d.amplitude[6], 3) + " at " + fmt(d.phase_deg[6], 3) + " deg (" +
            fmt(d.noise_floor, 2) + ")");
}

void metric_debris_cloud(MetricRun& run, const MetricSpec& ms) {
  const ParticleStore& state = run.state;
  const MetricsContext& ctx = run.ctx;
  const MetricsOptions& opt = run.opt;
  const ImpactAxis& axis = run.axis;
  Json& root = run.root;
  Builder& b = run.b;
  const auto& geoms = run.geoms;
  DebrisOptions d;
  d.direction = axis.direction;
  d.pieces.link_factor = opt.plate.link_factor;
  d.pieces.break_failed = opt.plate.break_failed;
  for (const auto& name : state.meta.body_names)
    if (!(axis.known && name == axis.projectile) && has_particles(state, name))
      d.structures.push_back(name);
  // The cloud behind a target; for the projectile (the cloud it makes), behind the first
  // target along the axis.
  std::string behind = ms.body;
  if (!behind.empty() && body_id(state, behind) >= 0 && axis.known && behind == axis.projectile)
    behind = first_target(state, axis);
  if (!behind.empty()) {
    if (body_id(state, behind) < 0)
      throw InputError("metric 'debris_cloud': body '" + behind + "' is not in " + ctx.state_name +
                       " (its bodies: " + body_list(state) + ")");
    auto git = geoms.find(behind);
    TargetGeometry g = git != geoms.end()
                           ? git->second
                           : target_geometry(state, behind, axis, ms.normal, ms.impact_point);
    d.origin = g.rear_point;
  } else {
    d.origin = axis.origin;
    d.downstream_only = false;
  }
  DebrisResult r = analyse_debris(state, d);
  const std::string key = run.debris_sections++ == 0 ? "debris_cloud" : "debris_cloud_" + behind;
  Json& o = root[key];
  o["behind"] = behind;
  if (ms.body != behind) o["metric_body"] = ms.body;
  o["origin_mm"] = vec_mm(d.origin);
  o["direction"] = vec(r.direction);
  o["particles"] = static_cast<unsigned long>(r.particles);
  o["leading_edge_mm"] = r.leading_position * kMm;
  o["leading_edge_speed_km_s"] = r.leading_speed * 1e-3;
  o["length_mm"] = r.length * kMm;
  o["diameter_mm"] = r.diameter * kMm;
  o["centroid_speed_km_s"] = r.centroid_speed * 1e-3;
  o["fragments"] = static_cast<unsigned long>(r.fragments.size());
  o["mass_g"] = r.mass * kG;
  o["momentum_kg_m_s"] = vec(r.momentum);
  o["kinetic_energy_J"] = r.kinetic_energy;
  Json largest = Json::array();
  for (std::size_t k = 0; k < r.fragments.size() && k < 10; ++k)
    largest.push_back(r.fragments[k].mass * kG);
  o["largest_fragments_g"] = largest;
  Json hist = Json::array();
  for (const auto& bin : r.histogram) {
    Json h = Json::object();
    h["mass_min_g"] = bin.lo * kG;
    h["mass_max_g"] = bin.hi * kG;
    h["count"] = static_cast<unsigned long>(bin.count);
    h["mass_g"] = bin.mass * kG;
    hist.push_back(h);
  }
  o["fragment_mass_histogram"] = hist;
  Json by = Json::object();
  for (const auto& [name, s] : r.by_body) {
    Json& e = by[name];
    e["particles"] = static_cast<unsigned long>(s.particles);
    e["mass_g"] = s.mass * kG;
    e["momentum_kg_m_s"] = vec(s.momentum);
  }
  o["by_body"] = by;
  if (!r.note.empty()) o["note"] = r.note;
  const std::string sec = behind.empty() ? "debris cloud" : "debris behind " + behind;
  if (r.empty) {
    b.row(sec, "debris", r.note);
  } else {
    b.row(sec, "leading edge",
          fmt(r.leading_position * kMm, 2) + " mm at " + fmt(r.leading_speed * 1e-3, 3) + " km/s");
    b.row(sec, "length / diameter",
          fmt(r.length * kMm, 2) + " / " + fmt(r.diameter * kMm, 2) + " mm");
    b.row(sec, "fragments",
          std::to_string(r.fragments.size()) + " (largest " +
              fmtg(r.fragments.empty() ? 0.0 : r.fragments[0].mass * kG) + " g of " +
              fmtg(r.mass * kG) + " g)");
  }
}

void metric_balance(MetricRun& run, const MetricSpec&) {
  const ParticleStore& state = run.state;
  const MetricsContext& ctx = run.ctx;
  Json& root = run.root;
  Builder& b = run.b;
  const ParticleStore& first = ctx.first ? *ctx.first : state;
  BalanceResult bal = balance(first, state);
  Json& o = root["balance"];
  o["reference"] = ctx.first ? ctx.first_name : ctx.state_name;
  if (!ctx.first) o["note"] = "no earlier state: the balance is against the analysed state itself";
  o["time_first_us"] = bal.first.time * 1e6;
  o["time_last_us"] = bal.last.time * 1e6;
  o["particles_first"] = static_cast<unsigned long>(bal.first.particles);
  o["particles_last"] = static_cast<unsigned long>(bal.last.particles);
  o["mass_first_g"] = bal.first.mass * kG;
  o["mass_last_g"] = bal.last.mass * kG;
  o["mass_relative_change"] = bal.mass_rel ? Json(*bal.mass_rel) : Json();
  o["momentum_first_kg_m_s"] = vec(bal.first.momentum);
  o["momentum_last_kg_m_s"] = vec(bal.last.momentum);
  o["momentum_relative_change"] = bal.momentum_rel ? Json(*bal.momentum_rel) : Json();
  o["kinetic_energy_first_J"] = bal.first.e_kin;
  o["kinetic_energy_last_J"] = bal.last.e_kin;
  o["internal_energy_first_J"] = bal.first.e_int;
  o["internal_energy_last_J"] = bal.last.e_int;
  o["total_energy_first_J"] = bal.first.e_total;
  o["total_energy_last_J"] = bal.last.e_total;
  o["energy_relative_change"] = bal.energy_rel ? Json(*bal.energy_rel) : Json();
  Json by = Json::object();
  for (const auto& [name, t] : bal.last_by_body) {
    Json& e = by[name];
    e["mass_g"] = t.mass * kG;
    e["momentum_kg_m_s"] = vec(t.momentum);
    e["kinetic_energy_J"] = t.e_kin;
    e["internal_energy_J"] = t.e_int;
  }
  o["by_body_last"] = by;
  b.row("balance", "mass change", bal.mass_rel ? pct(*bal.mass_rel) : "-");
  b.row("balance", "momentum change |dp| / sum m|v0|",
        bal.momentum_rel ? pct(*bal.momentum_rel) : "-");
  b.row("balance", "energy change", bal.energy_rel ? pct(*bal.energy_rel) : "-");
  if (ctx.diagnostics && ctx.diagnostics->rows > 0) {
    Json dj = Json::object();
    const Diagnostics& dg = *ctx.diagnostics;
    for (const char* name : {"time", "mass", "px", "py", "pz", "e_kin", "e_int", "e_total"}) {
      const auto* c = dg.column(name);
      if (!c) continue;
      dj[std::string(name) + "_first"] = c->front();
      dj[std::string(name) + "_last"] = c->back();
    }
    if (const auto* c = dg.column("e_total"); c && std::isfinite(c->front()) && c->front() != 0) {
      const double rel = (c->back() - c->front()) / std::abs(c->front());
      dj["e_total_relative_change"] = rel;
      b.row("balance", "energy change (diagnostics.csv)", pct(rel));
    }
    dj["rows"] = static_cast<unsigned long>(dg.rows);
    o["diagnostics"] = dj;
  }
}

using MetricFn = void (*)(MetricRun&, const MetricSpec&);

/// The function of every kind of metric_kinds() (the scene's list of kinds).
const std::map<std::string, MetricFn>& metric_table() {
  static const std::map<std::string, MetricFn> table = [] {
    const std::map<std::string, MetricFn> t = {
        {"hole_diameter", metric_hole_diameter},
        {"crater_depth", metric_crater_depth},
        {"perforation", metric_perforation},
        {"debris_cloud", metric_debris_cloud},
        {"balance", metric_balance},
        {"rod_length", metric_rod_length},
        {"footprint_diameter", metric_footprint_diameter},
        {"damage_pattern", metric_damage_pattern},
    };
    for (const auto& k : metric_kinds())
      if (!t.count(k)) throw std::logic_error("metric kind '" + k + "' has no function");
    if (t.size() != metric_kinds().size())
      throw std::logic_error("a metric function of a kind that metric_kinds() does not list");
    return t;
  }();
  return table;
}

} // namespace

MetricsReport compute_metrics(const ParticleStore& state, const MetricsContext& ctx,
                              const std::vector<MetricSpec>& metrics_in,
                              const MetricsOptions& opt) {
  if (state.size() == 0) throw InputError("the state '" + ctx.state_name + "' has no particles");
  for (const auto& m : metrics_in)
    if (!known_kinds().count(m.kind)) {
      std::string valid;
      for (const auto& k : known_kinds())
        valid += (valid.empty() ? "" : ", ") + k;
      throw InputError("unknown metric kind '" + m.kind + "'; valid kinds: " + valid);
    }
  MetricsReport rep;
  Builder b{rep};
  ImpactAxis axis = ctx.scene ? impact_axis(*ctx.scene) : ImpactAxis{};
  if (!axis.known) axis = impact_axis(ctx.first ? *ctx.first : state);
  const std::vector<MetricSpec> metrics =
      metrics_in.empty() ? default_metrics(state, axis) : metrics_in;
  Json& root = rep.json;
  root = Json::object();
  {
    char h[200];
    std::snprintf(h, sizeof h, "metrics of %s (t = %.4g us, step %lld, %llu particles)",
                  ctx.state_name.c_str(), state.meta.time * 1e6,
                  static_cast<long long>(state.meta.step),
                  static_cast<unsigned long long>(state.size()));
    rep.header = h;
  }

  MetricRun run{state, ctx, opt, metrics, axis, root, b, {}, {}, {}, {}, 0};
  for (const auto& ms : metrics)
    metric_table().at(ms.kind)(run, ms);
  for (const auto& [body, c] : run.plates) {
    if (!c.hole.note.empty() && c.hole.found) rep.notes.push_back(body + ": " + c.hole.note);
  }
  return rep;
}

HoleResult scene_hole(const ParticleStore& state, const Scene& scene, const std::string& body,
                      const MetricsOptions& opt) {
  ImpactAxis axis = impact_axis(scene);
  std::optional<Vec3> normal, point;
  for (const auto& m : scene.metrics)
    if (m.body == body && (m.normal || m.impact_point)) {
      normal = m.normal;
      point = m.impact_point;
      break;
    }
  TargetGeometry g = target_geometry(state, body, axis, normal, point);
  HoleOptions ho;
  ho.plate = opt.plate;
  ho.plate.normal = g.normal;
  ho.impact_point = g.impact_point;
  ho.rays = opt.rays;
  return measure_hole(state, body, ho);
}

std::string MetricsReport::table() const {
  std::size_t w[5] = {7, 6, 5, 10, 5};
  const char* head[5] = {"section", "metric", "value", "experiment", "error"};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.section.size());
    w[1] = std::max(w[1], r.metric.size());
    w[2] = std::max(w[2], r.value.size());
    w[3] = std::max(w[3], r.experiment.size());
    w[4] = std::max(w[4], r.error.size());
  }
  auto line = [&](const std::string* c) {
    std::string s;
    for (int k = 0; k < 5; ++k) {
      std::string cell = c[k];
      if (k < 4) cell.resize(w[k], ' ');
      s += cell;
      if (k < 4) s += "  ";
    }
    while (!s.empty() && s.back() == ' ')
      s.pop_back();
    return s + "\n";
  };
  std::string out = header + "\n";
  std::string h[5] = {head[0], head[1], head[2], head[3], head[4]};
  out += line(h);
  std::size_t total = w[0] + w[1] + w[2] + w[3] + w[4] + 8;
  out += std::string(total, '-') + "\n";
  std::string last;
  for (const auto& r : rows) {
    std::string c[5] = {r.section == last ? "" : r.section, r.metric, r.value, r.experiment,
                        r.error};
    last = r.section;
    out += line(c);
  }
  for (const auto& n : notes)
    out += "note: " + n + "\n";
  return out;
}

} // namespace sph

#include "common/analysis/hole.hpp"

#include "common/core/error.hpp"

#include <cmath>
#include <limits>

namespace sph {

HoleResult measure_hole(const ParticleStore& ps, const std::string& body, const HoleOptions& opt) {
  PlateView pv = make_plate_view(ps, body, opt.plate);
  return measure_hole(ps, pv, opt);
}

HoleResult measure_hole(const ParticleStore& ps, const PlateView& pv, const HoleOptions& opt) {
  if (opt.rays < 8) throw InputError("hole measurement needs at least 8 rays");
  HoleResult r;
  r.body = pv.body;
  r.frame = pv.frame;
  r.normal = pv.frame.n;
  r.spacing = pv.s_min;
  r.plate_particles = pv.main.size();
  r.detached_particles = pv.detached.size();
  r.plate_mass = pv.main_mass;
  r.detached_mass = pv.detached_mass;
  const Footprint& fp = *pv.footprint;
  const double mid = 0.5 * (pv.front0 + pv.rear0);
  r.impact_point = opt.impact_point ? *opt.impact_point : pv.centroid0;
  const auto q0 = pv.frame.project(r.impact_point);

  r.through_holes = find_through_holes(ps, pv, opt.plate);
  r.holes = r.through_holes.size();

  std::array<double, 2> start = q0;
  // A gap narrower than a spacing at the impact point is a seam between lattice columns, not a
  // hole: an impact point on a lattice corner is uncovered as soon as the columns around it
  // move apart by a rounding, and the rays from it along the seams would measure a hole the
  // size of the disturbed region (tests/unit/analysis/test_perforation.cpp).
  if (fp.covered_within(q0, 0.5 * pv.s_min)) {
    if (r.through_holes.empty()) {
      r.note = "no hole: the impact point is covered by the plate";
      r.centre_uv = q0;
      r.centre = pv.frame.lift(q0[0], q0[1], mid);
      return r;
    }
    // The through-hole nearest to the impact point.
    double best = std::numeric_limits<double>::infinity();
    for (const auto& h : r.through_holes) {
      double d = std::hypot(h.seed[0] - q0[0], h.seed[1] - q0[1]);
      if (d < best) {
        best = d;
        start = h.seed;
      }
    }
    r.note = "the impact point is covered; measured the through-hole nearest to it";
  } else if (r.holes == 0) {
    r.holes = 1; // the gap at the impact point (may be open to the edge)
  }

  int escaped = 0;
  std::vector<double> prof = cast_profile(fp, start, opt.rays, &escaped);
  if (2 * escaped > opt.rays) {
    r.note = "no hole: the impact point lies outside the plate (" + std::to_string(escaped) +
             " of " + std::to_string(opt.rays) + " rays miss it)";
    r.perforated = !r.through_holes.empty();
    r.centre_uv = start;
    r.centre = pv.frame.lift(start[0], start[1], mid);
    return r;
  }
  OutlineMeasures m = measure_outline(start, prof, 1.5 * pv.s_max);
  for (int it = 0; it < opt.recentre_iterations && escaped == 0; ++it) {
    const auto c = m.centroid;
    if (std::hypot(c[0] - start[0], c[1] - start[1]) <= 0.25 * pv.s_min || fp.covered(c)) break;
    int esc2 = 0;
    auto prof2 = cast_profile(fp, c, opt.rays, &esc2);
    if (esc2 > 0) break;
    start = c;
    prof = std::move(prof2);
    m = measure_outline(start, prof, 1.5 * pv.s_max);
  }
  r.found = true;
  r.perforated = true;
  r.open = escaped > 0;
  if (r.open && r.note.empty())
    r.note = "the hole reaches the plate's edge (" + std::to_string(escaped) + " rays leave it)";
  r.centre_uv = start;
  r.centre = pv.frame.lift(start[0], start[1], mid);
  r.outline = m;
  r.profile = std::move(prof);
  return r;
}

} // namespace sph

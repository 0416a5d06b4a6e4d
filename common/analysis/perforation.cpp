#include "common/analysis/perforation.hpp"

#include "common/analysis/outline.hpp"
#include "common/core/columns.hpp"
#include "common/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace sph {

namespace {
std::string mm(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g mm", v * 1e3);
  return b;
}
std::string mg(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g mg", v * 1e6);
  return b;
}
} // namespace

double default_spall_min_mass(const ParticleStore& ps, const PlateView& pv) {
  const double* m = ps.f64(col::mass);
  const double* v0 = ps.has(col::vol0) ? ps.f64(col::vol0) : nullptr;
  double mass = 0, vol = 0;
  for (auto i : pv.particles) {
    mass += m[i];
    vol += v0 ? v0[i] : std::pow(pv.spacing[i], 3);
  }
  const double rho = vol > 0 ? mass / vol : 0.0;
  const double d = 0.25 * (pv.front0 - pv.rear0);
  return rho * std::numbers::pi / 6.0 * d * d * d;
}

PerforationCall call_perforation(const ParticleStore& ps, const PlateView& pv,
                                 const HoleResult& hole, const PerforationCriteria& crit,
                                 int rays) {
  if (!(crit.hole_min_spacings > 0)) throw InputError("hole_min_spacings must be positive");
  if (crit.spall_min_particles < 1) throw InputError("spall_min_particles must be at least 1");
  PerforationCall c;
  c.gaps = hole.through_holes.size();
  c.hole_min_width = crit.hole_min_spacings * pv.s_max;
  // Width of a gap: the minimum caliper width of its outline seen from inside, on the raw ray
  // profile (a smoothing arc of a spacing would close a gap one spacing wide). A ray that leaves
  // the footprint through a seam between two lattice columns says nothing about the gap's
  // width: it gets the longest of the rays that hit (all of them leaving: the plate is gone
  // round the point, and the width is the footprint's extent). The gap at the impact point
  // (which may reach the plate's edge) and every enclosed through-gap.
  // Seams between lattice columns up to a fifth of a spacing wide (a wall stretched by up to 20 %)
  // are closed for the width: a ray along a seam of a stretched region would otherwise run on
  // to where the seams close and measure the stretched region, not a gap
  // (Perforation.SeamsBetweenLatticeColumnsAreNotHoles).
  const double seam = 0.1 * pv.s_min;
  auto consider = [&](const std::array<double, 2>& centre) {
    const Footprint& fp = *pv.footprint;
    const int n = std::max(rays, 8);
    std::vector<double> prof(static_cast<std::size_t>(n));
    double longest = -1;
    for (int k = 0; k < n; ++k) {
      const double th = 2.0 * std::numbers::pi * k / n;
      prof[static_cast<std::size_t>(k)] = fp.cast(centre, {std::cos(th), std::sin(th)}, seam);
      if (std::isfinite(prof[static_cast<std::size_t>(k)]))
        longest = std::max(longest, prof[static_cast<std::size_t>(k)]);
    }
    const auto& bb = fp.bbox();
    if (longest < 0) longest = std::hypot(bb[2] - bb[0], bb[3] - bb[1]);
    for (double& r : prof)
      if (!std::isfinite(r)) r = longest;
    const OutlineMeasures om = measure_outline(centre, prof, 0.0);
    if (om.feret_min > c.hole_width) {
      c.hole_width = om.feret_min;
      c.hole_diameter = om.area_diameter;
    }
  };
  if (pv.footprint && !pv.footprint->empty()) {
    if (hole.perforated && hole.found) {
      c.gaps = std::max<std::size_t>(c.gaps, 1);
      consider(hole.centre_uv);
    }
    for (const auto& g : hole.through_holes)
      consider(g.seed);
  }
  // 1e-6 of a spacing: a gap exactly n spacings wide on the lattice counts.
  c.through_hole = c.hole_width >= c.hole_min_width - 1e-6 * pv.s_min;

  c.spall_min_mass = crit.spall_min_mass ? *crit.spall_min_mass : default_spall_min_mass(ps, pv);
  c.spall_min_particles = crit.spall_min_particles;
  const auto& pieces = pv.pieces.pieces;
  for (std::size_t k = 1; k < pieces.size(); ++k) {
    const Piece& p = pieces[k];
    if (!(dot(p.centroid, pv.frame.n) < pv.rear0)) continue;
    c.loose_fragments++;
    c.loose_particles += p.count;
    c.loose_mass += p.mass;
    if (p.mass > c.largest_loose_mass) {
      c.largest_loose_mass = p.mass;
      c.largest_loose_particles = p.count;
    }
    if (p.count >= static_cast<std::uint64_t>(c.spall_min_particles) &&
        p.mass >= c.spall_min_mass) {
      c.spall = true;
      c.spall_mass += p.mass;
      c.spall_fragments++;
    }
  }
  c.perforated = c.through_hole || c.spall;
  if (c.through_hole) c.reason = "through-hole " + mm(c.hole_width);
  if (c.spall)
    c.reason +=
        (c.reason.empty() ? "" : ", ") + std::string("spall ") + mg(c.spall_mass) +
        (c.spall_fragments > 1 ? " (" + std::to_string(c.spall_fragments) + " fragments)" : "");
  if (!c.perforated) {
    c.reason = "none";
    std::string n;
    if (c.gaps > 0) n = "widest through-gap " + mm(c.hole_width) + " < " + mm(c.hole_min_width);
    if (c.loose_fragments > 0)
      n += (n.empty() ? "" : "; ") + std::to_string(c.loose_particles) +
           " detached particles behind the rear face, largest piece " +
           std::to_string(c.largest_loose_particles) + " particles / " + mg(c.largest_loose_mass) +
           " (spall needs " + std::to_string(c.spall_min_particles) + " and " +
           mg(c.spall_min_mass) + ")";
    c.note = n;
  }
  return c;
}

} // namespace sph

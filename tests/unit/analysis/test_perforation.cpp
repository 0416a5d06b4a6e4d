// The perforation call on synthetic walls (10 x 10 x 2 mm, front face z = 0, impact from +z),
// each at two lattice spacings: a clean bulge, a crack that stops inside the wall, a lone
// missing column, single particles off the rear face are not perforations; a detached plug, a
// large spall scab and a clean through-hole are. The call must not change with the spacing.
#include "common/analysis/crater.hpp"
#include "common/analysis/metrics.hpp"
#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/scene/scene.hpp"
#include "tests/support/synthetic.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace sph;

namespace {

constexpr double mm = 1e-3;
constexpr double kRho = 2700;
const double kSpacings[] = {0.25 * mm, 0.2 * mm};

// The wall's lattice with keep(x) deciding which sites stay; move(x0) -> x the current position.
ParticleStore wall(double s, const std::function<bool(const Vec3&)>& keep = {}) {
  auto ps = make_snapshot_store({"projectile", "wall"});
  add_lattice_box(ps, 1, {-5 * mm, -5 * mm, -2 * mm}, {5 * mm, 5 * mm, 0}, s, kRho, {0, 0, 0},
                  keep);
  return ps;
}

// The lattice site nearest to v along an axis of the wall's lattice (sites at -5 mm + (i + 1/2) s).
double site(double v, double s) {
  return -5 * mm + (std::floor((v + 5 * mm) / s) + 0.5) * s;
}

// Moves the particles i in [from, size) by d (current positions only: x0 stays where they were).
void shift(ParticleStore& ps, std::uint64_t from, const Vec3& d, const Vec3& v = {0, 0, 0}) {
  for (auto i = from; i < ps.size(); ++i) {
    ps.f64(col::x)[i] += d[0];
    ps.f64(col::y)[i] += d[1];
    ps.f64(col::z)[i] += d[2];
    ps.f64(col::vx)[i] = v[0];
    ps.f64(col::vy)[i] = v[1];
    ps.f64(col::vz)[i] = v[2];
  }
}

CraterResult call(const ParticleStore& ps, const PerforationCriteria& crit = {}) {
  CraterOptions o;
  o.plate.normal = Vec3{0, 0, 1};
  o.impact_point = Vec3{0, 0, 0};
  o.perforation = crit;
  return measure_crater(ps, "wall", o);
}

} // namespace

TEST(Perforation, CleanBulgeIsNotPerforated) {
  for (double s : kSpacings) {
    auto ps = wall(s);
    // a 1 mm deep bulge, 2 mm wide: the lattice stretches but stays linked
    for (std::uint64_t i = 0; i < ps.size(); ++i) {
      const double r2 = std::pow(ps.f64(col::x)[i], 2) + std::pow(ps.f64(col::y)[i], 2);
      ps.f64(col::z)[i] -= 1.0 * mm * std::exp(-r2 / (4 * mm * mm));
    }
    auto r = call(ps);
    EXPECT_FALSE(r.perforated) << "spacing " << s << ": " << r.call.reason;
    EXPECT_FALSE(r.through_hole);
    EXPECT_FALSE(r.spall);
    EXPECT_EQ(r.call.reason, "none");
    EXPECT_EQ(r.call.loose_fragments, 0u);
    EXPECT_TRUE(r.found) << "the bulge leaves a crater on the front";
  }
}

TEST(Perforation, CrackThatDoesNotGoThroughIsNotPerforated) {
  for (double s : kSpacings) {
    // a slit two columns wide and 6 mm long through the front 1.4 mm of the 2 mm wall
    auto ps = wall(s, [&](const Vec3& x) {
      return !(std::abs(x[0]) < 0.75 * s && std::abs(x[1]) < 3 * mm && x[2] > -1.4 * mm);
    });
    auto r = call(ps);
    EXPECT_FALSE(r.perforated) << "spacing " << s << ": " << r.call.reason;
    EXPECT_EQ(r.call.gaps, 0u) << "the rear layers still cover the slit";
  }
}

TEST(Perforation, LoneMissingColumnsAreNotHoles) {
  for (double s : kSpacings) {
    // one lattice column missing through the whole thickness, and a slit one column wide and
    // 4 mm long: see-through gaps, but narrower than two spacings
    const double cx = site(2 * mm, s), sx = site(-2 * mm, s);
    auto ps = wall(s, [&](const Vec3& x) {
      const bool column = std::abs(x[0] - cx) < 0.5 * s && std::abs(x[1] - cx) < 0.5 * s;
      const bool slit = std::abs(x[0] - sx) < 0.5 * s && std::abs(x[1]) < 2 * mm;
      return !column && !slit;
    });
    auto r = call(ps);
    EXPECT_EQ(r.call.gaps, 2u) << "spacing " << s << ": the gaps are there";
    EXPECT_FALSE(r.through_hole) << "spacing " << s << ": width " << r.call.hole_width / s
                                 << " spacings";
    EXPECT_FALSE(r.perforated);
    EXPECT_LT(r.call.hole_width, 1.5 * s);
    EXPECT_NE(r.call.note.find("through-gap"), std::string::npos) << r.call.note;
  }
}

TEST(Perforation, SingleParticlesOffTheRearFaceAreNotSpall) {
  for (double s : kSpacings) {
    auto ps = wall(s);
    const auto before = ps.size();
    // 9 particles shed from the rear face, each alone, 3 spacings behind it
    for (double px : {-2.0, 0.0, 2.0})
      for (double py : {-2.0, 0.0, 2.0})
        add_particle(ps, 1, {px * mm, py * mm, -2 * mm - 3 * s}, s, kRho, {0, 0, -300});
    for (auto i = before; i < ps.size(); ++i)
      ps.f64(col::z0)[i] = -2 * mm + 0.5 * s; // they came from the rear layer
    auto r = call(ps);
    EXPECT_EQ(r.call.loose_fragments, 9u) << "spacing " << s;
    EXPECT_FALSE(r.spall) << "spacing " << s;
    EXPECT_FALSE(r.perforated);
    EXPECT_NE(r.call.note.find("9 detached particles"), std::string::npos) << r.call.note;
    // with the old rule (any piece) they were spall
    PerforationCriteria any;
    any.spall_min_particles = 1;
    any.spall_min_mass = 1e-12;
    EXPECT_TRUE(call(ps, any).spall);
  }
}

TEST(Perforation, DetachedPlugIsPerforated) {
  for (double s : kSpacings) {
    auto in_plug = [&](const Vec3& x) { return std::hypot(x[0], x[1]) < 1.5 * mm; };
    auto ps = wall(s, [&](const Vec3& x) { return !in_plug(x); });
    const auto before = ps.size();
    add_lattice_box(ps, 1, {-5 * mm, -5 * mm, -2 * mm}, {5 * mm, 5 * mm, 0}, s, kRho, {0, 0, 0},
                    in_plug);
    shift(ps, before, {0, 0, -3 * mm}, {0, 0, -500});
    auto r = call(ps);
    EXPECT_TRUE(r.perforated) << "spacing " << s;
    EXPECT_TRUE(r.through_hole);
    EXPECT_TRUE(r.spall) << "the plug is one fragment far above the limits";
    EXPECT_EQ(r.call.spall_fragments, 1u);
    EXPECT_NEAR(r.call.hole_width, 3 * mm, 2 * s);
    EXPECT_EQ(r.call.reason.rfind("through-hole", 0), 0u) << r.call.reason;
    EXPECT_NE(r.call.reason.find("spall"), std::string::npos) << r.call.reason;
  }
}

TEST(Perforation, LargeSpallScabIsPerforatedWithoutAHole) {
  for (double s : kSpacings) {
    // a scab 4 mm across and 0.6 mm thick leaves the rear face; the front stays whole
    auto in_scab = [&](const Vec3& x) {
      return std::hypot(x[0], x[1]) < 2 * mm && x[2] < -1.4 * mm;
    };
    auto ps = wall(s, [&](const Vec3& x) { return !in_scab(x); });
    const auto before = ps.size();
    add_lattice_box(ps, 1, {-5 * mm, -5 * mm, -2 * mm}, {5 * mm, 5 * mm, 0}, s, kRho, {0, 0, 0},
                    in_scab);
    const double scab_mass = static_cast<double>(ps.size() - before) * kRho * s * s * s;
    shift(ps, before, {0, 0, -1 * mm}, {0, 0, -200});
    auto r = call(ps);
    EXPECT_TRUE(r.perforated) << "spacing " << s;
    EXPECT_FALSE(r.through_hole);
    EXPECT_TRUE(r.spall);
    EXPECT_NEAR(r.spall_mass, scab_mass, 1e-9 * scab_mass);
    EXPECT_EQ(r.call.reason.rfind("spall", 0), 0u) << r.call.reason;
    // a limit above the scab's mass turns the call, and says why
    PerforationCriteria strict;
    strict.spall_min_mass = 2 * scab_mass;
    auto r2 = call(ps, strict);
    EXPECT_FALSE(r2.perforated);
    EXPECT_NE(r2.call.note.find("largest piece"), std::string::npos) << r2.call.note;
  }
}

TEST(Perforation, CleanThroughHoleIsPerforated) {
  for (double s : kSpacings) {
    auto ps = wall(s, [&](const Vec3& x) { return std::hypot(x[0], x[1]) >= 1.0 * mm; });
    auto r = call(ps);
    EXPECT_TRUE(r.perforated) << "spacing " << s;
    EXPECT_TRUE(r.through_hole);
    EXPECT_FALSE(r.spall);
    EXPECT_NEAR(r.call.hole_width, 2 * mm, 1.5 * s);
    EXPECT_NEAR(r.call.hole_diameter, 2 * mm, s);
    EXPECT_EQ(r.call.reason.rfind("through-hole", 0), 0u) << r.call.reason;
    // the same hole counts no longer when the limit is wider than it
    PerforationCriteria wide;
    wide.hole_min_spacings = 3 * mm / s;
    EXPECT_FALSE(call(ps, wide).perforated);
  }
}

// The impact point (0, 0) lies on a corner of the lattice's columns (an even number of them
// across): a stretch of the wall about it by a rounding (1e-9) or by 2 % opens the seams between
// the columns there, and a seam is no hole (it once was: the rays from the corner ran along the
// seams and measured a "through-hole" the size of the stretched region). A real hole at the same
// point still counts.
TEST(Perforation, SeamsBetweenLatticeColumnsAreNotHoles) {
  for (double s : kSpacings) {
    for (double strain : {1e-9, 0.02}) {
      // Stretched about the impact point only, as a wall is while a disturbance spreads from
      // it: the seams open within 2 mm and stay closed beyond.
      auto stretched = [&](ParticleStore ps) {
        for (std::uint64_t i = 0; i < ps.size(); ++i) {
          const double x = ps.f64(col::x)[i], y = ps.f64(col::y)[i];
          const double q = std::max(0.0, 1.0 - (x * x + y * y) / (4 * mm * mm));
          const double f = 1.0 + strain * q * q; // none from 2 mm out
          ps.f64(col::x)[i] = f * x;
          ps.f64(col::y)[i] = f * y;
        }
        return ps;
      };
      auto r = call(stretched(wall(s)));
      EXPECT_FALSE(r.perforated) << "spacing " << s << ", strain " << strain << ": "
                                 << r.call.reason;
      EXPECT_FALSE(r.through_hole);
      auto h = call(
          stretched(wall(s, [&](const Vec3& x) { return std::hypot(x[0], x[1]) >= 1.0 * mm; })));
      EXPECT_TRUE(h.perforated) << "spacing " << s << ", strain " << strain;
      EXPECT_NEAR(h.call.hole_width, 2 * mm, 1.5 * s);
    }
  }
}

TEST(Perforation, DefaultSpallLimitIsAQuarterThicknessSphere) {
  auto ps = wall(0.25 * mm);
  PlateOptions po;
  po.normal = Vec3{0, 0, 1};
  const PlateView pv = make_plate_view(ps, "wall", po);
  const double d = 0.5 * mm; // 2 mm / 4
  EXPECT_NEAR(default_spall_min_mass(ps, pv), kRho * M_PI / 6 * d * d * d, 1e-12);
  PerforationCriteria bad;
  bad.spall_min_particles = 0;
  EXPECT_THROW(call(ps, bad), InputError);
}

TEST(Perforation, MetricsJsonCarriesTheCallAndItsReason) {
  const double s = 0.25 * mm;
  auto ps = wall(s, [&](const Vec3& x) { return std::hypot(x[0], x[1]) >= 1.0 * mm; });
  MetricSpec ms;
  ms.kind = "perforation";
  ms.body = "wall";
  ms.normal = Vec3{0, 0, 1};
  ms.impact_point = Vec3{0, 0, 0};
  ms.experiment_bool = true;
  MetricsReport rep = compute_metrics(ps, MetricsContext{}, {ms});
  const Json* w = rep.json.find("wall");
  ASSERT_NE(w, nullptr);
  ASSERT_TRUE(w->contains("perforated"));
  EXPECT_TRUE(w->find("perforated")->boolean());
  EXPECT_TRUE(w->find("perforation")->boolean());
  EXPECT_EQ(w->find("perforation_reason")->str().rfind("through-hole", 0), 0u);
  EXPECT_TRUE(w->find("perforation_matches")->boolean());
  EXPECT_NEAR(w->find("hole_min_width_mm")->number(), 0.5, 1e-9);
  // the metric's own limits reach the call
  ms.perforation.hole_min_spacings = 12; // 3 mm > the 2 mm hole
  rep = compute_metrics(ps, MetricsContext{}, {ms});
  EXPECT_FALSE(rep.json.find("wall")->find("perforated")->boolean());
  EXPECT_EQ(rep.json.find("wall")->find("perforation_reason")->str(), "none");
}

// The run.stop probe's debris energy is a share of the run's initial kinetic energy: the run's
// own record of it (kInitialKineticEnergy, written by the solver) when the state has one, so the
// share does not grow as particles leave the run (out of the domain, a retired body); the sum
// over the particles still present otherwise (files of earlier versions).
TEST(Perforation, WallOutcomeMeasuresDebrisAgainstTheRunsInitialEnergy) {
  const double s = 0.25 * mm;
  const Scene scene = parse_scene(R"(
[scene]
name = "probe"
[discretization]
spacing = "0.25 mm"
[[body]]
name = "projectile"
material = "Al2024-T3"
shape = { type = "sphere", center = ["0 mm", "0 mm", "3 mm"], radius = "1 mm" }
velocity = ["0 km/s", "0 km/s", "-3 km/s"]
[[body]]
name = "wall"
material = "Al2024-T3"
shape = { type = "box", min = ["-5 mm", "-5 mm", "-2 mm"], max = ["5 mm", "5 mm", "0 mm"] }
[run]
end_time = "10 us"
stop = { metric = "perforation", body = "wall" }
)",
                                  "probe scene");
  ASSERT_TRUE(scene.run.stop.has_value());
  const Vec3 v{0, 0, -3000};
  auto ps = wall(s);
  const std::uint64_t n_wall = ps.size();
  add_lattice_box(ps, 0, {-1 * mm, -1 * mm, 2 * mm}, {1 * mm, 1 * mm, 4 * mm}, s, kRho, v);
  double ek = 0;
  for (auto i = n_wall; i < ps.size(); ++i)
    ek += 0.5 * ps.f64(col::mass)[i] * 9e6;
  ASSERT_GT(ek, 0.0);
  // Half the projectile has left the run (removed), the rest still approaches the wall.
  std::vector<std::uint8_t> keep(ps.size(), 1);
  for (auto i = n_wall; i < ps.size(); i += 2)
    keep[i] = 0;
  ps.keep(keep);
  const WallOutcome w_old = wall_outcome(ps, scene, *scene.run.stop);
  EXPECT_NEAR(w_old.initial_energy, 0.5 * ek, 0.01 * ek) << "without the record: what is left";
  ps.meta.attrs[kInitialKineticEnergy] = ek;
  const WallOutcome w = wall_outcome(ps, scene, *scene.run.stop);
  EXPECT_EQ(w.initial_energy, ek);
  EXPECT_NEAR(w.debris_fraction, 0.5, 0.01) << w.text();
  EXPECT_NEAR(w_old.debris_fraction, 1.0, 0.02) << w_old.text();
}

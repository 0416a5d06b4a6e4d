// Solid-mechanics validation, waves in uniaxial strain (an Al slab periodic laterally):
//  - the elastic longitudinal wave travels at c_L = sqrt((K + 4G/3)/rho0), K = rho0 c0^2;
//  - planar impact of elastic-perfectly-plastic Al: an elastic precursor at the Hugoniot elastic
//    limit HEL = Y (1 - nu)/(1 - 2 nu) = Y (K + 4G/3)/(2G), nu = (3K - 2G)/(2(3K + G)), then the
//    slower plastic wave.
// A flyer slab at speed v hits a target slab at rest (same material). The waves running into the
// target are measured in Lagrangian coordinates (layers by their initial z0), so front speeds are
// wave speeds relative to the undisturbed material. The flyer's rear release follows the fronts
// but does not reach them within the run.
#include "common/core/columns.hpp"
#include "common/physics/solver.hpp"
#include "sim_util.hpp"
#include "solid_util.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace sph;
using namespace sph::testing;

namespace {

constexpr double kDx = 1.0e-4; // 0.1 mm, h = 1.2 dx
constexpr int kLat = 10;       // 10 x 10 particles across the box: >= 3 neighbour cells per axis

} // namespace

TEST(SolidWaves, ElasticLongitudinalWaveSpeed) {
  const auto t0 = std::chrono::steady_clock::now();
  const Material& m = library_material("Al2024-T3", "m");
  const double K = m.rho0 * m.c0 * m.c0;
  const double cL = std::sqrt((K + 4.0 * m.G / 3.0) / m.rho0);
  // 20 m/s impact: particle velocity 10 m/s, axial stress rho0 cL 10 m/s = 0.18 GPa, von Mises
  // stress 2G (10 m/s)/cL = 88 MPa, far below the Johnson-Cook yield A = 369 MPa: elastic.
  const double v = 20.0;
  const int nf = 20, nt = 70;
  Scene sc =
      parse_scene(solid_scene({{"flyer", "Al2024-T3"}, {"target", "Al2024-T3"}},
                              "strength = true\nfailure = false\n", periodic_xy_run(kLat * kDx)),
                  "elastic-wave");
  ParticleStore ps = flyer_on_target(m.rho0, nf, nt, v, kDx, kLat);
  ps.meta.material_names = {"Al2024-T3"};
  Solver s(sc, ps);
  // Front: where v_z has risen half-way from 0 (ahead) to v/2 (behind).
  auto front = [&]() {
    auto L = layer_profile(s.particles(), 0.0, kDx, nt);
    return front_z0(
        L, [](const Layer& l) { return l.vz; }, 0.25 * v);
  };
  s.advance_to(1.5e-3 / cL);
  const double z1 = front(), t1 = s.time();
  s.advance_to(5.5e-3 / cL);
  const double z2 = front(), t2 = s.time();
  const double c = (z2 - z1) / (t2 - t1);
  double max_eps = 0;
  const double* ep = s.particles().f64(col::eps_p);
  for (std::uint64_t i = 0; i < s.particles().size(); ++i)
    max_eps = std::max(max_eps, ep[i]);
  std::printf("[solid] elastic wave: c = %.1f m/s vs sqrt((K+4G/3)/rho0) = %.1f m/s (%+.2f %%); "
              "bulk c0 = %.0f m/s; front %.3f -> %.3f mm; max eps_p = %g; %lld steps, %.1f s\n",
              c, cL, 100.0 * (c / cL - 1.0), m.c0, z1 * 1e3, z2 * 1e3, max_eps,
              (long long)s.step_count(), seconds_since(t0));
  EXPECT_EQ(max_eps, 0.0) << "the wave must stay elastic";
  // The cubic-spline lattice sum sum_j V_j z_ji dW/dz_i is 0.982 at h = 1.2 dx (not 1), which
  // slows the discrete wave by about that factor: expect ~ -1.7 %.
  EXPECT_NEAR(c / cL, 1.0, 0.02) << "c " << c << " expected " << cL;
}

TEST(SolidWaves, HugoniotElasticLimitPrecursorThenPlasticWave) {
  const auto t0 = std::chrono::steady_clock::now();
  const Material& m = library_material("Al2024-T3", "m");
  const double K = m.rho0 * m.c0 * m.c0;
  const double G = m.G, Y = m.Y0; // Y0 = 260 MPa (Steinberg 1996, 2024-T4)
  const double nu = (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G));
  const double hel = Y * (1.0 - nu) / (1.0 - 2.0 * nu);
  const double cL = std::sqrt((K + 4.0 * G / 3.0) / m.rho0);
  const double u_hel = hel / (m.rho0 * cL); // particle velocity behind the precursor, 29.5 m/s
  const double v = 200.0;                   // particle velocity v/2 = 3.4 u_hel
  const int nf = 25, nt = 80;
  Scene sc =
      parse_scene(solid_scene({{"flyer", "Al-epp"}, {"target", "Al-epp"}},
                              "strength = true\nfailure = false\n", periodic_xy_run(kLat * kDx),
                              "[materials.Al-epp]\nbase = \"Al2024-T3\"\n"
                              "strength_model = \"elastic-perfectly-plastic\"\n"),
                  "hel");
  ParticleStore ps = flyer_on_target(m.rho0, nf, nt, v, kDx, kLat);
  ps.meta.material_names = {"Al-epp"};
  Solver s(sc, ps);
  // Gauges at fixed Lagrangian stations (as a stress gauge in a plate-impact experiment): the
  // axial stress of the station's layer when plastic flow starts there is the precursor
  // amplitude. (At this resolution the two fronts are each ~1 mm wide and only ~1.5 mm apart at
  // the end, so a flat plateau between them is not resolved; its level is this hand-over stress.)
  struct Gauge {
    int layer;
    double onset = 0, t_onset = 0;
    bool yielded = false;
  };
  std::vector<Gauge> gauges = {{40}, {50}, {60}};
  auto watch = [&](const Solver& q) {
    const_cast<Solver&>(q).refresh_output_fields();
    auto L = layer_profile(q.particles(), 0.0, kDx, nt);
    for (Gauge& g : gauges)
      if (!g.yielded && L[g.layer].eps_p > 0.0) {
        g.yielded = true;
        g.onset = -L[g.layer].sigzz;
        g.t_onset = q.time();
      }
    return true;
  };
  struct Snap {
    double t, ze, zp, peak, eps_behind, between;
  };
  auto snap = [&]() {
    s.refresh_output_fields();
    auto L = layer_profile(s.particles(), 0.0, kDx, nt);
    Snap r{};
    r.t = s.time();
    r.peak = 0;
    for (const Layer& l : L)
      r.peak = std::min(r.peak, l.sigzz);
    // Elastic front: sigma_zz half-way to the HEL; plastic front: half-way from the HEL to the
    // peak stress behind it.
    r.ze = front_z0(
        L, [](const Layer& l) { return l.sigzz; }, -0.5 * hel);
    r.zp = front_z0(
        L, [](const Layer& l) { return l.sigzz; }, 0.5 * (-hel + r.peak));
    double sum = 0;
    int nsum = 0, nb = 0;
    for (const Layer& l : L) {
      if (l.z0 > r.zp && l.z0 < r.ze) sum += l.sigzz, ++nsum;
      if (l.z0 < r.zp - 3 * kDx && l.z0 > 3 * kDx) r.eps_behind += l.eps_p, ++nb;
    }
    r.between = nsum ? -sum / nsum : 0;
    if (nb) r.eps_behind /= nb;
    return r;
  };
  s.advance_to(3.0e-3 / cL, watch);
  const Snap a = snap();
  s.advance_to(7.0e-3 / cL, watch);
  const Snap b = snap();
  const double ce = (b.ze - a.ze) / (b.t - a.t), cp = (b.zp - a.zp) / (b.t - a.t);
  double amp = 0;
  for (const Gauge& g : gauges) {
    ASSERT_TRUE(g.yielded) << "no plastic flow at the gauge at z0 = " << (g.layer + 0.5) * kDx;
    amp += g.onset / double(gauges.size());
  }
  std::printf(
      "[solid] HEL: precursor (sigma_zz at the onset of plastic flow, gauges at z0 = 4.05 "
      "/ 5.05 / 6.05 mm) %.1f / %.1f / %.1f MPa, mean %.1f MPa vs Y(1-nu)/(1-2nu) = %.1f "
      "MPa (%+.2f %%); nu = %.4f, Y = %.0f MPa, u_HEL = %.1f m/s; mean sigma_zz between "
      "the fronts %.1f MPa; elastic front %.0f m/s (c_L %.0f, %+.1f %%), plastic front %.0f "
      "m/s, fronts at %.2f / %.2f mm; peak %.3f GPa, eps_p behind %.4f; %lld steps, %.1f "
      "s\n",
      gauges[0].onset * 1e-6, gauges[1].onset * 1e-6, gauges[2].onset * 1e-6, amp * 1e-6,
      hel * 1e-6, 100.0 * (amp / hel - 1.0), nu, Y * 1e-6, u_hel, b.between * 1e-6, ce, cL,
      100.0 * (ce / cL - 1.0), cp, b.ze * 1e3, b.zp * 1e3, -b.peak * 1e-9, b.eps_behind,
      (long long)s.step_count(), seconds_since(t0));
  for (const Gauge& g : gauges)
    EXPECT_NEAR(g.onset / hel, 1.0, 0.05) << "precursor " << g.onset << " Pa, HEL " << hel;
  // The precursor runs ahead at the elastic speed; the plastic wave follows, slower, carrying
  // several times the HEL, with plastic flow behind it.
  EXPECT_NEAR(ce / cL, 1.0, 0.03);
  EXPECT_LT(cp, 0.95 * ce);
  EXPECT_GT(b.ze - b.zp, 5 * kDx);
  EXPECT_GT(-b.peak, 2.5 * hel);
  EXPECT_GT(b.eps_behind, 1e-3);
}

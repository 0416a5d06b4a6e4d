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

struct WaveResult {
  double c, cL, max_eps;
};

// Speed of the elastic front of a 20 m/s Al2024-T3 flyer in a laterally periodic target.
WaveResult elastic_wave(bool correct) {
  const auto t0 = std::chrono::steady_clock::now();
  const Material& m = library_material("Al2024-T3", "m");
  const double K = m.rho0 * m.c0 * m.c0;
  const double cL = std::sqrt((K + 4.0 * m.G / 3.0) / m.rho0);
  // 20 m/s impact: particle velocity 10 m/s, axial stress rho0 cL 10 m/s = 0.18 GPa, von Mises
  // stress 2G (10 m/s)/cL = 88 MPa, far below the Johnson-Cook yield A = 369 MPa: elastic.
  const double v = 20.0;
  const int nf = 20, nt = 70;
  Scene sc = parse_scene(solid_scene({{"flyer", "Al2024-T3"}, {"target", "Al2024-T3"}},
                                     std::string("strength = true\nfailure = false\n") +
                                         (correct ? "velocity_gradient_correction = true\n" : ""),
                                     periodic_xy_run(kLat * kDx)),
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
  for (std::uint64_t i = 0; i < s.owned_count(); ++i)
    max_eps = std::max(max_eps, ep[i]);
  std::printf("[solid] elastic wave%s: c = %.1f m/s vs sqrt((K+4G/3)/rho0) = %.1f m/s (%+.2f %%); "
              "bulk c0 = %.0f m/s; front %.3f -> %.3f mm; max eps_p = %g; %lld steps, %.1f s\n",
              correct ? " (gradient correction)" : "", c, cL, 100.0 * (c / cL - 1.0), m.c0,
              z1 * 1e3, z2 * 1e3, max_eps, (long long)s.step_count(), seconds_since(t0));
  return {c, cL, max_eps};
}

} // namespace

TEST(SolidWaves, ElasticLongitudinalWaveSpeed) {
  const auto [c, cL, max_eps] = elastic_wave(false);
  EXPECT_EQ(max_eps, 0.0) << "the wave must stay elastic";
  // The cubic-spline lattice sum sum_j V_j z_ji dW/dz_i is 0.982 at h = 1.2 dx (not 1), which
  // slows the discrete wave by about that factor: expect ~ -1.7 %.
  EXPECT_NEAR(c / cL, 1.0, 0.02) << "c " << c << " expected " << cL;
}

TEST(SolidWaves, GradientCorrectionRemovesTheStressRatePartOfTheWaveSpeedDeficit) {
  // The plain discrete operators each carry the lattice-sum factor f (c_plain = f c_L). The
  // normalised gradient takes f out of the deviatoric stress rate only (the density rate keeps
  // the plain divergence, the momentum sum is unchanged), so c_corr^2 = f (K f + 4G/3)/rho0:
  // c_corr / c_plain = sqrt((K f + 4G/3) / (f (K + 4G/3))).
  const Material& m = library_material("Al2024-T3", "m");
  const double K = m.rho0 * m.c0 * m.c0, G43 = 4.0 * m.G / 3.0;
  const auto plain = elastic_wave(false);
  const auto corr = elastic_wave(true);
  const double f = plain.c / plain.cL;
  const double predicted = std::sqrt((K * f + G43) / (f * (K + G43)));
  std::printf("[solid] elastic wave: corrected / plain speed %.5f, predicted %.5f (f = %.4f)\n",
              corr.c / plain.c, predicted, f);
  EXPECT_EQ(corr.max_eps, 0.0);
  EXPECT_NEAR(corr.c / corr.cL, 1.0, 0.02);
  EXPECT_GT(corr.c, plain.c);
  EXPECT_NEAR(corr.c / plain.c, predicted, 1e-3);
}

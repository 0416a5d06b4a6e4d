// Engine tests: exact uniform motion, planar shocks against the Hugoniot, energy and momentum
// conservation, restart identity, thread-count identity, quiet-particle identity.
#include "common/core/columns.hpp"
#include "common/io/h5file.hpp"
#include "common/physics/kernel.hpp"
#include "common/physics/solver.hpp"
#include "restart_util.hpp"
#include "sim_util.hpp"

#include <gtest/gtest.h>

#include <tuple>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <omp.h>

using namespace sph;
using namespace sph::testing;

namespace {

std::string base_scene(const std::string& physics, const std::string& run) {
  return R"(
[scene]
name = "test"
[discretization]
spacing = "0.1 mm"
[[body]]
name = "a"
material = "Al2024-T3"
shape = { type = "box", min = [0, 0, -0.01], max = [0.001, 0.001, 0] }
[[body]]
name = "b"
material = "Al2024-T3"
shape = { type = "box", min = [0, 0, 0], max = [0.001, 0.001, 0.01] }
[physics]
)" + physics +
         "\n[run]\n" + run + "\n";
}

ParticleStore two_slabs(double dx, int nlat, int nlen, double v) {
  ParticleStore ps;
  const double rho0 = library_material("Al2024-T3", "m").rho0;
  double L = nlat * dx;
  add_block(ps, {0, 0, -nlen * dx}, {L, L, 0}, dx, rho0, {0, 0, 0.5 * v}, 0, 0);
  add_block(ps, {0, 0, 0}, {L, L, nlen * dx}, dx, rho0, {0, 0, -0.5 * v}, 1, 0);
  ps.meta.body_names = {"a", "b"};
  ps.meta.material_names = {"Al2024-T3"};
  return ps;
}

void expect_same_state(const ParticleStore& a, const ParticleStore& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& c : a.columns()) {
    if (!(c.flags & kCheckpoint)) continue;
    ASSERT_TRUE(b.has(c.name)) << c.name;
    const auto& d = b.column(c.name);
    bool same = std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          const V& w = std::get<V>(d.data);
          return std::memcmp(v.data(), w.data(), v.size() * sizeof(v[0])) == 0;
        },
        c.data);
    EXPECT_TRUE(same) << "column " << c.name << " differs";
  }
}

struct ShockResult {
  double Us, p, up;
};

ShockResult planar_impact(double v, const std::string& physics = "") {
  const double dx = 1e-4;
  const int nlat = 9, nlen = 60;
  const double L = nlat * dx;
  // cfl 0.3: the 9-particle box was sized for the lists of that step (the skins grow with dt).
  std::string run = "end_time = 1\ncfl = 0.3\nperiodic = [\"x\", \"y\"]\nperiodic_min = [0, 0, 0]\n"
                    "periodic_max = [" +
                    std::to_string(L) + ", " + std::to_string(L) + ", 0]\n";
  Scene sc = parse_scene(base_scene("strength = false\nfailure = false\n" + physics, run), "test");
  Solver s(sc, two_slabs(dx, nlat, nlen, v));
  const double up = 0.5 * v;
  const auto& m = library_material("Al2024-T3", "m");
  const double Us_ref = m.c0 + m.s * up;
  // Shock front in slab b: the largest z where the material has been stopped (v_z > -up/2).
  auto front = [&]() { return shock_front_z(s.particles(), up); };
  const double t1 = 1.0e-3 / Us_ref, t2 = 3.5e-3 / Us_ref;
  s.advance_to(t1);
  double z1 = front(), tt1 = s.time();
  s.advance_to(t2);
  double z2 = front(), tt2 = s.time();
  // Lab-frame front speed is Us - up (the shocked material is at rest).
  ShockResult r;
  r.up = up;
  r.Us = (z2 - z1) / (tt2 - tt1) + up;
  // Mean pressure of the shocked region away from the impact face and the front.
  s.refresh_output_fields();
  const ParticleStore& ps = s.particles();
  double sum = 0;
  int cnt = 0;
  for (std::uint64_t i = 0; i < ps.size(); ++i) {
    double z = ps.f64(col::z)[i];
    if (z > 0.3 * z2 && z < 0.7 * z2) sum += ps.f64(col::p)[i], ++cnt;
  }
  r.p = sum / cnt;
  std::printf("planar impact %.0f m/s: Us %.1f m/s (Hugoniot %.1f), p %.4g GPa (Hugoniot %.4g), "
              "%lld steps\n",
              v, r.Us, Us_ref, r.p * 1e-9, m.rho0 * Us_ref * up * 1e-9, (long long)s.step_count());
  return r;
}

} // namespace

TEST(Solver, UniformMotionStaysExactlyUniform) {
  for (bool skip : {true, false}) {
    std::string run = std::string("end_time = 1\nquiet_skipping = ") + (skip ? "true" : "false");
    Scene sc = parse_scene(base_scene("strength = true\nfailure = true\n", run), "test");
    ParticleStore ps;
    add_block(ps, {0, 0, 0}, {1e-3, 1e-3, 1e-3}, 1e-4, 2785, {123.0, -45.0, 3900.0}, 0, 0);
    ps.meta.body_names = {"a"};
    ps.meta.material_names = {"Al2024-T3"};
    Solver s(sc, ps);
    for (int k = 0; k < 20; ++k)
      s.step();
    const ParticleStore& q = s.particles();
    for (std::uint64_t i = 0; i < q.size(); ++i) {
      ASSERT_EQ(q.f64(col::vx)[i], 123.0);
      ASSERT_EQ(q.f64(col::vy)[i], -45.0);
      ASSERT_EQ(q.f64(col::vz)[i], 3900.0);
      ASSERT_EQ(q.f64(col::rho)[i], 2785.0);
      ASSERT_EQ(q.f64(col::e)[i], 0.0);
      ASSERT_EQ(q.f64(col::sxx)[i], 0.0);
    }
  }
}

TEST(Solver, PlanarShockMatchesHugoniotAt2kms) {
  ShockResult r = planar_impact(2000.0);
  const auto& m = library_material("Al2024-T3", "m");
  const double Us = m.c0 + m.s * r.up, p = m.rho0 * Us * r.up;
  EXPECT_NEAR(r.Us / Us, 1.0, 0.02) << "Us " << r.Us << " expected " << Us;
  EXPECT_NEAR(r.p / p, 1.0, 0.03) << "p " << r.p << " expected " << p;
}

TEST(Solver, BalsaraSwitchKeepsThePlanarShockHugoniot) {
  // In a planar shock the flow is pure compression (curl 0): the switch leaves the viscosity on
  // and the shock keeps its Hugoniot: U_s within 0.5 % of it, p no further from it than without
  // the switch (measured 2026-12-19: U_s +0.11 % with, +0.72 % without; p -0.7 % both).
  const auto& m = library_material("Al2024-T3", "m");
  const ShockResult a = planar_impact(2000.0);
  const ShockResult b = planar_impact(2000.0, "viscosity_switch = \"balsara\"\n");
  const double Us = m.c0 + m.s * b.up, p = m.rho0 * Us * b.up;
  EXPECT_NEAR(b.Us / Us, 1.0, 0.005);
  EXPECT_LE(std::abs(b.p / p - 1.0), std::abs(a.p / p - 1.0) + 0.001);
}

TEST(Solver, PlanarShockMatchesHugoniotAt6kms) {
  ShockResult r = planar_impact(6000.0);
  const auto& m = library_material("Al2024-T3", "m");
  const double Us = m.c0 + m.s * r.up, p = m.rho0 * Us * r.up;
  EXPECT_NEAR(r.Us / Us, 1.0, 0.02) << "Us " << r.Us << " expected " << Us;
  EXPECT_NEAR(r.p / p, 1.0, 0.03) << "p " << r.p << " expected " << p;
}

namespace {
ParticleStore sphere_on_plate(double dx, double speed_factor = 1.0) {
  ParticleStore ps;
  const double rho = library_material("Al2024-T3", "m").rho0;
  add_block(ps, {-3e-3, -3e-3, -0.8e-3}, {3e-3, 3e-3, 0}, dx, rho, {0, 0, 0}, 0, 0);
  add_sphere(ps, {0, 0, 1.0e-3 + 0.6 * dx}, 1.0e-3, dx, rho, {0, 0, -3900 * speed_factor}, 1, 0);
  ps.meta.body_names = {"a", "b"};
  ps.meta.material_names = {"Al2024-T3"};
  return ps;
}

// A 1 mm block of body "a" far from the rest (10 mm along x), flying off along x at 10 times
// the sound speed: its skins reach the cap and its lists last at most 4 steps (0.6 h of room at
// about 0.25 h per step), so the common skin thickens (nothing else is changed: it never comes
// near the other bodies).
ParticleStore with_fast_block(ParticleStore ps, double dx) {
  const double rho = library_material("Al2024-T3", "m").rho0;
  add_block(ps, {10e-3, 0, 0}, {11e-3, 1e-3, 1e-3}, dx, rho, {53e3, 0, 0}, 0, 0);
  return ps;
}
} // namespace

TEST(Solver, EnergyAndMomentumConservedToRoundOffWithoutStrength) {
  Scene sc = parse_scene(base_scene("strength = false\nfailure = false\n", "end_time = 1"), "t");
  Solver s(sc, sphere_on_plate(2e-4));
  Diagnostics d0 = s.diagnostics();
  for (int k = 0; k < 150; ++k)
    s.step();
  Diagnostics d1 = s.diagnostics();
  ASSERT_GT(d1.e_int, 0.05 * d0.e_total()); // the impact converted real energy
  EXPECT_NEAR(d1.e_total() / d0.e_total(), 1.0, 1e-11);
  EXPECT_NEAR(d1.pz / d0.pz, 1.0, 1e-11);
  EXPECT_LT(std::fabs(d1.px) + std::fabs(d1.py), 1e-11 * std::fabs(d0.pz));
  EXPECT_EQ(d1.mass, d0.mass);
}

// Bodies of different lattice spacing: a fine sphere (0.1 mm) onto a coarse plate (0.3 mm).
ParticleStore fine_sphere_on_coarse_plate() {
  ParticleStore ps;
  const double rho = library_material("Al2024-T3", "m").rho0;
  add_block(ps, {-1.5e-3, -1.5e-3, -0.9e-3}, {1.5e-3, 1.5e-3, 0}, 3e-4, rho, {0, 0, 0}, 0, 0);
  add_sphere(ps, {0, 0, 0.65e-3}, 0.6e-3, 1e-4, rho, {0, 0, -2000}, 1, 0);
  ps.meta.body_names = {"a", "b"};
  ps.meta.material_names = {"Al2024-T3"};
  return ps;
}

TEST(Solver, MixedSpacingsConserveMomentumAndEnergy) {
  // Each pair's kernel uses h_ij = (h_i + h_j)/2, so the pair forces are equal and opposite
  // between particles of different h too (with h_i alone, i would push j with another force
  // than j pushes i, and i could see j without j seeing i).
  Scene sc = parse_scene(
      base_scene("strength = false\nfailure = false\n", "end_time = 1\nquiet_skipping = false"),
      "t");
  Solver s(sc, fine_sphere_on_coarse_plate());
  const Diagnostics d0 = s.diagnostics();
  for (int k = 0; k < 120; ++k)
    s.step();
  const Diagnostics d1 = s.diagnostics();
  ASSERT_GT(d1.e_int, 0.05 * d0.e_total()); // they met
  EXPECT_NEAR(d1.pz / d0.pz, 1.0, 1e-11);
  EXPECT_LT(std::fabs(d1.px) + std::fabs(d1.py), 1e-11 * std::fabs(d0.pz));
  EXPECT_NEAR(d1.e_total() / d0.e_total(), 1.0, 1e-11);
}

// A particle file without the spacing column takes each body's spacing from the resolved scene
// (the single truth for it), not a guess from h.
TEST(Solver, AFileWithoutSpacingsTakesThemFromTheScenesBodies) {
  std::string text = base_scene("strength = false\nfailure = false\n", "end_time = 1");
  const std::string a = "name = \"a\"\nmaterial = \"Al2024-T3\"\n";
  text.replace(text.find(a), a.size(), a + "spacing = \"0.3 mm\"\n");
  const Scene sc = parse_scene(text, "t");
  ASSERT_EQ(sc.bodies[0].spacing, 3e-4);
  ParticleStore ps = fine_sphere_on_coarse_plate();
  ps.remove(col::spacing);
  double* h = ps.f64(col::h);
  for (std::uint64_t i = 0; i < ps.size(); ++i)
    h[i] *= 1.5 / 1.2; // h = 1.5 spacings: h/1.2 would not give the spacing back
  const Solver s(sc, std::move(ps));
  const ParticleStore& q = s.particles();
  ASSERT_TRUE(q.has(col::spacing));
  const double* sp = q.f64(col::spacing);
  const std::int32_t* b = q.i32(col::body);
  for (std::uint64_t i = 0; i < q.size(); ++i)
    ASSERT_EQ(sp[i], b[i] == 0 ? 3e-4 : 1e-4) << "particle " << i;
}

TEST(Solver, ListsOfAFineBodyNextToACoarseOneAreSizedToItsOwnSupport) {
  // j is listed for i when r < rl_i + rl_j (rl = 1.15 h): a fine particle inside the sphere
  // lists its fine neighbours within 2.3 h_fine = 0.276 mm (about 88 on the lattice), not
  // everything within the coarse plate's 2.3 h_coarse = 0.83 mm (about 2,300).
  Scene sc = parse_scene(base_scene("strength = false\nfailure = false\n", "end_time = 1"), "t");
  Solver s(sc, fine_sphere_on_coarse_plate());
  s.step();
  const ParticleStore& ps = s.particles();
  const double* x = ps.f64(col::x);
  const double* y = ps.f64(col::y);
  const double* z = ps.f64(col::z);
  std::uint64_t longest_fine = 0, checked = 0;
  for (std::uint64_t i = 0; i < s.owned_count(); ++i) {
    if (ps.i32(col::body)[i] != 1) continue;
    if (std::hypot(x[i], y[i], z[i] - 0.65e-3) > 0.3e-3) continue; // well inside the sphere
    longest_fine = std::max(longest_fine, std::uint64_t(s.grid().count(i)));
    ++checked;
  }
  ASSERT_GT(checked, 10u);
  EXPECT_GE(longest_fine, 80u);       // the whole support and skin ...
  EXPECT_LE(longest_fine, 100u);      // ... and not more
  EXPECT_GT(s.grid().cutoff(), 8e-4); // the cells are sized to the coarse plate
}

// The force loop compacts each list to the pairs inside the kernel support, r < h_i + h_j (four
// entries at a time where AVX2 is there, the rest one by one), and counts them: one pass's count
// is that of a brute-force search over every pair. Mixed spacings make lists of many lengths.
TEST(Solver, EachPassEvaluatesExactlyThePairsInsideTheKernelSupport) {
  Scene sc = parse_scene(
      base_scene("strength = false\nfailure = false\n", "end_time = 1\nquiet_skipping = false"),
      "t");
  Solver s(sc, fine_sphere_on_coarse_plate());
  for (int k = 0; k < 30; ++k) // into the impact, so that the lattices are no longer regular
    s.step();
  const std::uint64_t before = s.pair_evaluations();
  s.step(); // one force pass, at the positions the step ends with (kick 2 moves nothing)
  const std::uint64_t pass = s.pair_evaluations() - before;
  const ParticleStore& ps = s.particles();
  const double *x = ps.f64(col::x), *y = ps.f64(col::y), *z = ps.f64(col::z);
  const double* h = ps.f64(col::h);
  const std::uint64_t n = s.owned_count();
  std::uint64_t brute = 0;
  for (std::uint64_t i = 0; i < n; ++i)
    for (std::uint64_t j = 0; j < n; ++j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], dz = z[i] - z[j];
      const double hij = 0.5 * (h[i] + h[j]);
      brute += j != i && dx * dx + dy * dy + dz * dz < kernel_support2 * hij * hij;
    }
  ASSERT_GT(brute, 20 * n);
  EXPECT_EQ(pass, brute);
}

TEST(Solver, ArtificialStressVectorAndPowPathsAgree) {
  // n = 4 takes the vectorised integer-power path, n = 4 + 1e-12 the scalar pow path: the same
  // physics to round-off.
  auto run = [](const char* n) {
    Scene sc = parse_scene(base_scene(std::string("strength = true\nfailure = true\n"
                                                  "artificial_stress = { epsilon = 0.3, n = ") +
                                          n + " }\n",
                                      "end_time = 1"),
                           "t");
    Solver s(sc, sphere_on_plate(2.5e-4));
    for (int k = 0; k < 60; ++k)
      s.step();
    return s.diagnostics();
  };
  const Diagnostics a = run("4"), b = run("4.000000000001");
  ASSERT_GT(a.e_int, 1.0);
  EXPECT_NEAR(a.e_int / b.e_int, 1.0, 1e-8);
  EXPECT_NEAR(a.e_kin / b.e_kin, 1.0, 1e-8);
  EXPECT_EQ(a.step, b.step);
}

TEST(Solver, EnergyConservedWithStrengthAndFailure) {
  Scene sc = parse_scene(base_scene("strength = true\nfailure = true\n", "end_time = 1"), "t");
  Solver s(sc, sphere_on_plate(2e-4));
  Diagnostics d0 = s.diagnostics();
  for (int k = 0; k < 150; ++k)
    s.step();
  Diagnostics d1 = s.diagnostics();
  EXPECT_NEAR(d1.e_total() / d0.e_total(), 1.0, 1e-10);
}

TEST(Solver, RestartReproducesUninterruptedRunBitForBit) {
  // (with a fast block far away, so that the common list skin has thickened by the checkpoint;
  // cfl 0.3: the 30 steps before the checkpoint were chosen for that step)
  Scene sc =
      parse_scene(base_scene("strength = true\nfailure = true\n", "end_time = 1\ncfl = 0.3"), "t");
  Solver a(sc, with_fast_block(sphere_on_plate(2.5e-4, 3.0), 2.5e-4));
  for (int k = 0; k < 30; ++k)
    a.step();
  Solver b = restarted(a, sc, "restart_test");
  EXPECT_NE(a.cell_axes(), (CellAxes{2, 1, 0}));           // a plate: not the default order, so the
  EXPECT_EQ(b.cell_axes(), a.cell_axes());                 // checkpoint must have carried it
  EXPECT_GT(a.list_skin(), 0.1 * Solver::kSkinMin + 1e-9); // the impact thickened the skin, and
  EXPECT_EQ(b.list_skin(), a.list_skin());                 // the checkpoint carried it
  // and the lists' reference motion (the plate's debris moves: not 0), as its displacement
  EXPECT_NE(a.list_reference_velocity()[2], 0.0);
  EXPECT_NE(a.list_reference_displacement()[2], 0.0);
  EXPECT_EQ(b.list_reference_velocity(), a.list_reference_velocity());
  EXPECT_EQ(b.list_reference_displacement(), a.list_reference_displacement());
  for (int k = 0; k < 40; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.time(), b.time());
  expect_same_state(a.particles(), b.particles());
}

TEST(Solver, RestartCarriesTulerButcherDamage) {
  // Tuler-Butcher damage (sigma0 = 0, lambda = 1, K = 1e3 Pa s: test constants) accumulates in
  // the plate's tension; the checkpoint holds particles part-way to failure (0 < D < 1), and the
  // restarted run continues bit for bit, failures included.
  Scene sc = parse_scene(base_scene("strength = true\nfailure = true\n", "end_time = 1") +
                             "[materials.Al2024-T3]\nfailure_model = \"tuler-butcher\"\n"
                             "tb_sigma0 = 0\ntb_lambda = 1\ntb_K = 1e3\n",
                         "t");
  Solver a(sc, sphere_on_plate(2.5e-4));
  for (int k = 0; k < 40; ++k)
    a.step();
  auto count = [](const Solver& s, bool failed) {
    const ParticleStore& q = s.particles();
    const double* D = q.f64(col::damage);
    const std::uint8_t* f = q.u8(col::failed);
    std::uint64_t n = 0;
    for (std::uint64_t i = 0; i < s.owned_count(); ++i)
      n += failed ? f[i] != 0 : (D[i] > 0.0 && D[i] < 1.0 && !f[i]);
    return n;
  };
  const std::uint64_t partial = count(a, false), failed = count(a, true);
  Solver b = restarted(a, sc, "restart_tb_test");
  for (int k = 0; k < 40; ++k) {
    a.step();
    b.step();
  }
  std::printf("[solver] Tuler-Butcher restart: %llu particles part-damaged and %llu failed at "
              "the checkpoint, %llu failed 40 steps later\n",
              (unsigned long long)partial, (unsigned long long)failed,
              (unsigned long long)count(a, true));
  EXPECT_GT(partial, 0u);
  EXPECT_GT(count(a, true), failed); // particles fail after the restart too
  EXPECT_EQ(count(b, true), count(a, true));
  const std::uint64_t n = a.owned_count();
  ASSERT_EQ(b.owned_count(), n);
  EXPECT_EQ(std::memcmp(a.particles().f64(col::damage), b.particles().f64(col::damage),
                        n * sizeof(double)),
            0)
      << "damage differs after the restart";
  expect_same_state(a.particles(), b.particles());
}

TEST(Solver, ACheckpointWithABadCellAxisOrderIsRejected) {
  Scene sc = parse_scene(base_scene("", "end_time = 1"), "t");
  Solver a(sc, sphere_on_plate(2.5e-4));
  a.step();
  a.store_restart_attrs();
  for (double bad : {112.0, 9.0, -210.0, 21.5, 1e300}) {
    ParticleStore ps = a.particles();
    ps.meta.attrs["solver.cell_axes"] = bad;
    EXPECT_THROW(Solver(sc, std::move(ps)), InputError) << bad;
  }
  ParticleStore ok = a.particles();
  ok.meta.attrs["solver.cell_axes"] = 12.0; // x, y, z
  EXPECT_EQ(Solver(sc, std::move(ok)).cell_axes(), (CellAxes{0, 1, 2}));
}

TEST(Solver, TheListSkinFollowsHowLongTheListsLasted) {
  // The rule: thicker by a tenth of h after lists that lasted at most 4 steps, thinner after 16
  // or more, within the bounds.
  EXPECT_EQ(next_skin_tenths(3, 1), 4);
  EXPECT_EQ(next_skin_tenths(3, 4), 4);
  EXPECT_EQ(next_skin_tenths(Solver::kSkinMax, 2), Solver::kSkinMax);
  EXPECT_EQ(next_skin_tenths(5, 5), 5);
  EXPECT_EQ(next_skin_tenths(5, 15), 5);
  EXPECT_EQ(next_skin_tenths(5, 16), 4);
  EXPECT_EQ(next_skin_tenths(Solver::kSkinMin, 100), Solver::kSkinMin);
  // In a run: a block flying at 10 times the sound speed needs new lists every few steps even
  // with the skins sized to the speeds (FastParticlesGetSkinsForTheirSpeed: here they reach the
  // cap), so the common skin thickens; every list radius follows (rl = h + s/2 without variable h,
  // s from the common skin up to kSkinCapTenths h). The same set-up at rest builds no more lists
  // after the start and keeps the shortest skin.
  Scene sc = parse_scene(base_scene("", "end_time = 1"), "t");
  Solver rest(sc, sphere_on_plate(2.5e-4, 0.0));
  for (int k = 0; k < 60; ++k)
    rest.step();
  EXPECT_LE(rest.list_rebuilds(), 2u); // the first, and the one that leaves dormant bodies out
  EXPECT_EQ(rest.list_skin(), 0.1 * Solver::kSkinMin);
  Solver a(sc, with_fast_block(sphere_on_plate(2.5e-4), 2.5e-4));
  EXPECT_EQ(a.list_skin(), 0.1 * Solver::kSkinMin);
  for (int k = 0; k < 60; ++k)
    a.step();
  const double skin = a.list_skin();
  EXPECT_GT(skin, 0.1 * Solver::kSkinMin + 1e-9);
  const ParticleStore& ps = a.particles();
  const double* h = ps.f64(col::h);
  const double* rl = ps.f64("rl");
  for (std::uint64_t i = 0; i < ps.size(); ++i) {
    ASSERT_GE(rl[i], h[i] + 0.5 * (skin * h[i])) << i;
    ASSERT_LE(rl[i], h[i] + 0.5 * (0.1 * Solver::kSkinCapTenths * h[i])) << i;
  }
  // A checkpoint's skin is validated (exit 2, not a skin outside the bounds).
  a.store_restart_attrs();
  for (const char* k : {"solver.ref_vx", "solver.ref_dz"}) { // the reference motion: finite
    ParticleStore bad = a.particles();
    bad.meta.attrs[k] = std::numeric_limits<double>::quiet_NaN();
    EXPECT_THROW(Solver(sc, std::move(bad)), InputError) << k;
  }
  for (auto [skin, last] : {std::pair{9.0, 1.0}, {2.0, 1.0}, {4.5, 1.0}, {4.0, 1e9}, {4.0, -3.0}}) {
    ParticleStore bad = a.particles();
    bad.meta.attrs["solver.skin_tenths"] = skin;
    bad.meta.attrs["solver.last_build_step"] = last;
    EXPECT_THROW(Solver(sc, std::move(bad)), InputError) << skin << " " << last;
  }
}

TEST(Solver, FastParticlesGetSkinsForTheirSpeed) {
  // Three bodies far apart along x, none reaching another: one at rest, two moving along z at
  // +v and -v (so the median velocity, the lists' reference motion, is 0), v such that they
  // move 1/20 of h per step. The moving ones get skins for kSkinSteps steps of their speed, 2 N v
  // dt (0.8 h, under the cap), the one at rest keeps the common skin; lists then last about N steps
  // (with the common 0.3 h alone they would last about 3, 0.15 h / 0.05 h).
  // cfl 0.3: the speed below is chosen for that step (the skins are 2 N |v| dt).
  Scene sc = parse_scene(base_scene("strength = false\nfailure = false\n",
                                    "end_time = 1\ncfl = 0.3\nquiet_skipping = false"),
                         "t");
  const double dx = 2.5e-4, rho0 = library_material("Al2024-T3", "m").rho0;
  const double c0 = 5328.0; // about the sound speed: only sets v, not the expectations
  auto blocks = [&](double v) {
    ParticleStore ps;
    add_block(ps, {0, 0, 0}, {1e-3, 1e-3, 1e-3}, dx, rho0, {0, 0, 0}, 0, 0);
    add_block(ps, {4e-3, 0, 0}, {5e-3, 1e-3, 1e-3}, dx, rho0, {0, 0, v}, 1, 0);
    add_block(ps, {8e-3, 0, 0}, {9e-3, 1e-3, 1e-3}, dx, rho0, {0, 0, -v}, 1, 0);
    ps.meta.body_names = {"a", "b"};
    ps.meta.material_names = {"Al2024-T3"};
    return ps;
  };
  Solver s(sc, blocks(0.45 * c0));
  s.step(); // the first lists, at dt = 0: the common skin for all
  std::uint64_t builds = s.list_rebuilds();
  int k = 1;
  while (s.list_rebuilds() == builds && k < 40)
    s.step(), ++k;
  ASSERT_GT(s.list_rebuilds(), builds) << "no list build in 40 steps";
  // Just built, in this step (its dt); no forces act, so v is that of the build.
  const ParticleStore& ps = s.particles();
  const double* h = ps.f64(col::h);
  const double* rl = ps.f64("rl");
  const double* vz = ps.f64(col::vz);
  const double dt = s.last_dt();
  const double sk = s.list_skin(); // 0.4 h: the first lists lasted 3 steps
  int moving = 0;
  for (std::uint64_t i = 0; i < ps.size(); ++i) {
    if (vz[i] == 0.0) {
      ASSERT_EQ(rl[i], h[i] + 0.5 * (sk * h[i])) << i;
    } else {
      const double want = 2.0 * Solver::kSkinSteps * dt * std::abs(vz[i]);
      ASSERT_GT(want, (sk + 0.2) * h[i]); // the case meant: well above the common skin, under
                                          // the cap
      ASSERT_LT(want, 0.1 * Solver::kSkinCapTenths * h[i]);
      ASSERT_NEAR(rl[i], h[i] + 0.5 * want, 1e-12 * h[i]) << i;
      ++moving;
    }
  }
  EXPECT_GT(moving, 0);
  // From then on the lists last about kSkinSteps steps.
  builds = s.list_rebuilds();
  for (int j = 0; j < 40; ++j)
    s.step();
  const std::uint64_t more = s.list_rebuilds() - builds;
  EXPECT_GE(more, 40u / (Solver::kSkinSteps + 1));
  EXPECT_LE(more, 40u / (Solver::kSkinSteps - 2));
}

TEST(Solver, ThreadCountDoesNotChangeResults) {
  Scene sc = parse_scene(base_scene("strength = true\nfailure = true\n", "end_time = 1"), "t");
  int old = omp_get_max_threads();
  omp_set_num_threads(1);
  Solver a(sc, sphere_on_plate(2.5e-4));
  for (int k = 0; k < 40; ++k)
    a.step();
  omp_set_num_threads(2);
  Solver b(sc, sphere_on_plate(2.5e-4));
  for (int k = 0; k < 40; ++k)
    b.step();
  omp_set_num_threads(old);
  expect_same_state(a.particles(), b.particles());
}

TEST(Solver, QuietSkippingGivesIdenticalResults) {
  Scene on = parse_scene(
      base_scene("strength = true\nfailure = true\n", "end_time = 1\nquiet_skipping = true"), "t");
  Scene off = parse_scene(
      base_scene("strength = true\nfailure = true\n", "end_time = 1\nquiet_skipping = false"), "t");
  Solver a(on, sphere_on_plate(2.5e-4));
  Solver b(off, sphere_on_plate(2.5e-4));
  std::uint64_t min_active = a.particles().size();
  for (int k = 0; k < 60; ++k) {
    a.step();
    b.step();
    min_active = std::min(min_active, a.active_count());
  }
  EXPECT_LT(min_active, a.particles().size() / 2); // skipping really skipped work
  EXPECT_EQ(a.time(), b.time());
  expect_same_state(a.particles(), b.particles());
}

// The cells are sorted with the axis of the most occupied cell layers slowest, the fewest
// fastest (ties: z, y, x): a thin plate across its face, a rod along its length.
TEST(Solver, CellsAreSortedWithTheAxisOfMostLayersSlowest) {
  const double rho = library_material("Al2024-T3", "m").rho0;
  auto axes_of = [&](const Vec3& hi) {
    ParticleStore ps;
    add_block(ps, {0, 0, 0}, hi, 2.5e-4, rho, {0, 0, 0}, 0, 0);
    add_block(ps, {0, 0, -0.5e-3}, {1e-3, 1e-3, 0}, 2.5e-4, rho, {0, 0, 0}, 1, 0);
    ps.meta.body_names = {"a", "b"};
    ps.meta.material_names = {"Al2024-T3"};
    Solver s(parse_scene(base_scene("", "end_time = 1"), "t"), std::move(ps));
    s.step();
    return s.cell_axes();
  };
  EXPECT_EQ(axes_of({8e-3, 4e-3, 0.5e-3}), (CellAxes{0, 1, 2})); // wide in x, thin in z
  EXPECT_EQ(axes_of({4e-3, 8e-3, 0.5e-3}), (CellAxes{1, 0, 2}));
  EXPECT_EQ(axes_of({4e-3, 4e-3, 0.5e-3}), (CellAxes{1, 0, 2})); // x and y tie: y first
  EXPECT_EQ(axes_of({1e-3, 1e-3, 8e-3}), (CellAxes{2, 1, 0}));   // a rod along z
  EXPECT_EQ(axes_of({1e-3, 6e-3, 3e-3}), (CellAxes{1, 2, 0}));
}

// The impact of the pair-term store tests, with the store on (first) and off.
static std::pair<Scene, Scene> store_scenes() {
  const std::string ph =
      "strength = true\nfailure = true\nartificial_stress = { epsilon = 0.3, n = 4 }\n";
  return {
      parse_scene(base_scene(ph, "end_time = 1\nquiet_skipping = false"), "t"),
      parse_scene(base_scene(ph, "end_time = 1\nquiet_skipping = false\nstore_pair_terms = false"),
                  "t")};
}

// The compatible energy update's second pass takes the pair terms the force pass stored
// (run.store_pair_terms) or computes them again: the same values either way, so the same bits,
// also when the store is too small for every particle (those beyond it are recomputed).
TEST(Solver, StoredPairTermsGiveIdenticalResults) {
  const auto [on, off] = store_scenes();
  Solver a(on, sphere_on_plate(2.5e-4));
  Solver b(off, sphere_on_plate(2.5e-4));
  Solver c(on, sphere_on_plate(2.5e-4));
  c.limit_pair_store(64 * 1024); // room for some of the particles only
  for (int k = 0; k < 50; ++k) {
    a.step();
    b.step();
    c.step();
  }
  EXPECT_GT(a.diagnostics().e_int, 0.0);                     // the impact happened
  EXPECT_GT(a.pair_store_bytes(), 4 * c.pair_store_bytes()); // a stored every particle's terms
  EXPECT_GT(c.pair_store_bytes(), 0u);                       // c some
  EXPECT_EQ(b.pair_store_bytes(), 0u);                       // b none
  EXPECT_EQ(a.time(), b.time());
  expect_same_state(a.particles(), b.particles());
  EXPECT_EQ(a.time(), c.time());
  expect_same_state(a.particles(), c.particles());
}

// The energy sums slab by slab (force_pass: cell layers along the slowest axis, each slab's sums
// once its neighbours' accelerations are known, the store holding two slabs): the same results as
// the whole pass and as no store at all, with less store.
TEST(Solver, SlabbedEnergySumsGiveIdenticalResults) {
  const auto [on, off] = store_scenes();
  Solver whole(on, sphere_on_plate(2.5e-4));
  Solver slabs(on, sphere_on_plate(2.5e-4));
  Solver none(off, sphere_on_plate(2.5e-4));
  whole.set_slab_min(~std::uint64_t(0) / 4); // never: one slab
  slabs.set_slab_min(200);
  for (int k = 0; k < 50; ++k) {
    whole.step();
    slabs.step();
    none.step();
  }
  EXPECT_GT(whole.diagnostics().e_int, 0.0); // the impact happened
  EXPECT_EQ(whole.last_slabs(), 0u);
  EXPECT_GE(slabs.last_slabs(), 4u);
  EXPECT_EQ(none.last_slabs(), 0u); // no store: nothing to pipeline
  EXPECT_GT(slabs.pair_store_bytes(), 0u);
  EXPECT_LT(slabs.pair_store_bytes(), whole.pair_store_bytes() * 3 / 4); // two slabs' room
  EXPECT_EQ(whole.time(), slabs.time());
  expect_same_state(whole.particles(), slabs.particles());
  EXPECT_EQ(whole.time(), none.time());
  expect_same_state(whole.particles(), none.particles());
}

TEST(Solver, DormantBodiesSleepUntilReachedAndChangeNothing) {
  auto make = [] {
    ParticleStore ps;
    const double rho = library_material("Al2024-T3", "m").rho0;
    const double dx = 2.5e-4;
    add_block(ps, {-2e-3, -2e-3, -0.75e-3}, {2e-3, 2e-3, 0}, dx, rho, {0, 0, 0}, 0, 0);
    add_sphere(ps, {0, 0, 2.5e-3}, 0.8e-3, dx, rho, {0, 0, -3900}, 1, 0);
    add_block(ps, {10e-3, -1e-3, -1e-3}, {12e-3, 1e-3, 1e-3}, dx, rho, {0, 0, 0}, 2, 0);
    ps.meta.body_names = {"a", "b", "c"};
    ps.meta.material_names = {"Al2024-T3"};
    return ps;
  };
  const std::string three = R"(
[[body]]
name = "c"
material = "Al2024-T3"
shape = { type = "box", min = [0.01, -0.001, -0.001], max = [0.012, 0.001, 0.001] }
)";
  auto scene = [&](bool skip) {
    std::string s =
        base_scene("strength = true\nfailure = true\n",
                   std::string("end_time = 1\nquiet_skipping = ") + (skip ? "true" : "false"));
    return parse_scene(s.substr(0, s.find("[physics]")) + three + s.substr(s.find("[physics]")),
                       "t");
  };
  Solver a(scene(true), make());
  Solver b(scene(false), make());
  a.step();
  b.step();
  EXPECT_EQ(a.dormant_bodies(), 3); // all three at rest or in free flight, far apart
  EXPECT_EQ(b.dormant_bodies(), 0);
  for (int k = 0; k < 140; ++k) {
    a.step();
    b.step();
  }
  EXPECT_EQ(a.dormant_bodies(), 1);      // projectile and plate woke when they met; c sleeps
  EXPECT_GT(a.diagnostics().e_int, 0.0); // the impact happened
  EXPECT_EQ(a.time(), b.time());
  expect_same_state(a.particles(), b.particles());
}

TEST(Solver, RetiringABodyRemovesItsMainPieceAndKeepsItsDetachedDebris) {
  // Body a: a plate (8 x 8 x 2 particles) and two detached fragments of a (2 x 2 x 2 each), one
  // flying off, one at rest 1 mm away; body b elsewhere. Retiring a takes the plate only.
  const double rho = library_material("Al2024-T3", "m").rho0;
  const double dx = 1e-4;
  ParticleStore ps;
  add_block(ps, {0, 0, -2 * dx}, {8 * dx, 8 * dx, 0}, dx, rho, {0, 0, 0}, 0, 0);
  add_block(ps, {0, 0, -22 * dx}, {2 * dx, 2 * dx, -20 * dx}, dx, rho, {0, 0, -2000}, 0, 0);
  add_block(ps, {20 * dx, 0, 0}, {22 * dx, 2 * dx, 2 * dx}, dx, rho, {0, 0, 0}, 0, 0);
  add_block(ps, {0, 0, 40 * dx}, {4 * dx, 4 * dx, 44 * dx}, dx, rho, {0, 0, 0}, 1, 0);
  ps.meta.body_names = {"a", "b"};
  ps.meta.material_names = {"Al2024-T3"};
  for (std::uint64_t i = 0; i < ps.size(); ++i)
    ps.u64(col::id)[i] = 1000 + i; // plate 1000..1127, fragments 1128..1135, 1136..1143
  Solver s(parse_scene(base_scene("strength = true\nfailure = false\n",
                                  "end_time = 1\nquiet_skipping = false\n"),
                       "t"),
           ps);
  s.step();
  std::uint64_t debris = 0;
  ParticleStore gone = s.retire_body(0, &debris);
  ASSERT_EQ(gone.size(), 128u);
  EXPECT_EQ(debris, 16u);
  for (std::uint64_t i = 0; i < gone.size(); ++i) {
    EXPECT_LT(gone.u64(col::id)[i], 1128u);
    EXPECT_EQ(gone.i32(col::body)[i], 0);
  }
  ASSERT_EQ(s.owned_count(), 16u + 64u);
  std::uint64_t left_a = 0;
  for (std::uint64_t i = 0; i < s.owned_count(); ++i)
    if (s.particles().i32(col::body)[i] == 0) {
      ++left_a;
      EXPECT_GE(s.particles().u64(col::id)[i], 1128u);
    }
  EXPECT_EQ(left_a, 16u);
  s.step(); // the run goes on with the debris
  // Retiring a again takes the larger fragment... both weigh the same: the lower ids win.
  gone = s.retire_body(0, &debris);
  ASSERT_EQ(gone.size(), 8u);
  EXPECT_EQ(debris, 8u);
  for (std::uint64_t i = 0; i < gone.size(); ++i)
    EXPECT_LT(gone.u64(col::id)[i], 1136u);
  EXPECT_EQ(s.owned_count(), 8u + 64u);
}

TEST(Solver, DtInitialCapsOnlyTheFirstStep) {
  auto run = [](const std::string& extra) {
    Scene sc = parse_scene(base_scene("strength = true\nfailure = false\n",
                                      "end_time = 1\nquiet_skipping = false\n" + extra),
                           "test");
    Solver s(sc, two_slabs(1e-4, 4, 4, 200.0));
    s.step();
    const double dt1 = s.last_dt();
    const std::string lim1 = s.dt_limiter();
    s.step();
    return std::make_tuple(dt1, lim1, s.last_dt());
  };
  const auto [free1, free_lim, free2] = run("");
  const auto [cap1, cap_lim, cap2] = run("dt_initial = \"1e-12 s\"\n");
  EXPECT_GT(free1, 1e-10); // the CFL step of 0.1 mm aluminium is some nanoseconds
  EXPECT_EQ(cap1, 1e-12);
  EXPECT_EQ(cap_lim, "dt_initial");
  EXPECT_NE(free_lim, "dt_initial");
  EXPECT_GT(cap2, 100 * cap1); // later steps are back on the CFL limit
  EXPECT_NEAR(cap2, free2, 0.05 * free2);
  // Larger than the CFL step: no effect.
  const auto [big1, big_lim, big2] = run("dt_initial = \"1 s\"\n");
  EXPECT_EQ(big1, free1);
  (void)big_lim, (void)big2;
}

TEST(Solver, LoneHotParticleDoesNotLimitTheStep) {
  // A debris particle far from everything, hot (its sound speed far above the block's): with
  // no neighbour in its kernel it exchanges nothing, so the step is the block's own.
  auto make = [](bool with_lone) {
    ParticleStore ps = two_slabs(1e-4, 4, 4, 200.0);
    if (with_lone) {
      const double rho0 = library_material("Al2024-T3", "m").rho0;
      add_block(ps, {5e-3, 5e-3, 5e-3}, {5.1e-3, 5.1e-3, 5.1e-3}, 1e-4, rho0, {0, 0, -100.0}, 1, 0);
      ps.f64(col::e)[ps.size() - 1] = 5e7; // 50 MJ/kg
    }
    return ps;
  };
  Scene sc = parse_scene(
      base_scene("strength = true\nfailure = false\n", "end_time = 1\nquiet_skipping = false\n"),
      "test");
  Solver alone(sc, make(false)), with(sc, make(true));
  for (int k = 0; k < 3; ++k) {
    alone.step();
    with.step();
    EXPECT_EQ(with.last_dt(), alone.last_dt()) << "step " << k;
  }
  // The lone particle: found by its position, it flew ballistically with its state unchanged,
  // and its own CFL limit would have been far below the step taken.
  const ParticleStore& q = with.particles();
  std::uint64_t i = 0;
  while (q.f64(col::x)[i] < 4e-3)
    ++i;
  EXPECT_EQ(q.f64(col::vz)[i], -100.0);
  EXPECT_EQ(q.f64(col::e)[i], 5e7);
  const double h = q.f64(col::h)[i], c = q.f64(col::cs)[i];
  EXPECT_LT(0.3 * h / (c + 100.0 + 1.2 * c), 0.5 * alone.last_dt()) << "c " << c;
}

TEST(Solver, DensityFloorHoldsTheDensityOfAnExplodingCluster) {
  // A 3 x 3 x 3 cluster flying apart radially at up to 2 km/s: each particle's neighbours all
  // recede and the continuity sum lowers the density although the particles only separate
  // (without a floor to about a third of rho0 here; in a debris cloud, where a particle's
  // neighbours are themselves expanded, through zero, which stops the run). The floor holds it.
  auto run = [](const std::string& floor_line) {
    const double rho0 = library_material("Al2024-T3", "m").rho0, dx = 1e-4;
    ParticleStore ps;
    add_block(ps, {-1.5 * dx, -1.5 * dx, -1.5 * dx}, {1.5 * dx, 1.5 * dx, 1.5 * dx}, dx, rho0,
              {0, 0, 0}, 0, 0);
    for (std::uint64_t i = 0; i < ps.size(); ++i) {
      ps.f64(col::vx)[i] = 2e3 * ps.f64(col::x)[i] / dx;
      ps.f64(col::vy)[i] = 2e3 * ps.f64(col::y)[i] / dx;
      ps.f64(col::vz)[i] = 2e3 * ps.f64(col::z)[i] / dx;
      ps.f64(col::e)[i] = 1e6; // hot: positive pressure while it expands
    }
    ps.meta.body_names = {"a"};
    ps.meta.material_names = {"Al2024-T3"};
    Scene sc = parse_scene(base_scene("strength = false\nfailure = true\n" + floor_line,
                                      "end_time = 1\nquiet_skipping = false\n"),
                           "test");
    Solver s(sc, ps);
    s.advance_to(2e-7); // the outer particles travel 0.4 mm: out of each other's kernels
    double rmin = 1e300;
    for (std::uint64_t i = 0; i < s.owned_count(); ++i)
      rmin = std::min(rmin, s.particles().f64(col::rho)[i]);
    return rmin / rho0;
  };
  const double none = run("density_floor = 0\n"), half = run("density_floor = 0.5\n");
  std::printf("exploding cluster: lowest density %.3f rho0 without a floor, %.3f with 0.5\n", none,
              half);
  EXPECT_LT(none, 0.4);
  EXPECT_GT(none, 0.0);
  EXPECT_EQ(half, 0.5);
}

TEST(Solver, BalsaraSwitchLeavesSimpleShearAlone) {
  // A block in simple shear v_x = gamma y (hydro): the Monaghan-Gingold term acts in the pairs
  // that approach along their line and heats the block; with the Balsara switch (div v = 0, curl
  // gamma) it stays off. Rigid rotation, too: there v_ij . x_ij = 0 for every pair.
  auto heat = [](const std::string& physics, bool rotate) {
    Scene sc = parse_scene(base_scene("strength = false\nfailure = false\n" + physics,
                                      "end_time = 1\nquiet_skipping = false"),
                           "t");
    ParticleStore ps;
    const double dx = 1e-4, gam = 5e5;
    add_block(ps, {-5 * dx, -5 * dx, -5 * dx}, {5 * dx, 5 * dx, 5 * dx}, dx, 2785, {0, 0, 0}, 0, 0);
    for (std::uint64_t i = 0; i < ps.size(); ++i) {
      const double x = ps.f64(col::x)[i], y = ps.f64(col::y)[i];
      ps.f64(col::vx)[i] = rotate ? -gam * y : gam * y;
      ps.f64(col::vy)[i] = rotate ? gam * x : 0.0;
    }
    ps.meta.body_names = {"a"};
    ps.meta.material_names = {"Al2024-T3"};
    Solver s(sc, ps);
    const double e0 = s.diagnostics().e_int;
    for (int k = 0; k < 40; ++k)
      s.step();
    return (s.diagnostics().e_int - e0) / s.diagnostics().e_kin;
  };
  const double plain = heat("", false), sw = heat("viscosity_switch = \"balsara\"\n", false);
  const double rplain = heat("", true), rsw = heat("viscosity_switch = \"balsara\"\n", true);
  std::printf("simple shear: internal energy gained / kinetic %.3g without the switch, %.3g with "
              "it; rigid rotation %.3g / %.3g\n",
              plain, sw, rplain, rsw);
  EXPECT_GT(plain, 0.0);
  EXPECT_LT(std::abs(sw), 0.1 * plain);
  EXPECT_GT(rplain, 0.0);
  EXPECT_LT(std::abs(rsw), 0.1 * rplain);
}

TEST(Solver, CheckpointOfAnOlderVersionIsRefusedByName) {
  // A checkpoint without the list radii or the signal velocities (older sphsolve) is refused,
  // naming the column, instead of being restarted on guessed values.
  Scene sc = parse_scene(base_scene("strength = true\nfailure = true\n", "end_time = 1"), "t");
  Solver a(sc, sphere_on_plate(2.5e-4));
  for (int k = 0; k < 3; ++k)
    a.step();
  a.store_restart_attrs();
  for (const char* c : {"rl", "vsig"}) {
    ParticleStore ps = a.particles();
    ps.remove(c);
    try {
      Solver b(sc, ps);
      ADD_FAILURE() << "accepted a checkpoint without " << c;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("'") + c + "'"), std::string::npos)
          << e.what();
    }
  }
}

// The time-bin estimate (Solver::binned_particle_steps): two blocks at rest, apart, one at 2.5
// times the other's spacing. Every particle is evaluated each step (quiet skipping off); each one's
// own step is C h / (2 c_l) (a uniform solid at rest), so the coarse block's particles (2.5 times
// the step) are in bin 1 (every second step) and the fine one's in bin 0: bins would need n_fine +
// n_coarse / 2 of the n_fine + n_coarse evaluations of a step (the first step has no reference step
// and is not counted).
TEST(Solver, TimeBinEstimateOfTwoSpacings) {
  Scene sc = parse_scene(
      base_scene("strength = true\nfailure = false\n", "end_time = 1\nquiet_skipping = false"),
      "t");
  ParticleStore ps;
  const double rho0 = library_material("Al2024-T3", "m").rho0;
  const double dx = 1e-4;
  add_block(ps, {0, 0, -6 * dx}, {6 * dx, 6 * dx, 0}, dx, rho0, {0, 0, 0}, 0, 0);
  const std::uint64_t n_fine = ps.size();
  add_block(ps, {0, 0, 10 * dx}, {10 * dx, 10 * dx, 20 * dx}, 2.5 * dx, rho0, {0, 0, 0}, 1, 0);
  const std::uint64_t n_coarse = ps.size() - n_fine;
  ps.meta.body_names = {"a", "b"};
  ps.meta.material_names = {"Al2024-T3"};
  Solver s(sc, ps);
  constexpr int kSteps = 5;
  for (int k = 0; k < kSteps; ++k)
    s.step();
  const double n = double(n_fine + n_coarse);
  EXPECT_EQ(s.evaluated_particle_steps(), (kSteps - 1) * n);
  EXPECT_EQ(s.binned_particle_steps(), (kSteps - 1) * (double(n_fine) + 0.5 * double(n_coarse)));
}

// A particle that drifts through a symmetry plane is put back as its own mirror image
// (Solver::reflect_crossed), with its whole state reflected: position, velocity, deviatoric
// stress, and the rates the next prediction reads (acceleration, stress rate), so that it is the
// state of its partner in the mirrored problem. A small cluster thrown at the plane x = 0 at
// 1.5 km/s, crushed against its images until particles creep through the plane, against the full
// problem (the cluster and its mirror cluster, no plane): the half model's particles stay the
// full model's on the + side (with the rates left unreflected, the prediction after a crossing
// pushes the image the wrong way).
TEST(Solver, ACrossingOfASymmetryPlaneReflectsTheWholeState) {
  const double rho0 = library_material("Al2024-T3", "m").rho0;
  const double dx = 1e-4;
  const Vec3 v{-1500, 0, 300};
  auto run = [&](bool half) {
    Scene sc = parse_scene(base_scene("strength = true\nfailure = false\n",
                                      std::string("end_time = 1\nquiet_skipping = false\n") +
                                          (half ? "symmetry = [\"x\"]\n" : "")),
                           "t");
    ParticleStore ps;
    add_block(ps, {2 * dx, 2 * dx, 2 * dx}, {4 * dx, 4 * dx, 4 * dx}, dx, rho0, v, 0, 0);
    if (!half)
      add_block(ps, {-4 * dx, 2 * dx, 2 * dx}, {-2 * dx, 4 * dx, 4 * dx}, dx, rho0,
                {-v[0], v[1], v[2]}, 0, 0);
    ps.meta.body_names = {"a", "b"};
    ps.meta.material_names = {"Al2024-T3"};
    Solver s(sc, ps);
    for (int k = 0; k < 200; ++k) // the first crossing is at step 162 (the second at 212)
      s.step();
    ParticleStore own = s.particles(); // without the mirror images after the owned rows
    std::vector<std::uint8_t> keep(own.size(), 0);
    std::fill(keep.begin(), keep.begin() + std::ptrdiff_t(s.owned_count()), 1);
    own.keep(keep);
    return own;
  };
  const ParticleStore h = run(true), f = run(false);
  ASSERT_EQ(f.size(), 2 * h.size());
  double worst_v = 0;
  std::uint64_t crossed = 0;
  for (std::uint64_t i = 0; i < h.size(); ++i) {
    // the full model's particle on the + side nearest to it
    std::uint64_t best = 0;
    double d2 = 1e300;
    for (std::uint64_t j = 0; j < f.size(); ++j) {
      if (f.f64(col::x)[j] < 0) continue;
      const double a = f.f64(col::x)[j] - h.f64(col::x)[i], b = f.f64(col::y)[j] - h.f64(col::y)[i],
                   c = f.f64(col::z)[j] - h.f64(col::z)[i];
      if (a * a + b * b + c * c < d2) d2 = a * a + b * b + c * c, best = j;
    }
    EXPECT_LT(std::sqrt(d2), 1e-9 * dx) << "particle " << i;
    crossed += f.u64(col::id)[best] != h.u64(col::id)[i]; // the partner took its place
    for (const char* c : {col::vx, col::vy, col::vz})
      worst_v = std::max(worst_v, std::fabs(f.f64(c)[best] - h.f64(c)[i]));
  }
  EXPECT_GT(crossed, 0u) << "no particle crossed the plane: the test tests nothing";
  EXPECT_LT(worst_v, 1e-6) << "m/s: the half model left the full one";
}

// Solid-mechanics validation: colliding rubber rings (Gray, Monaghan & Swift 2001, CMAME 190,
// 6641, section "colliding rubber rings"). Two elastic rings, inner radius 3 cm, outer radius
// 4 cm, centres 8.2 cm apart, each moving at 0.059 c0 toward the other; E = 1e7 Pa,
// nu = 0.3975 (the parameters of the paper as PySPH's examples/solid_mech/rings.py uses them),
// rho0 scaled to 1000 kg/m^3. With artificial stress (eps = 0.3, n = 4) the rings bounce and
// separate, each in one piece; without it the tensile instability breaks them.
//
// 3-D version: thin annular discs, 3 particle layers thick (free faces; plane stress rather than
// the paper's plane strain), 4 particles across the ring width (dx = 2.5 mm, h = 1.2 dx).
// Material: [materials.rubber] based on Al2024-T3 with overrides: Mie-Grueneisen with s = 1.01
// and gamma0 = 2, so that p = K mu / (1 - 0.01 mu)^2 + 2 rho0 e is linear to 1 % over the
// compressions met (|mu| < 0.1), as the paper's p = c0^2 (rho - rho0); elastic-perfectly-plastic
// with Y0 = 1e15 Pa (never yields), no failure. The two rings interact through the full kernel
// (no contact model), as in the paper. run.cfl = 0.6: the solver's signal speed includes the
// viscosity term 1.2 alpha c (half of it here), so this is a Courant number of ~0.3 on c_L.
// Pieces are counted by a union-find over particles closer than 1.5 dx.
#include "common/core/columns.hpp"
#include "common/physics/solver.hpp"
#include "sim_util.hpp"
#include "solid_util.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>

using namespace sph;
using namespace sph::testing;

namespace {

/// An annular disc ri <= r <= ro about (cx, 0) in the x-y plane, nl layers thick from z = 0, on a
/// cubic lattice anchored at its centre.
void add_ring(ParticleStore& ps, double cx, double ri, double ro, int nl, double dx, double rho0,
              double vx, int body) {
  ParticleStore tmp;
  const int m = int(std::ceil(ro / dx));
  add_block(tmp, {cx - m * dx, -m * dx, 0}, {cx + m * dx, m * dx, nl * dx}, dx, rho0, {vx, 0, 0},
            body, 0);
  std::vector<std::uint8_t> keep(tmp.size());
  for (std::uint64_t i = 0; i < tmp.size(); ++i) {
    const double r = std::hypot(tmp.f64(col::x)[i] - cx, tmp.f64(col::y)[i]);
    keep[i] = r >= ri && r <= ro;
  }
  tmp.keep(keep);
  if (ps.size() == 0)
    ps = tmp;
  else
    ps.append(tmp);
}

struct RingsResult {
  int components = 0;
  bool each_one_body = true; ///< no piece holds particles of both rings
  double vA = 0, vB = 0;     ///< mean x-velocities of the rings (A starts at +v, B at -v)
  double gap = 0;            ///< min x of ring B - max x of ring A (particle centres)
  double v0 = 0, t_end = 0, t_turn = 0;
  double min_cross = 1e9; ///< closest approach of particles of different rings (every 100 steps)
  double min_gap = 1e9;   ///< smallest gap (every 100 steps): < 0 when the rings overlap in x
  std::int64_t steps = 0;
  std::uint64_t n = 0;
};

constexpr double kDx = 2.5e-3;
constexpr int kLayers = 3;
constexpr double kRi = 0.03, kRo = 0.04, kSep = 0.041;

RingsResult run_rings(bool artificial_stress, bool pressure_only = false) {
  const double rho0 = 1000.0, E = 1.0e7, nu = 0.3975;
  const double K = E / (3.0 * (1.0 - 2.0 * nu)), G = E / (2.0 * (1.0 + nu));
  const double c0 = std::sqrt(K / rho0); // 127.5 m/s
  const double v = 0.059 * c0;
  char mat[512];
  std::snprintf(
      mat, sizeof mat,
      "[materials.rubber]\nbase = \"Al2024-T3\"\nrho0 = %.17g\nc0 = %.17g\ns = 1.01\n"
      "gamma0 = 2\nG = %.17g\nnu = %.17g\nstrength_model = \"elastic-perfectly-plastic\"\n"
      "Y0 = 1e15\nfailure_model = \"none\"\n",
      rho0, c0, G, nu);
  std::string phys = "strength = true\nfailure = false\n";
  if (artificial_stress) phys += "artificial_stress = { epsilon = 0.3, n = 4 }\n";
  if (pressure_only) phys += "interaction = [{ bodies = [\"A\", \"B\"], mode = \"pressure\" }]\n";
  Scene sc = parse_scene(
      solid_scene({{"A", "rubber"}, {"B", "rubber"}}, phys, "end_time = 1\ncfl = 0.6\n", mat),
      "rings");
  ParticleStore ps;
  add_ring(ps, -kSep, kRi, kRo, kLayers, kDx, rho0, v, 0);
  add_ring(ps, kSep, kRi, kRo, kLayers, kDx, rho0, -v, 1);
  ps.meta.body_names = {"A", "B"};
  ps.meta.material_names = {"rubber"};
  Solver s(sc, ps);
  RingsResult r;
  r.n = ps.size();
  r.v0 = v;
  auto status = [&](const Solver& q) {
    const ParticleStore& qs = q.particles();
    const double* vx = qs.f64(col::vx);
    const double* x = qs.f64(col::x);
    const std::int32_t* b = qs.i32(col::body);
    double pa = 0, pb = 0, xa = -1, xb = 1;
    std::uint64_t na = 0, nb = 0;
    for (std::uint64_t i = 0; i < qs.size(); ++i) {
      if (b[i] == 0)
        pa += vx[i], ++na, xa = std::max(xa, x[i]);
      else
        pb += vx[i], ++nb, xb = std::min(xb, x[i]);
    }
    const Components c = connected_components(qs, 1.5 * kDx);
    std::set<std::pair<int, int>> piece_body;
    for (std::uint64_t i = 0; i < qs.size(); ++i)
      piece_body.insert({c.label[i], b[i]});
    r.components = c.count;
    r.each_one_body = int(piece_body.size()) == c.count;
    r.vA = pa / double(na), r.vB = pb / double(nb), r.gap = xb - xa;
    r.min_gap = std::min(r.min_gap, r.gap);
    const double* y = qs.f64(col::y);
    const double* z = qs.f64(col::z);
    for (std::uint64_t i = 0; i < qs.size(); ++i) // the contact zone: |x| within 2 spacings
      if (b[i] == 0 && std::fabs(x[i]) < 2 * kDx)
        for (std::uint64_t j = 0; j < qs.size(); ++j)
          if (b[j] == 1 && std::fabs(x[j]) < 2 * kDx)
            r.min_cross = std::min(r.min_cross, std::hypot(x[i] - x[j], y[i] - y[j], z[i] - z[j]));
    if (r.t_turn == 0 && r.vA < 0) r.t_turn = q.time();
  };
  const double h = 1.2 * kDx;
  int broken_checks = 0;
  auto watch = [&](const Solver& q) {
    if (q.step_count() % 100 != 0) return true;
    status(q);
    // Done when the rings fly apart out of kernel reach (they cannot meet again), or, without
    // artificial stress, once they have broken (more than two pieces at three checks running).
    if (r.vA < 0 && r.vB > 0 && r.gap > 2.5 * h) return false;
    if (!artificial_stress) broken_checks = r.components > 2 ? broken_checks + 1 : 0;
    return broken_checks < 3;
  };
  s.advance_to(25.0e-3, watch); // the bounce takes ~20 ms (contact from 0.3 ms)
  status(s);
  r.t_end = s.time();
  r.steps = s.step_count();
  return r;
}

} // namespace

TEST(SolidRings, WithArtificialStressTheRingsBounceAndSeparateInOnePieceEach) {
  const auto t0 = std::chrono::steady_clock::now();
  const RingsResult r = run_rings(true);
  std::printf("[solid] rubber rings with artificial stress: %d pieces (%s), ring velocities %.2f / "
              "%.2f m/s (started at +-%.2f: rebound %.0f %%), turned at %.1f ms, gap %.1f mm at "
              "%.1f ms; %llu particles, %lld steps, %.1f s\n",
              r.components, r.each_one_body ? "one ring each" : "mixed", r.vA, r.vB, r.v0,
              -100.0 * r.vA / r.v0, r.t_turn * 1e3, r.gap * 1e3, r.t_end * 1e3,
              (unsigned long long)r.n, (long long)r.steps, seconds_since(t0));
  EXPECT_EQ(r.components, 2);
  EXPECT_TRUE(r.each_one_body);
  // Bounced: both rings move back, apart.
  EXPECT_LT(r.vA, -0.1 * r.v0);
  EXPECT_GT(r.vB, 0.1 * r.v0);
  EXPECT_GT(r.gap, 1.5 * kDx);
}

TEST(SolidRings, WithoutArtificialStressTheTensileInstabilityBreaksThem) {
  const auto t0 = std::chrono::steady_clock::now();
  const RingsResult r = run_rings(false);
  std::printf("[solid] rubber rings without artificial stress: %d pieces at %.1f ms, ring "
              "velocities %.2f / %.2f m/s; %llu particles, %lld steps, %.1f s\n",
              r.components, r.t_end * 1e3, r.vA, r.vB, (unsigned long long)r.n, (long long)r.steps,
              seconds_since(t0));
  EXPECT_GT(r.components, 2);
}

// Pressure-only interaction (no tension or shear across the interface) with the contact force:
// the rings do not pass into each other (closest approach of particles of different rings above
// half a spacing; without the contact term they interpenetrated by 3-4 mm) and still bounce
// and separate in one piece each.
TEST(SolidRings, PressureOnlyContactKeepsTheRingsApartAndTheyBounce) {
  const auto t0 = std::chrono::steady_clock::now();
  const RingsResult r = run_rings(true, true);
  std::printf("[solid] rubber rings, pressure-only contact: %d pieces (%s), closest approach %.2f "
              "mm, smallest gap %.2f mm (spacing %.2f mm), ring velocities %.2f / %.2f m/s, gap "
              "%.1f mm at %.1f ms; %.1f s\n",
              r.components, r.each_one_body ? "one ring each" : "mixed", r.min_cross * 1e3,
              r.min_gap * 1e3, kDx * 1e3, r.vA, r.vB, r.gap * 1e3, r.t_end * 1e3,
              seconds_since(t0));
  EXPECT_GT(r.min_cross, 0.5 * kDx);
  EXPECT_GT(r.min_gap, 0.5 * kDx); // the outermost particles of the two rings never cross over
  EXPECT_EQ(r.components, 2);
  EXPECT_TRUE(r.each_one_body);
  EXPECT_LT(r.vA, -0.1 * r.v0);
  EXPECT_GT(r.vB, 0.1 * r.v0);
}

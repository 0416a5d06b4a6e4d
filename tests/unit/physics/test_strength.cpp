// Tests of strength (common/physics/strength.hpp): Johnson-Cook and EPP flow stress, temperature,
// von Mises radial return, and the Jaumann-rate Hooke law (index form, rotation, shear, trace).
#include "common/physics/strength.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

using namespace sph;

namespace {

// Al 2024-T351 Johnson-Cook (Johnson & Cook 1985 / Lesuer 2000 style values), G 27.6 GPa, and
// Y0 = 300 MPa for the elastic-perfectly-plastic model (`model`).
StrengthParams al_jc(const char* model = "johnson-cook") {
  Material m;
  m.name = "al-jc-test";
  m.strength_model = model;
  m.G = 27.6e9;
  m.jc_A = 265e6;
  m.jc_B = 426e6;
  m.jc_n = 0.34;
  m.jc_C = 0.015;
  m.jc_m = 1.0;
  m.jc_eps_dot0 = 1.0;
  m.T_room = 293;
  m.T_melt = 775;
  m.cv = 875;
  m.Y0 = 300e6;
  return make_strength_params(m);
}

double S_at(const SymTensor3& S, int a, int b) {
  const double m[3][3] = {{S.xx, S.xy, S.xz}, {S.xy, S.yy, S.yz}, {S.xz, S.yz, S.zz}};
  return m[a][b];
}

SymTensor3 from_full(const double m[3][3]) {
  return {m[0][0], m[1][1], m[2][2], m[0][1], m[0][2], m[1][2]};
}

// physics.md written literally: dS^ab/dt = 2G(eps^ab - delta^ab eps^cc/3) + S^ac w^bc + w^ac S^cb.
SymTensor3 jaumann_index_form(const Mat3& L, const SymTensor3& S, double G) {
  double eps[3][3], w[3][3], r[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      eps[a][b] = 0.5 * (L[a][b] + L[b][a]);
      w[a][b] = 0.5 * (L[a][b] - L[b][a]);
    }
  const double tr = eps[0][0] + eps[1][1] + eps[2][2];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      r[a][b] = 2 * G * (eps[a][b] - (a == b ? tr / 3 : 0.0));
      for (int c = 0; c < 3; ++c)
        r[a][b] += S_at(S, a, c) * w[b][c] + w[a][c] * S_at(S, c, b);
    }
  EXPECT_NEAR(r[0][1], r[1][0], 1e-6 * (std::fabs(r[0][1]) + 1));
  return from_full(r);
}

void expect_sym_near(const SymTensor3& a, const SymTensor3& b, double tol) {
  EXPECT_NEAR(a.xx, b.xx, tol);
  EXPECT_NEAR(a.yy, b.yy, tol);
  EXPECT_NEAR(a.zz, b.zz, tol);
  EXPECT_NEAR(a.xy, b.xy, tol);
  EXPECT_NEAR(a.xz, b.xz, tol);
  EXPECT_NEAR(a.yz, b.yz, tol);
}

SymTensor3 random_deviator(std::mt19937_64& g, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  SymTensor3 S{u(g), u(g), 0, u(g), u(g), u(g)};
  S.zz = -S.xx - S.yy;
  return S;
}

SymTensor3 axpy(const SymTensor3& x, double a, const SymTensor3& y) {
  return {x.xx + a * y.xx, x.yy + a * y.yy, x.zz + a * y.zz,
          x.xy + a * y.xy, x.xz + a * y.xz, x.yz + a * y.yz};
}

} // namespace

TEST(Strength, HomologousTemperature) { // the temperature itself: test_thermal.cpp
  EXPECT_DOUBLE_EQ(homologous_temperature(100, 293, 775), 0.0);
  EXPECT_DOUBLE_EQ(homologous_temperature(534, 293, 775), 0.5);
  EXPECT_DOUBLE_EQ(homologous_temperature(2000, 293, 775), 1.0);
}

TEST(Strength, JohnsonCookHandValue) {
  const StrengthParams q = al_jc();
  // eps_p = 0.1, rate 1e3/s, T = 500 K:
  // (265 + 426 0.1^0.34)(1 + 0.015 ln 1000)(1 - 207/482) MPa
  // = 459.7196 * 1.1036163 * 0.5705394 = 289.46547 MPa (python, double precision).
  const double Y = jc_yield(q, 0.1, 1e3, 500.0);
  const double hand =
      (265e6 + 426e6 * std::pow(0.1, 0.34)) * (1 + 0.015 * std::log(1e3)) * (1 - 207.0 / 482.0);
  EXPECT_NEAR(Y, hand, 1e-9 * hand);
  EXPECT_NEAR(Y, 289.46547e6, 0.00001e6);
}

TEST(Strength, JohnsonCookLimits) {
  StrengthParams q = al_jc();
  // Quasi-static, room temperature, virgin: Y = A.
  EXPECT_DOUBLE_EQ(jc_yield(q, 0.0, 0.0, 293), 265e6);
  // Rates below eps_dot0 do not soften: ln max(rate, 1) = 0.
  EXPECT_DOUBLE_EQ(jc_yield(q, 0.0, 1e-3, 293), 265e6);
  EXPECT_DOUBLE_EQ(jc_yield(q, 0.0, -5.0, 293), 265e6);
  // Negative eps_p is treated as 0.
  EXPECT_DOUBLE_EQ(jc_yield(q, -0.1, 0.0, 293), 265e6);
  // Below room temperature T* clamps to 0.
  EXPECT_DOUBLE_EQ(jc_yield(q, 0.0, 0.0, 100), 265e6);
  // At and above melt Y = 0; just below it is small but positive.
  EXPECT_EQ(jc_yield(q, 0.2, 1e4, 775), 0.0);
  EXPECT_EQ(jc_yield(q, 0.2, 1e4, 3000), 0.0);
  EXPECT_GT(jc_yield(q, 0.2, 1e4, 774), 0.0);
  // Monotone in strain and rate.
  EXPECT_GT(jc_yield(q, 0.2, 1.0, 293), jc_yield(q, 0.1, 1.0, 293));
  EXPECT_GT(jc_yield(q, 0.1, 1e5, 293), jc_yield(q, 0.1, 1e2, 293));
  // Cap.
  q.Y_max = 400e6;
  EXPECT_DOUBLE_EQ(jc_yield(q, 5.0, 1e6, 293), 400e6);
  EXPECT_DOUBLE_EQ(jc_yield(q, 0.0, 0.0, 293), 265e6);
  EXPECT_DOUBLE_EQ(yield_stress(q, 5.0, 1e6, 293), 400e6);
}

TEST(Strength, TheElasticFloorNeverExceedsTheFlowStress) {
  // jc_yield_floor lets return_map skip the flow stress for a stress below it: it must be below
  // jc_yield(eps_p, 0, T) for every plastic strain and temperature (brute force, m >= 1 with
  // the cap and without; close to melt, where 1 - T* is small, and at T* = 0 exactly, where
  // the margin alone separates them for m = 1), and it offers nothing where it cannot hold.
  StrengthParams q = al_jc();
  int tight = 0;
  for (double m : {1.0, 1.0000001, 1.34, 1.7, 4.0})
    for (double ymax : {0.0, 300e6, 265e6, 100e6}) {
      q.m = m, q.Y_max = ymax;
      for (int it = 0; it <= 4000; ++it) {
        const double T =
            it < 4000 ? 250.0 + it * (800.0 - 250.0) / 4000.0 : std::nextafter(q.T_melt, 0.0);
        for (double ep : {0.0, 1e-12, 1e-3, 0.3, 5.0}) {
          const double fl = jc_yield_floor(q, T), Y = jc_yield(q, ep, 0.0, T);
          ASSERT_LT(fl, Y == 0.0 ? 1e-300 : Y) << m << " " << ymax << " " << T << " " << ep;
          tight += fl > 0.999 * Y;
        }
      }
    }
  EXPECT_GT(tight, 1000); // a floor that is also useful: close to Y for a virgin particle
  for (double m : {0.99, 0.5}) {
    q = al_jc(), q.m = m;
    EXPECT_EQ(jc_yield_floor(q, 400.0), -1.0);
  }
  q = al_jc(), q.B = -1e6;
  EXPECT_EQ(jc_yield_floor(q, 400.0), -1.0);
  // return_map gives the same outcome whether the floor decides or the flow stress does: the
  // elastic side of a stress just below and above the floor, and the plastic side.
  q = al_jc();
  for (double f : {0.5, 0.999999, 1.0, 1.000001, 1.5}) {
    const double T = 500.0, Y = jc_yield(q, 0.0, 0.0, T);
    const double fl = jc_yield_floor(q, T);
    SymTensor3 S{0, 0, 0, f * fl / std::sqrt(3.0), 0, 0}; // von Mises f * fl
    const SymTensor3 S0 = S;
    double rate = -1;
    const double d = return_map(S, q, 0.0, T, q.G, 1e-8, 0.0, &rate);
    if (von_mises(S0) <= Y) {
      EXPECT_EQ(d, 0.0) << f;
      EXPECT_EQ(S.xy, S0.xy) << f;
      EXPECT_EQ(rate, 0.0) << f;
    } else {
      EXPECT_GT(d, 0.0) << f;
    }
  }
}

TEST(Strength, ElasticPerfectlyPlastic) {
  StrengthParams q = al_jc("elastic-perfectly-plastic");
  ASSERT_EQ(q.kind, StrengthKind::elastic_perfectly_plastic);
  EXPECT_DOUBLE_EQ(epp_yield(q, 293), 300e6);
  EXPECT_DOUBLE_EQ(epp_yield(q, 700), 300e6);
  EXPECT_EQ(epp_yield(q, 775), 0.0);
  EXPECT_DOUBLE_EQ(yield_stress(q, 1.0, 1e6, 293), 300e6);
  EXPECT_DOUBLE_EQ(shear_modulus(q, 293), 27.6e9);
  EXPECT_EQ(shear_modulus(q, 800), 0.0);
  q.kind = StrengthKind::none;
  EXPECT_EQ(yield_stress(q, 1.0, 1e6, 293), 0.0);
  EXPECT_EQ(shear_modulus(q, 293), 0.0);
}

TEST(Strength, ParamsFromMaterial) {
  Material m;
  m.name = "x";
  m.strength_model = "elastic-perfectly-plastic";
  m.G = 1e9;
  m.Y0 = 2e8;
  const StrengthParams q = make_strength_params(m);
  EXPECT_EQ(q.kind, StrengthKind::elastic_perfectly_plastic);
  EXPECT_EQ(q.G, 1e9);
  m.strength_model = "none";
  EXPECT_EQ(make_strength_params(m).kind, StrengthKind::none);
  EXPECT_EQ(make_strength_params(m).G, 0.0);
  m.strength_model = "steinberg-guinan";
  EXPECT_THROW(make_strength_params(m), InputError);
}

TEST(Strength, VonMises) {
  // Uniaxial stress s along x: deviator diag(2s/3, -s/3, -s/3) -> sigma_eq = s.
  const double s = 3e8;
  EXPECT_NEAR(von_mises({2 * s / 3, -s / 3, -s / 3, 0, 0, 0}), s, 1e-6);
  // Pure shear tau: sigma_eq = sqrt(3) tau.
  EXPECT_NEAR(von_mises({0, 0, 0, 1e8, 0, 0}), std::sqrt(3.0) * 1e8, 1e-6);
  EXPECT_NEAR(J2({0, 0, 0, 1e8, 0, 0}), 1e16, 1.0);
}

TEST(Strength, RadialReturnOutside) {
  std::mt19937_64 g(7);
  const double G = 27.6e9;
  for (int k = 0; k < 200; ++k) {
    SymTensor3 S = random_deviator(g, 1e9);
    const SymTensor3 S0 = S;
    const double seq = von_mises(S);
    const double Y = 0.3 * seq;
    const double deps = radial_return(S, Y, G);
    EXPECT_NEAR(von_mises(S), Y, 1e-14 * Y);
    EXPECT_NEAR(deps, (seq - Y) / (3 * G), 1e-15 * seq / G);
    // Direction kept: S = S0 Y/seq.
    expect_sym_near(S,
                    {S0.xx * Y / seq, S0.yy * Y / seq, S0.zz * Y / seq, S0.xy * Y / seq,
                     S0.xz * Y / seq, S0.yz * Y / seq},
                    1e-15 * seq);
  }
  // Hand value: pure shear tau = 2e8 (sigma_eq = 346.41 MPa), Y = 300 MPa.
  SymTensor3 S{0, 0, 0, 2e8, 0, 0};
  const double d = radial_return(S, 3e8, G);
  EXPECT_NEAR(d, (std::sqrt(3.0) * 2e8 - 3e8) / (3 * G), 1e-18);
  EXPECT_NEAR(S.xy, 3e8 / std::sqrt(3.0), 1e-6);
}

TEST(Strength, RadialReturnInsideAndDegenerate) {
  SymTensor3 S{1e8, -0.4e8, -0.6e8, 0.2e8, -0.1e8, 0.05e8};
  const SymTensor3 S0 = S;
  EXPECT_EQ(radial_return(S, 1.01 * von_mises(S), 27e9), 0.0);
  EXPECT_EQ(S.xx, S0.xx);
  EXPECT_EQ(S.yy, S0.yy);
  EXPECT_EQ(S.zz, S0.zz);
  EXPECT_EQ(S.xy, S0.xy);
  EXPECT_EQ(S.xz, S0.xz);
  EXPECT_EQ(S.yz, S0.yz);
  // Y = 0 (melt): S vanishes; G = 0 reports no increment.
  SymTensor3 M = S0;
  EXPECT_EQ(radial_return(M, 0.0, 0.0), 0.0);
  EXPECT_EQ(von_mises(M), 0.0);
  // Zero stress, zero yield: nothing happens (no 0/0).
  SymTensor3 Z;
  EXPECT_EQ(radial_return(Z, 0.0, 27e9), 0.0);
  EXPECT_EQ(Z.xx, 0.0);
}

// Brute-force root of sigma_eq - 3 G d = Y(eps_p, d/dt, T) by bisection on [0, sigma_eq/(3G)].
static double bisect_rate_root(const StrengthParams& q, double seq, double eps_p, double T,
                               double G, double dt) {
  double lo = 0.0, hi = seq / (3 * G);
  for (int k = 0; k < 400; ++k) {
    const double d = 0.5 * (lo + hi);
    (seq - 3 * G * d - jc_yield(q, eps_p, d / dt, T) > 0.0 ? lo : hi) = d;
  }
  return 0.5 * (lo + hi);
}

TEST(Strength, ReturnMapSolvesTheRateDependentFlowStress) {
  // Johnson-Cook with the plastic strain rate of the step: after the return sigma_eq equals
  // Y(eps_p, dp/dt, T) and sigma_eq dropped by 3 G dp; dp agrees with a bisection.
  std::mt19937_64 g(23);
  std::uniform_real_distribution<double> lg(-10.0, -6.0), over(1.0, 4.0), ep(0.0, 2.0);
  const StrengthParams q = al_jc();
  const double G = q.G;
  int rated = 0, max_near = 0, max_far = 0, max_cold = 0;
  for (int k = 0; k < 500; ++k) {
    const double dt = std::pow(10.0, lg(g)), eps_p = ep(g), T = 293 + 100 * ep(g);
    const double K = jc_yield(q, eps_p, 0.0, T);
    SymTensor3 S = random_deviator(g, 1.0);
    const double s0 = von_mises(S), target = over(g) * K;
    for (double* c : {&S.xx, &S.yy, &S.zz, &S.xy, &S.xz, &S.yz})
      *c *= target / s0;
    const SymTensor3 S0 = S;
    const double seq = von_mises(S);
    double rate = -1.0;
    const double d = return_map(S, q, eps_p, T, G, dt, 0.0, &rate);
    ASSERT_GT(d, 0.0);
    EXPECT_NEAR(rate, d / dt, 1e-12 * rate);
    EXPECT_NEAR(von_mises(S), seq - 3 * G * d, 1e-11 * seq);
    EXPECT_NEAR(von_mises(S), jc_yield(q, eps_p, rate, T), 1e-9 * seq);
    EXPECT_NEAR(d, bisect_rate_root(q, seq, eps_p, T, G, dt), 1e-9 * d);
    // The direction is kept.
    const double f = von_mises(S) / seq;
    expect_sym_near(S, {S0.xx * f, S0.yy * f, S0.zz * f, S0.xy * f, S0.xz * f, S0.yz * f},
                    1e-14 * seq);
    if (rate > q.eps_dot0) ++rated;
    // A guess from the previous step changes nothing but the iterations.
    SymTensor3 S2 = S0;
    double rate2 = 0.0;
    int ev_far = 0;
    const double d2 =
        return_map(S2, q, eps_p, T, q.T_melt, G, dt, 3.7 * rate, &rate2, nullptr, &ev_far);
    EXPECT_NEAR(d2, d, 1e-12 * d);
    // A guess near the root (the previous step's rate in a steady flow) needs a few residuals,
    // from either side; a cold start or a far guess some more, never a long bisection.
    for (double f : {0.98, 1.02}) {
      SymTensor3 S3 = S0;
      int ev = 0;
      const double d3 =
          return_map(S3, q, eps_p, T, q.T_melt, G, dt, f * rate, &rate2, nullptr, &ev);
      EXPECT_NEAR(d3, d, 1e-12 * d);
      if (rate > q.eps_dot0) max_near = std::max(max_near, ev);
    }
    if (rate > q.eps_dot0) max_far = std::max(max_far, ev_far);
    SymTensor3 S4 = S0;
    int ev_cold = 0;
    return_map(S4, q, eps_p, T, q.T_melt, G, dt, 0.0, &rate2, nullptr, &ev_cold);
    max_cold = std::max(max_cold, ev_cold);
  }
  EXPECT_GT(rated, 400); // the rate term was active in nearly all of them
  std::printf("residual evaluations: near guess %d, 3.7x guess %d, cold %d\n", max_near, max_far,
              max_cold);
  EXPECT_LE(max_near, 4);
  EXPECT_LE(max_far, 8);
  EXPECT_LE(max_cold, 12);
}

TEST(Strength, ReturnMapWithoutARateTermIsTheRadialReturn) {
  std::mt19937_64 g(29);
  const double dt = 1e-8;
  StrengthParams q = al_jc();
  const SymTensor3 S0 = random_deviator(g, 1e9);
  // C = 0: bit for bit the rate-free return.
  q.C = 0.0;
  SymTensor3 A = S0, B = S0;
  double rate = 0.0;
  const double da = return_map(A, q, 0.1, 300.0, q.G, dt, 0.0, &rate);
  const double db = radial_return(B, jc_yield(q, 0.1, 0.0, 300.0), q.G);
  EXPECT_EQ(da, db);
  EXPECT_EQ(A.xy, B.xy);
  EXPECT_EQ(rate, da / dt);
  // Elastic-perfectly-plastic: the same.
  StrengthParams e = al_jc("elastic-perfectly-plastic");
  ASSERT_EQ(e.Y0, 300e6);
  A = S0, B = S0;
  EXPECT_EQ(return_map(A, e, 0.0, 300.0, e.G, dt, 0.0, &rate), radial_return(B, e.Y0, e.G));
  EXPECT_EQ(A.xz, B.xz);
  // A plastic rate below eps_dot0 leaves the rate factor at 1: the rate-free return.
  q = al_jc();
  const double K = jc_yield(q, 0.1, 0.0, 300.0);
  SymTensor3 S{0, 0, 0, 1.0, 0, 0};
  S.xy = K * (1.0 + 1e-7) / std::sqrt(3.0); // d1 = 1e-7 K/(3G) ~ 6e-10 < dt eps_dot0 = 1e-8
  const double d = return_map(S, q, 0.1, 300.0, q.G, dt, 0.0, &rate);
  EXPECT_NEAR(von_mises(S), K, 1e-12 * K);
  EXPECT_NEAR(d, 1e-7 * K / (3 * q.G), 1e-6 * d);
  // Inside the surface: nothing changes, the rate is zero.
  SymTensor3 I{0, 0, 0, 0.5 * K / std::sqrt(3.0), 0, 0};
  EXPECT_EQ(return_map(I, q, 0.1, 300.0, q.G, dt, 1e5, &rate), 0.0);
  EXPECT_EQ(rate, 0.0);
  EXPECT_EQ(I.xy, 0.5 * K / std::sqrt(3.0));
  // The Y_max cap: the return lands on Y_max.
  q.Y_max = 1.05 * K;
  SymTensor3 C{0, 0, 0, 3.0 * K / std::sqrt(3.0), 0, 0};
  return_map(C, q, 0.1, 300.0, q.G, dt, 0.0, &rate);
  EXPECT_NEAR(von_mises(C), q.Y_max, 1e-12 * K);
  // Melted: no stress, no increment.
  SymTensor3 M{0, 0, 0, 1e8, 0, 0};
  EXPECT_EQ(return_map(M, q, 0.1, q.T_melt + 1.0, 0.0, dt, 0.0, &rate), 0.0);
  EXPECT_EQ(von_mises(M), 0.0);
}

// S += dt dS/dt of the Jaumann law (forward Euler).
static void jaumann_step(SymTensor3& S, const Mat3& L, double G, double dt) {
  const SymTensor3 r = jaumann_rate(L, S, G);
  S.xx += dt * r.xx, S.yy += dt * r.yy, S.zz += dt * r.zz;
  S.xy += dt * r.xy, S.xz += dt * r.xz, S.yz += dt * r.yz;
}

TEST(Strength, SteadyShearFlowsAtTheJohnsonCookStressOfItsStrainRate) {
  // Simple shear at a constant rate, integrated with the Jaumann law and the return map: once
  // plastic flow is steady the plastic rate is the whole equivalent rate and the flow stress is
  // A (1 + C ln(eps_dot/eps_dot0)) (no hardening, no heating), whatever the step.
  StrengthParams q = al_jc();
  q.B = 0.0;
  const double gam = 2e5; // dv_x/dy, 1/s
  Mat3 L{};
  L[0][1] = gam;
  const double eq = equivalent_strain_rate(L); // gam/sqrt(3)
  EXPECT_NEAR(eq, gam / std::sqrt(3.0), 1e-9 * gam);
  const double expect = q.A * (1.0 + q.C * std::log(eq / q.eps_dot0));
  for (double dt : {1e-9, 1e-8}) {
    SymTensor3 S;
    double eps_p = 0.0, rate = 0.0;
    const int n = static_cast<int>(std::lround(2e-5 / dt)); // strain 4: far into steady flow
    for (int k = 0; k < n; ++k) {
      jaumann_step(S, L, q.G, dt);
      eps_p += return_map(S, q, eps_p, 293.0, q.G, dt, rate, &rate);
    }
    // The Jaumann spin turns the principal axes: the flow stress is still that of the rate.
    EXPECT_NEAR(von_mises(S), expect, 2e-3 * expect) << "dt " << dt;
    EXPECT_NEAR(rate, eq, 2e-2 * eq) << "dt " << dt;
    // Rate-free it would be A: the rate term is what lifts it (some 18 % here).
    EXPECT_GT(von_mises(S), 1.15 * q.A);
  }
  // Why the rate is solved with the return and not taken from the previous step: lagged, the
  // rate of one step sets the next one's Y, which sets its rate; with plastic increments below
  // K C/(3G) per step (4.8e-5 here; at dt = 1e-12 s the increment is 1.2e-7) that map oscillates,
  // the rate swings between 0 and twice the true one and the flow stress stays below the JC value.
  SymTensor3 S;
  double eps_p = 0.0, rate = 0.0, lo = 1e300, hi = 0.0, rlo = 1e300, rhi = 0.0;
  const double dt = 1e-12;
  for (int k = 0; k < 40000; ++k) {
    jaumann_step(S, L, q.G, dt);
    const double d = radial_return(S, jc_yield(q, eps_p, rate, 293.0), q.G);
    eps_p += d, rate = d / dt;
    if (k > 20000) {
      lo = std::min(lo, von_mises(S)), hi = std::max(hi, von_mises(S));
      rlo = std::min(rlo, rate), rhi = std::max(rhi, rate);
    }
  }
  std::printf("[strength] lagged rate: %.3g .. %.3g 1/s (steady %.3g); flow stress %.4g .. "
              "%.4g MPa (JC %.4g)\n",
              rlo, rhi, eq, lo / 1e6, hi / 1e6, expect / 1e6);
  EXPECT_LT(rlo, 0.1 * eq);
  EXPECT_GT(rhi, 1.5 * eq);
  EXPECT_LT(lo, 0.98 * expect);
  EXPECT_GT(hi - lo, 0.01 * expect);
}

TEST(Jaumann, MatchesIndexFormAndIsTraceless) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> u(-1e5, 1e5);
  for (int k = 0; k < 200; ++k) {
    Mat3 L;
    for (auto& row : L)
      for (auto& x : row)
        x = u(g);
    const SymTensor3 S = random_deviator(g, 5e8);
    const double G = 26e9;
    const SymTensor3 r = jaumann_rate(L, S, G);
    const SymTensor3 ref = jaumann_index_form(L, S, G);
    const double scale = 2 * G * 1e5 + 5e8 * 1e5;
    expect_sym_near(r, ref, 1e-13 * scale);
    EXPECT_NEAR(r.xx + r.yy + r.zz, 0.0, 1e-13 * scale);
  }
}

TEST(Jaumann, PureShear) {
  // Symmetric L (no spin): dS/dt = 2G dev(eps_dot) whatever S is.
  const double G = 26e9, g = 1e4;
  const Mat3 L = {{{0, g, 0}, {g, 0, 0}, {0, 0, 0}}};
  const SymTensor3 S{1e8, -0.5e8, -0.5e8, 3e7, 1e7, -2e7};
  const SymTensor3 r = jaumann_rate(L, S, G);
  expect_sym_near(r, {0, 0, 0, 2 * G * g, 0, 0}, 1e-6);
  // Simple shear v_x = gdot y from rest: dS_xy/dt = 2G eps_dot_xy = G gdot.
  const Mat3 Ls = {{{0, g, 0}, {0, 0, 0}, {0, 0, 0}}};
  const SymTensor3 rs = jaumann_rate(Ls, SymTensor3{}, G);
  expect_sym_near(rs, {0, 0, 0, G * g, 0, 0}, 1e-6);
  // Uniaxial compression rate: deviatoric only.
  const Mat3 Lc = {{{-3e4, 0, 0}, {0, 0, 0}, {0, 0, 0}}};
  const SymTensor3 rc = jaumann_rate(Lc, SymTensor3{}, G);
  expect_sym_near(rc, {2 * G * -2e4, 2 * G * 1e4, 2 * G * 1e4, 0, 0, 0}, 1e-3);
}

TEST(Jaumann, RigidRotationRotatesS) {
  // v = Omega x with Omega = w [n]x: S(t) = R(t) S0 R(t)^T, R = exp(Omega t); J2 constant.
  const double n[3] = {1 / std::sqrt(14.0), 2 / std::sqrt(14.0), 3 / std::sqrt(14.0)};
  const double w = 2.0e4; // rad/s
  const double K[3][3] = {{0, -n[2], n[1]}, {n[2], 0, -n[0]}, {-n[1], n[0], 0}};
  Mat3 L;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      L[a][b] = w * K[a][b];
  std::mt19937_64 g(3);
  const SymTensor3 S0 = random_deviator(g, 4e8);
  const double G = 26e9;
  // Integrate 1.3 rad with RK4.
  const double T = 1.3 / w;
  const int N = 2000;
  const double dt = T / N;
  SymTensor3 S = S0;
  for (int i = 0; i < N; ++i) {
    const SymTensor3 k1 = jaumann_rate(L, S, G);
    const SymTensor3 k2 = jaumann_rate(L, axpy(S, 0.5 * dt, k1), G);
    const SymTensor3 k3 = jaumann_rate(L, axpy(S, 0.5 * dt, k2), G);
    const SymTensor3 k4 = jaumann_rate(L, axpy(S, dt, k3), G);
    // dJ2/dt = S : dS/dt = 0 for a pure rotation.
    const double dJ2 = S.xx * k1.xx + S.yy * k1.yy + S.zz * k1.zz +
                       2 * (S.xy * k1.xy + S.xz * k1.xz + S.yz * k1.yz);
    if (i % 100 == 0) {
      EXPECT_NEAR(dJ2, 0.0, 1e-12 * 4e8 * 4e8 * w);
    }
    S = axpy(axpy(axpy(axpy(S, dt / 6, k1), dt / 3, k2), dt / 3, k3), dt / 6, k4);
  }
  // Rodrigues: R = I + sin(th) K + (1 - cos(th)) K^2.
  const double th = w * T;
  double R[3][3], K2[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      K2[a][b] = 0;
      for (int c = 0; c < 3; ++c)
        K2[a][b] += K[a][c] * K[c][b];
    }
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      R[a][b] = (a == b ? 1.0 : 0.0) + std::sin(th) * K[a][b] + (1 - std::cos(th)) * K2[a][b];
  double ex[3][3];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      ex[a][b] = 0;
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d)
          ex[a][b] += R[a][c] * S_at(S0, c, d) * R[b][d];
    }
  expect_sym_near(S, from_full(ex), 1e-9 * 4e8);
  EXPECT_NEAR(J2(S), J2(S0), 1e-10 * J2(S0));
  // And it did rotate: S differs from S0.
  EXPECT_GT(std::fabs(S.xy - S0.xy) + std::fabs(S.xx - S0.xx), 1e6);
}

TEST(Strength, StrainRates) {
  const Mat3 L = {{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}}};
  const SymTensor3 e = strain_rate(L);
  expect_sym_near(e, {1, 5, 9, 3, 5, 7}, 0);
  // Incompressible uniaxial: eps_dot = diag(1, -1/2, -1/2) -> equivalent rate 1.
  const Mat3 U = {{{1, 0, 0}, {0, -0.5, 0}, {0, 0, -0.5}}};
  EXPECT_NEAR(equivalent_strain_rate(U), 1.0, 1e-15);
  // Spin does not count; volumetric part does not count.
  const Mat3 Wr = {{{0, 1, 0}, {-1, 0, 0}, {0, 0, 0}}};
  EXPECT_NEAR(equivalent_strain_rate(Wr), 0.0, 1e-15);
  const Mat3 V = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  EXPECT_NEAR(equivalent_strain_rate(V), 0.0, 1e-15);
  EXPECT_NEAR(longitudinal_c2(25e6, 27e9, 2700), 25e6 + 4 * 27e9 / (3 * 2700), 1e-6);
}

namespace {
StrengthParams cu_za() {
  Material m = library_material("OFHC-Cu", "m");
  m.strength_model = "zerilli-armstrong";
  return make_strength_params(m);
}
} // namespace

TEST(Strength, ZerilliArmstrongHandValue) {
  // Zerilli & Armstrong 1987, fcc: Y = c0 + c2 eps^1/2 exp(-c3 T + c4 T ln eps_dot), OFHC Cu.
  const StrengthParams q = cu_za();
  ASSERT_EQ(q.kind, StrengthKind::zerilli_armstrong);
  const double T = 400.0, ep = 0.25, rate = 1e4;
  const double expect = 65e6 + 890e6 * 0.5 * std::exp(-0.0028 * T + 0.000115 * T * std::log(rate));
  EXPECT_NEAR(za_yield(q, ep, rate, T, q.T_melt), expect, 1e-9 * expect);
  EXPECT_EQ(yield_stress(q, ep, rate, T), za_yield(q, ep, rate, T, q.T_melt));
  // No hardening, no rate or thermal term: the athermal c0.
  EXPECT_EQ(za_yield(q, 0.0, 1e6, 900.0, q.T_melt), 65e6);
  // Below the reference rate the rate term is held at eps_dot0 = 1/s.
  EXPECT_EQ(za_yield(q, ep, 1e-3, T, q.T_melt), za_yield(q, ep, 1.0, T, q.T_melt));
  // Melted: no strength.
  EXPECT_EQ(za_yield(q, ep, rate, 1400.0, 1356.0), 0.0);
  // Thermal softening and rate hardening in the right sense.
  EXPECT_LT(za_yield(q, ep, rate, 600.0, 1356.0), za_yield(q, ep, rate, 300.0, 1356.0));
  EXPECT_GT(za_yield(q, ep, 1e5, T, 1356.0), za_yield(q, ep, 1e2, T, 1356.0));
}

TEST(Strength, SteadyShearFlowsAtTheZerilliArmstrongStressOfItsStrainRate) {
  // As the Johnson-Cook test above: simple shear at a constant rate through the Jaumann law and
  // the return map; the return solves the plastic rate with the flow stress, so once the flow
  // is steady the stress is the ZA stress at the equivalent rate and the current strain.
  const StrengthParams q = cu_za();
  const double gam = 2e5, T = 293.0;
  Mat3 L{};
  L[0][1] = gam;
  const double eq = equivalent_strain_rate(L);
  for (double dt : {1e-9, 1e-8}) {
    SymTensor3 S;
    double eps_p = 0.0, rate = 0.0;
    const int n = static_cast<int>(std::lround(1e-5 / dt)); // strain 2
    for (int k = 0; k < n; ++k) {
      jaumann_step(S, L, q.G, dt);
      eps_p += return_map(S, q, eps_p, T, q.G, dt, rate, &rate);
    }
    const double expect = za_yield(q, eps_p, eq, T, q.T_melt);
    EXPECT_NEAR(von_mises(S), expect, 2e-3 * expect) << "dt " << dt;
    EXPECT_NEAR(rate, eq, 2e-2 * eq) << "dt " << dt;
    EXPECT_GT(von_mises(S), za_yield(q, eps_p, 1.0, T, q.T_melt)); // the rate term counts
  }
}

TEST(Strength, ReturnMapSolvesTheZerilliArmstrongRateRootInAFewResiduals) {
  // The ZA rate root against a bisection of sigma_eq - 3 G d = Y(eps_p, d/dt, T), from a cold
  // start and from guesses on either side of the root (the previous step's rate).
  std::mt19937_64 g(31);
  std::uniform_real_distribution<double> lg(-10.0, -6.0), over(1.0, 4.0), ep(0.01, 2.0);
  const StrengthParams q = cu_za();
  int max_near = 0, max_cold = 0;
  for (int k = 0; k < 300; ++k) {
    const double dt = std::pow(10.0, lg(g)), eps_p = ep(g), T = 293 + 300 * ep(g);
    const double K = za_yield(q, eps_p, q.eps_dot0, T, q.T_melt);
    SymTensor3 S = random_deviator(g, 1.0);
    const double s0 = von_mises(S), seq = over(g) * K;
    for (double* c : {&S.xx, &S.yy, &S.zz, &S.xy, &S.xz, &S.yz})
      *c *= seq / s0;
    const SymTensor3 S0 = S;
    double lo = 0.0, hi = (seq - q.za_c0) / (3 * q.G);
    for (int b = 0; b < 400; ++b) {
      const double d = 0.5 * (lo + hi);
      (seq - 3 * q.G * d - za_yield(q, eps_p, d / dt, T, q.T_melt) > 0.0 ? lo : hi) = d;
    }
    const double root = 0.5 * (lo + hi);
    double rate = 0.0;
    int ev = 0;
    const double d = return_map(S, q, eps_p, T, q.T_melt, q.G, dt, 0.0, &rate, nullptr, &ev);
    EXPECT_NEAR(d, root, 1e-9 * root);
    EXPECT_NEAR(von_mises(S), seq - 3 * q.G * d, 1e-10 * seq);
    max_cold = std::max(max_cold, ev);
    for (double f : {0.98, 1.02}) {
      SymTensor3 S2 = S0;
      double r2 = 0.0;
      int e2 = 0;
      const double d2 = return_map(S2, q, eps_p, T, q.T_melt, q.G, dt, f * rate, &r2, nullptr, &e2);
      EXPECT_NEAR(d2, d, 1e-12 * d);
      max_near = std::max(max_near, e2);
    }
  }
  std::printf("ZA residual evaluations: near guess %d, cold %d\n", max_near, max_cold);
  EXPECT_LE(max_near, 6);
  EXPECT_LE(max_cold, 10);
}

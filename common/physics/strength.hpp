// Deviatoric strength: Johnson-Cook (1983) and elastic-perfectly-plastic flow stress, the
// Jaumann (co-rotational) Hooke rate of S and von Mises radial return (Wilkins 1964; Libersky &
// Petschek 1991), per physics.md. Inline, no allocation; S is symmetric (6 components).
#pragma once
#include "common/core/error.hpp"
#include "common/materials/material.hpp"
#include "common/materials/model_params.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace sph {

/// Symmetric 3x3 tensor, components sxx, syy, szz, sxy, sxz, syz.
struct SymTensor3 {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

/// General 3x3 matrix, row-major: for the velocity gradient L[a][b] = dv^a/dx^b.
using Mat3 = std::array<std::array<double, 3>, 3>;

/// Homologous temperature T* = (T - T_room)/(T_melt - T_room) clamped to [0, 1];
/// 0 when T_melt <= T_room (no melting defined).
inline double homologous_temperature(double T, double T_room, double T_melt) {
  const double d = T_melt - T_room;
  if (!(d > 0.0)) return 0.0;
  const double ts = (T - T_room) / d;
  return ts < 0.0 ? 0.0 : (ts > 1.0 ? 1.0 : ts); // NaN -> 1 (melted), conservative
}

/// Johnson-Cook: Y = (A + B eps_p^n)(1 + C ln max(eps_dot_p/eps_dot0, 1))(1 - T*^m),
/// T* clamped to [0,1], Y = 0 at T* >= 1 (melt), capped at Y_max when Y_max > 0.
/// eps_p < 0 is treated as 0.
inline double jc_yield(const StrengthParams& q, double eps_p, double eps_dot_p, double T,
                       double Tm) {
  const double ts = homologous_temperature(T, q.T_room, Tm);
  if (ts >= 1.0) return 0.0;
  const double ep = eps_p > 0.0 ? eps_p : 0.0;
  const double hard = q.A + (ep > 0.0 ? q.B * std::pow(ep, q.n) : 0.0);
  const double rr = q.eps_dot0 > 0.0 ? eps_dot_p / q.eps_dot0 : eps_dot_p;
  const double rate = rr > 1.0 ? 1.0 + q.C * std::log(rr) : 1.0;
  const double therm = ts > 0.0 ? 1.0 - std::pow(ts, q.m) : 1.0;
  double Y = hard * rate * therm;
  if (q.Y_max > 0.0 && Y > q.Y_max) Y = q.Y_max;
  return Y > 0.0 ? Y : 0.0;
}
/// The same at the melt temperature at rho0 (q.T_melt).
inline double jc_yield(const StrengthParams& q, double eps_p, double eps_dot_p, double T) {
  return jc_yield(q, eps_p, eps_dot_p, T, q.T_melt);
}

/// A lower bound of jc_yield(q, eps_p, 0, T) without pow: A (1 - T*) (capped at Y_max), which
/// holds for B >= 0 and m >= 1 (T*^m <= T* on [0, 1]); with a margin for the rounding of pow and
/// the products (1e-15 of T*, a 1e-12 part of the bound). -1 (no bound) for other parameters.
/// A stress below it is elastic without the flow stress being evaluated.
inline double jc_yield_floor(const StrengthParams& q, double T, double Tm) {
  if (!(q.B >= 0.0 && q.m >= 1.0 && q.A > 0.0)) return -1.0;
  const double ts = homologous_temperature(T, q.T_room, Tm);
  double Y = q.A * (1.0 - ts - 1e-15) * (1.0 - 1e-12);
  if (q.Y_max > 0.0 && Y > q.Y_max) Y = q.Y_max * (1.0 - 1e-12);
  return Y;
}
inline double jc_yield_floor(const StrengthParams& q, double T) {
  return jc_yield_floor(q, T, q.T_melt);
}

/// Elastic-perfectly-plastic: Y = Y0, and 0 at or above melt (T >= Tm) when the material has a
/// melt temperature (T_melt > T_room).
inline double epp_yield(const StrengthParams& q, double T, double Tm) {
  if (q.T_melt > q.T_room && T >= Tm) return 0.0;
  return q.Y0;
}
inline double epp_yield(const StrengthParams& q, double T) {
  return epp_yield(q, T, q.T_melt);
}

/// Zerilli & Armstrong (1987) for fcc metals: Y = c0 + c2 eps_p^1/2 exp(-c3 T + c4 T ln eps_dot),
/// T absolute, eps_dot in 1/s taken at no less than eps_dot0 (1/s; as Johnson-Cook's rate factor,
/// the rate term does not soften below the reference rate); 0 at or above melt (T >= Tm, when
/// T_melt > T_room); capped at Y_max when given.
inline double za_yield(const StrengthParams& q, double eps_p, double eps_dot_p, double T,
                       double Tm) {
  if (q.T_melt > q.T_room && T >= Tm) return 0.0;
  const double ep = eps_p > 0.0 ? eps_p : 0.0;
  const double rr = eps_dot_p > q.eps_dot0 ? eps_dot_p : q.eps_dot0;
  double Y = q.za_c0;
  if (ep > 0.0 && q.za_c2 > 0.0)
    Y += q.za_c2 * std::sqrt(ep) * std::exp(-q.za_c3 * T + q.za_c4 * T * std::log(rr));
  if (q.Y_max > 0.0 && Y > q.Y_max) Y = q.Y_max;
  return Y > 0.0 ? Y : 0.0;
}

/// Flow stress of q.kind (none: 0) at temperature T and melt temperature Tm.
inline double yield_stress(const StrengthParams& q, double eps_p, double eps_dot_p, double T,
                           double Tm) {
  switch (q.kind) {
  case StrengthKind::johnson_cook:
    return jc_yield(q, eps_p, eps_dot_p, T, Tm);
  case StrengthKind::zerilli_armstrong:
    return za_yield(q, eps_p, eps_dot_p, T, Tm);
  case StrengthKind::elastic_perfectly_plastic:
    return epp_yield(q, T, Tm);
  case StrengthKind::none:
    break;
  }
  return 0.0;
}
inline double yield_stress(const StrengthParams& q, double eps_p, double eps_dot_p, double T) {
  return yield_stress(q, eps_p, eps_dot_p, T, q.T_melt);
}

/// Shear modulus at temperature T: G, or 0 when melted (T >= Tm, T_melt > T_room) or kind none.
inline double shear_modulus(const StrengthParams& q, double T, double Tm) {
  if (q.kind == StrengthKind::none) return 0.0;
  if (q.T_melt > q.T_room && T >= Tm) return 0.0;
  return q.G;
}
inline double shear_modulus(const StrengthParams& q, double T) {
  return shear_modulus(q, T, q.T_melt);
}

/// Longitudinal sound speed squared for the time step: c^2 + 4G/(3 rho).
inline double longitudinal_c2(double c2, double G, double rho) {
  return c2 + 4.0 * G / (3.0 * rho);
}

/// J2 = S:S/2 of a deviatoric tensor.
inline double J2(const SymTensor3& S) {
  return 0.5 * (S.xx * S.xx + S.yy * S.yy + S.zz * S.zz) + S.xy * S.xy + S.xz * S.xz + S.yz * S.yz;
}

/// von Mises equivalent stress sqrt(3 J2).
inline double von_mises(const SymTensor3& S) {
  return std::sqrt(3.0 * J2(S));
}

/// S <- f S.
inline void scale_stress(SymTensor3& S, double f) {
  S.xx *= f;
  S.yy *= f;
  S.zz *= f;
  S.xy *= f;
  S.xz *= f;
  S.yz *= f;
}

/// Radial return: if sigma_eq = sqrt(3 J2(S)) > Y, scales S by Y/sigma_eq (so sigma_eq = Y
/// afterwards) and returns the plastic strain increment (sigma_eq - Y)/(3G); else leaves S and
/// returns 0. Y <= 0 sets S = 0. With G <= 0 (melted) S is still returned to the surface but the
/// increment is reported as 0 (no elastic modulus to measure it with).
inline double radial_return(SymTensor3& S, double Y, double G) {
  const double seq = von_mises(S);
  if (!(seq > Y)) return 0.0; // also NaN-safe: NaN S stays NaN for the caller's finite check
  const double Yp = Y > 0.0 ? Y : 0.0;
  scale_stress(S, Yp / seq);
  return G > 0.0 ? (seq - Yp) / (3.0 * G) : 0.0;
}

/// Return map with the plastic strain rate of the step in the flow stress (physics.md: the
/// Johnson-Cook rate term takes eps_dot_p). Over a step dt the plastic strain increment dp
/// solves
///   sigma_eq - 3 G dp = Y(eps_p, dp/dt, T)
/// (hardening and temperature at the step's start, as for the rate-free return), S is scaled to
/// sigma_eq = Y(eps_p, dp/dt, T), and *rate = dp/dt. With the rate factor
/// R(d) = 1 + C ln(d/(dt eps_dot0)) for d > dt eps_dot0, else 1, the residual
/// g(d) = sigma_eq - 3 G d - K R(d) (K = the rate-free flow stress) falls strictly in d, so the
/// root is unique; it lies in (dt eps_dot0, d1] when the rate-free increment
/// d1 = (sigma_eq - K)/(3G) exceeds dt eps_dot0, and is d1 otherwise. It is found by Newton steps
/// kept inside that bracket (bisection where a step leaves it), from the previous step's rate
/// `rate_guess`. The Y_max cap and melting (Y = 0, G = 0) are handled as in radial_return.
/// Other strength kinds, C = 0 or dt <= 0: the rate-free radial return (rate = dp/dt).
/// `scale`, if given, receives the factor S was multiplied by (1 when elastic); `evals`, if
/// given, is raised by the residual evaluations of the Johnson-Cook rate root (for its tests).
inline double return_map(SymTensor3& S, const StrengthParams& q, double eps_p, double T, double Tm,
                         double G, double dt, double rate_guess, double* rate,
                         double* scale = nullptr, int* evals = nullptr) {
  *rate = 0.0;
  if (scale) *scale = 1.0;
  const double seq = von_mises(S);
  // Below a floor of the flow stress that needs no pow a particle is elastic (the same outcome
  // as the test below, which it only skips).
  if (q.kind == StrengthKind::johnson_cook && seq < jc_yield_floor(q, T, Tm)) return 0.0;
  const double K = yield_stress(q, eps_p, 0.0, T, Tm); // rate factor 1
  if (!(seq > K)) return 0.0;                          // elastic (NaN-safe, as radial_return)
  const bool rated = q.kind == StrengthKind::johnson_cook && q.C > 0.0 && dt > 0.0 && G > 0.0 &&
                     K > 0.0 && !(q.Y_max > 0.0 && K >= q.Y_max);
  const bool za_rated = q.kind == StrengthKind::zerilli_armstrong && q.za_c4 > 0.0 &&
                        q.za_c2 > 0.0 && eps_p > 0.0 && dt > 0.0 && G > 0.0;
  double d = 0.0;
  if (za_rated) {
    // g(d) = sigma_eq - 3 G d - Y(eps_p, d/dt, T) falls strictly in d (Y rises with the rate),
    // g(0) = sigma_eq - K > 0 >= g(d1) with d1 the increment at the reference rate: Newton steps
    // (dY/dd = (Y - c0) c4 T / d above the reference rate) kept inside the bracket, bisection
    // where a step leaves it, from the previous step's rate.
    const double G3 = 3.0 * G;
    const double d1 = (seq - K) / G3;
    const double c4T = q.za_c4 * T;
    double lo = 0.0, hi = d1;
    d = std::clamp(rate_guess * dt, 1e-3 * d1, d1);
    for (int it = 0; it < 60; ++it) {
      const double Yd = za_yield(q, eps_p, d / dt, T, Tm);
      const double gd = seq - G3 * d - Yd;
      if (gd > 0.0)
        lo = d;
      else
        hi = d;
      if (gd == 0.0 || hi - lo <= 1e-14 * hi) break;
      if (evals) ++*evals;
      const bool capped = q.Y_max > 0.0 && Yd >= q.Y_max;
      const double dY = (!capped && d / dt > q.eps_dot0) ? (Yd - q.za_c0) * c4T / d : 0.0;
      // As for Johnson-Cook below: g is convex in d and concave in ln d (for c4 T < 1), so a
      // step in d from the left and one in ln d from the right keep to their sides.
      double dn = gd > 0.0 ? d + gd / (G3 + dY) : d * std::exp(gd / (d * (G3 + dY)));
      if (std::abs(dn - d) <= 1e-13 * d) {
        if (dn > lo && dn < hi) d = dn;
        break;
      }
      if (!(dn > lo && dn < hi)) dn = 0.5 * (lo + hi);
      d = dn;
    }
    const double Y = za_yield(q, eps_p, d / dt, T, Tm);
    if (scale) *scale = Y / seq;
    scale_stress(S, Y / seq);
  } else if (!rated) {
    if (scale) *scale = (K > 0.0 ? K : 0.0) / seq;
    d = radial_return(S, K, G);
  } else {
    const double e0 = q.eps_dot0 > 0.0 ? q.eps_dot0 : 1.0;
    const double tau = dt * e0; // dp at which the rate term starts
    const double G3 = 3.0 * G, KC = K * q.C;
    const double d1 = (seq - K) / G3;
    double Y = K;
    d = d1;
    if (d1 > tau) {
      // g is convex in d and concave in u = ln(d/tau). Left of the root (g > 0) a Newton step
      // in d, right of it (g < 0) a Newton step in u (d <- d exp(g/(3G d + KC))): each lands on
      // its own side of the root, so the iterates approach it from one side without overshoot
      // (a step in d from the right overshoots below tau, which took ~10 bisections). Bisection
      // is kept for steps that rounding puts outside the bracket.
      double lo = tau, hi = d1; // g(lo) > 0 >= g(hi)
      d = std::clamp(rate_guess * dt, lo, hi);
      if (!(d > lo)) d = 0.5 * (lo + hi);
      for (int it = 0; it < 60; ++it) {
        const double g = seq - G3 * d - K - KC * std::log(d / tau);
        if (evals) ++*evals;
        if (g > 0.0)
          lo = d;
        else
          hi = d;
        if (g == 0.0 || hi - lo <= 1e-14 * hi) break;
        double dn = g > 0.0 ? d + g / (G3 + KC / d) : d * std::exp(g / (G3 * d + KC));
        // Converged: the step is at the rounding of g (tested before the bracket, which the
        // iterate itself bounds: a step that rounds to d must not be taken for one outside it).
        if (std::abs(dn - d) <= 1e-13 * d) {
          if (dn > lo && dn < hi) d = dn;
          break;
        }
        if (!(dn > lo && dn < hi)) dn = 0.5 * (lo + hi);
        d = dn;
      }
      Y = K * (1.0 + q.C * std::log(d / tau));
      if (q.Y_max > 0.0 && Y > q.Y_max) { // capped: sigma_eq - 3G dp = Y_max
        Y = q.Y_max;
        d = (seq - Y) / G3;
      }
    }
    if (scale) *scale = Y / seq;
    scale_stress(S, Y / seq);
  }
  if (dt > 0.0) *rate = d / dt;
  return d;
}
/// The same at the melt temperature at rho0 (q.T_melt).
inline double return_map(SymTensor3& S, const StrengthParams& q, double eps_p, double T, double G,
                         double dt, double rate_guess, double* rate) {
  return return_map(S, q, eps_p, T, q.T_melt, G, dt, rate_guess, rate);
}

/// Symmetric part of L: strain rate eps_dot = (L + L^T)/2.
inline SymTensor3 strain_rate(const Mat3& L) {
  return {L[0][0],
          L[1][1],
          L[2][2],
          0.5 * (L[0][1] + L[1][0]),
          0.5 * (L[0][2] + L[2][0]),
          0.5 * (L[1][2] + L[2][1])};
}

/// Equivalent (von Mises) strain rate sqrt(2/3 e':e') of the deviatoric part e' of eps_dot.
inline double equivalent_strain_rate(const Mat3& L) {
  const SymTensor3 d = strain_rate(L);
  const double tr3 = (d.xx + d.yy + d.zz) / 3.0;
  const double a = d.xx - tr3, b = d.yy - tr3, c = d.zz - tr3;
  const double dd = a * a + b * b + c * c + 2.0 * (d.xy * d.xy + d.xz * d.xz + d.yz * d.yz);
  return std::sqrt(2.0 / 3.0 * dd);
}

/// Jaumann-rate Hooke law (physics.md), eps_dot = (L+L^T)/2, omega = (L-L^T)/2:
///   dS^ab/dt = 2G (eps_dot^ab - delta^ab eps_dot^cc/3) + S^ac omega^bc + omega^ac S^cb,
/// i.e. dS/dt = 2G dev(eps_dot) + S omega^T + omega S = 2G dev(eps_dot) + omega S - S omega.
/// The result is symmetric and traceless (for traceless S). With omega^ab the spin, a rigid
/// rotation v = Omega x (L = Omega) gives dS/dt = Omega S - S Omega, i.e. S = R S0 R^T.
inline SymTensor3 jaumann_rate(const Mat3& L, const SymTensor3& S, double G) {
  const double exx = L[0][0], eyy = L[1][1], ezz = L[2][2];
  const double exy = 0.5 * (L[0][1] + L[1][0]);
  const double exz = 0.5 * (L[0][2] + L[2][0]);
  const double eyz = 0.5 * (L[1][2] + L[2][1]);
  const double wxy = 0.5 * (L[0][1] - L[1][0]); // omega^xy = -omega^yx
  const double wxz = 0.5 * (L[0][2] - L[2][0]);
  const double wyz = 0.5 * (L[1][2] - L[2][1]);
  const double tr3 = (exx + eyy + ezz) / 3.0;
  const double g2 = 2.0 * G;
  // (omega S - S omega)^ab, written out with omega antisymmetric (omega^aa = 0).
  // (omega S)^ab = omega^ac S^cb ; (S omega)^ab = S^ac omega^cb.
  SymTensor3 r;
  r.xx = g2 * (exx - tr3) + 2.0 * (wxy * S.xy + wxz * S.xz);
  r.yy = g2 * (eyy - tr3) + 2.0 * (-wxy * S.xy + wyz * S.yz);
  r.zz = g2 * (ezz - tr3) + 2.0 * (-wxz * S.xz - wyz * S.yz);
  r.xy = g2 * exy + wxy * (S.yy - S.xx) + wxz * S.yz + wyz * S.xz;
  r.xz = g2 * exz + wxz * (S.zz - S.xx) + wxy * S.yz - wyz * S.xy;
  r.yz = g2 * eyz + wyz * (S.zz - S.yy) - wxy * S.xz - wxz * S.xy;
  return r;
}

} // namespace sph

// The momentum and energy bracket of a pair (seed eqs. 7-9, physics.md): the traction
// t_ij = T_ij grad_i W_ij with T_ij = s_i + s_j - Pi_ij I (+ artificial stress), s = (S - p
// I)/rho^2 from the packed rows; a_i = sum_j m_j t_ij, and the energy sums take m_j (u_j . t_ij).
#pragma once
#include "common/physics/pair/artificial_stress.hpp"
#include "common/physics/pair/contact.hpp"
#include "common/physics/pair/geometry.hpp"
#include "common/physics/pair/viscosity.hpp"

namespace sph {

/// The traction t = T_ij grad_i W_ij of pair (i, j) for the compile-time effects: STR strength
/// (a full tensor s), ASM artificial stress (0 off, 1 the integer exponent, 2 pow), IFC
/// pressure-only body pairs. Branch-free but for IFC, so that the loops over neighbours vectorise.
template <bool STR, int ASM, bool IFC, bool BAL>
inline void momentum_traction(const Solver::Ptrs& P, const PairConsts& K, std::uint64_t i,
                              std::uint32_t j, const PairIn& qi, const PairIn& qj,
                              const PairGeom& g, double& tx, double& ty, double& tz) {
  // mu = 0 (and so Pi = 0) for receding pairs
  const double mu = viscosity_mu(g.vdotr(), g.hij, g.r2, K.eta2);
  double Pi = viscosity_Pi(mu, K.alpha, K.beta, qi.cs, qj.cs, qi.rho, qj.rho);
  if constexpr (BAL) Pi *= 0.5 * (P.qs[i].fv + P.qs[j].fv); // the viscosity switch
  if constexpr (IFC) {
    if (pressure_only_pair(P, K, i, j)) {
      contact_traction(P, K, i, j, qi, qj, g, Pi, tx, ty, tz);
      return;
    }
  } else {
    (void)i, (void)j;
  }
  const double gx = g.gx, gy = g.gy, gz = g.gz;
  double Txx = double(qi.s[0]) + qj.s[0] - Pi;
  if constexpr (STR) {
    double Tyy = double(qi.s[1]) + qj.s[1] - Pi, Tzz = double(qi.s[2]) + qj.s[2] - Pi;
    double Txy = double(qi.s[3]) + qj.s[3], Txz = double(qi.s[4]) + qj.s[4];
    double Tyz = double(qi.s[5]) + qj.s[5];
    if constexpr (ASM != 0) {
      const AsIn &ai = P.qs[i], &aj = P.qs[j];
      const double f =
          artificial_stress_factor<ASM == 2>(g.w, 0.5 * (ai.wdp + aj.wdp), K.as_ni, K.as_n);
      Txx += artificial_stress_term(ai, aj, 0, f);
      Tyy += artificial_stress_term(ai, aj, 1, f);
      Tzz += artificial_stress_term(ai, aj, 2, f);
      Txy += artificial_stress_term(ai, aj, 3, f);
      Txz += artificial_stress_term(ai, aj, 4, f);
      Tyz += artificial_stress_term(ai, aj, 5, f);
    }
    tx = Txx * gx + Txy * gy + Txz * gz;
    ty = Txy * gx + Tyy * gy + Tyz * gz;
    tz = Txz * gx + Tyz * gy + Tzz * gz;
  } else {
    // Without strength s is isotropic (s[0] = -p/rho^2); artificial stress still brings a
    // tensor of its own.
    if constexpr (ASM != 0) {
      const AsIn &ai = P.qs[i], &aj = P.qs[j];
      const double f =
          artificial_stress_factor<ASM == 2>(g.w, 0.5 * (ai.wdp + aj.wdp), K.as_ni, K.as_n);
      const double Tyy = Txx + artificial_stress_term(ai, aj, 1, f);
      const double Tzz = Txx + artificial_stress_term(ai, aj, 2, f);
      const double Txy = artificial_stress_term(ai, aj, 3, f),
                   Txz = artificial_stress_term(ai, aj, 4, f),
                   Tyz = artificial_stress_term(ai, aj, 5, f);
      Txx += artificial_stress_term(ai, aj, 0, f);
      tx = Txx * gx + Txy * gy + Txz * gz;
      ty = Txy * gx + Tyy * gy + Tyz * gz;
      tz = Txz * gx + Tyz * gy + Tzz * gz;
    } else {
      tx = Txx * gx;
      ty = Txx * gy;
      tz = Txx * gz;
    }
  }
}

/// m_j (u . t_ij): the energy sums' term of a pair for a velocity or acceleration u of j (B with
/// the predicted v_j, C with the new a_j, D with the previous one).
inline double energy_term(double mj, double ux, double uy, double uz, double tx, double ty,
                          double tz) {
  return mj * (ux * tx + uy * ty + uz * tz);
}

} // namespace sph

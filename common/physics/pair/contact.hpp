// Pressure-only body pairs (physics.interaction mode "pressure"; docs/solver.md): across the
// interface of two such bodies the bracket keeps only the compressive pressures and the viscosity,
// plus a contact spring that keeps their particles from passing through each other.
#pragma once
#include "common/physics/pair/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

/// Whether particles i and j belong to different bodies that interact through pressure only.
inline bool pressure_only_pair(const Solver::Ptrs& P, const PairConsts& K, std::uint64_t i,
                               std::uint32_t j) {
  const int bi = P.body[i], bj = P.body[j];
  return bi != bj && K.pressure_only[bi * K.nb + bj];
}

/// The traction t = T_ij grad_i W_ij of a pressure-only pair, Pi its viscosity: the isotropic
/// bracket -(max(p_i, 0)/rho_i^2 + max(p_j, 0)/rho_j^2 + Pi), plus the contact spring: particles
/// of the two bodies closer than their mean lattice spacing d repel with stiffness K d (K the
/// softer bulk modulus), i.e. a contact stress K (d - r)/d.
inline void contact_traction(const Solver::Ptrs& P, const PairConsts& K, std::uint64_t i,
                             std::uint32_t j, const PairIn& qi, const PairIn& qj, const PairGeom& g,
                             double Pi, double& tx, double& ty, double& tz) {
  // p/rho^2 as Solver::prepare forms it for the bracket (the same operations)
  const double pri = P.p[i] * (1.0 / (double(qi.rho) * qi.rho));
  const double prj = P.p[j] * (1.0 / (double(qj.rho) * qj.rho));
  const double iso = -(std::max(pri, 0.0) + std::max(prj, 0.0) + Pi);
  tx = iso * g.gx;
  ty = iso * g.gy;
  tz = iso * g.gz;
  const double d = 0.5 * (P.sp[i] + P.sp[j]);
  const double r2 = g.r2;
  if (r2 < d * d && r2 > 0.0) {
    const double r = std::sqrt(r2);
    const double f = std::min(K.bulk[P.mat[i]], K.bulk[P.mat[j]]) * d * (d - r);
    const double c = f / (r * double(qi.m) * qj.m);
    tx += c * g.dx;
    ty += c * g.dy;
    tz += c * g.dz;
  }
}

} // namespace sph

// Pair geometry of the pair loops (docs/solver.md, "Pair loops"): the per-pass constants of every
// effect, the minimum image across periodic axes, and what both loops compute first for a pair:
// separation, h_ij, kernel value W_ij and gradient grad_i W_ij = x_ij F, relative velocity.
#pragma once
#include "common/physics/kernel.hpp"
#include "common/physics/solver_ptrs.hpp"

#include <cmath>
#include <cstdint>

namespace sph {

/// The constants of one force pass that the pair functions read (Solver::force_pass).
struct PairConsts {
  double alpha, beta, eta2; ///< artificial viscosity (pair/viscosity.hpp)
  double as_n;              ///< artificial stress exponent n (pair/artificial_stress.hpp)
  double xsph;              ///< XSPH epsilon (pair/xsph.hpp)
  double beta_s; ///< signal-velocity coefficient of the time step (physics.md "Time step")
  int as_ni;     ///< the artificial stress exponent when an integer in [0, 16], else -1
  double L[3];   ///< periodic box lengths (0: not periodic)
  const std::uint8_t* pressure_only; ///< [nb*nb] body pairs in contact only (pair/contact.hpp)
  int nb;
  const double* bulk; ///< per material: rho0 c0^2 (Pa), the contact stiffness of pressure pairs
  double h2;          ///< half the step: the predicted stress is S + h2 dS (Solver::prepare)
};

/// The separation x_ij reduced to its nearest periodic image (PER: any axis periodic).
template <bool PER> inline void min_image(const PairConsts& K, double& dx, double& dy, double& dz) {
  if constexpr (PER) {
    if (K.L[0] > 0) dx -= K.L[0] * std::nearbyint(dx / K.L[0]);
    if (K.L[1] > 0) dy -= K.L[1] * std::nearbyint(dy / K.L[1]);
    if (K.L[2] > 0) dz -= K.L[2] * std::nearbyint(dz / K.L[2]);
  } else {
    (void)K, (void)dx, (void)dy, (void)dz;
  }
}

/// Whether a pair at squared distance r2 lies inside the kernel support of h_ij.
inline bool in_support(double r2, double hij) {
  return r2 < kernel_support2 * hij * hij;
}

/// What both pair loops compute first for a pair: separation, h_ij, kernel value, gradient
/// grad_i W_ij = x_ij F and relative velocity (inline, so that the loops still vectorise).
struct PairGeom {
  double dx, dy, dz, r2, hij, w, gx, gy, gz, vijx, vijy, vijz;
  /// v_ij . x_ij (negative for approaching pairs)
  double vdotr() const { return vijx * dx + vijy * dy + vijz * dz; }
};
template <bool PER>
inline PairGeom pair_geometry(const PairConsts& K, const PairIn& qi, const PairIn& qj) {
  PairGeom g;
  g.dx = double(qi.x) - qj.x, g.dy = double(qi.y) - qj.y, g.dz = double(qi.z) - qj.z;
  min_image<PER>(K, g.dx, g.dy, g.dz);
  g.r2 = g.dx * g.dx + g.dy * g.dy + g.dz * g.dz;
  g.hij = 0.5 * (double(qi.h) + qj.h); // = h_i for equal h (exactly): symmetric for mixed spacings
  double F;
  kernel_pair_F(std::sqrt(g.r2), g.hij, g.w, F);
  g.gx = g.dx * F, g.gy = g.dy * F, g.gz = g.dz * F;
  g.vijx = double(qi.vx) - qj.vx, g.vijy = double(qi.vy) - qj.vy;
  g.vijz = double(qi.vz) - qj.vz;
  return g;
}

} // namespace sph

// Raw column pointers of the solver's state for the hot loops (solver.cpp, distributed.cpp).
#pragma once
#include "common/physics/solver.hpp"

#include <cstdint>

namespace sph {

/// Packed per-row inputs of the pair loops, written once per force pass by Solver::prepare for
/// the owned rows (the only place the predicted state is kept) and copied from their owners for
/// MPI ghosts and mirror images, so that a neighbour's data is two cache lines instead of a
/// dozen columns: predicted position, h, predicted velocity, mass; predicted density, sound speed
/// and the momentum-bracket stress s = (S - p I) / rho^2 (xx, yy, zz, xy, xz, yz).
/// The rows' number type: double, or float with the build option SPH_PAIR_SINGLE (one cache line
/// a row; the pair arithmetic stays double: the loops convert on load).
#if defined(SPH_PAIR_SINGLE) && SPH_PAIR_SINGLE
using pair_real = float;
#else
using pair_real = double;
#endif
struct alignas(64) PairIn {
  pair_real x, y, z, h, vx, vy, vz, m;
  pair_real rho, cs, s[6];
};
/// Packed accelerations for the second pass of the compatible energy update: the new (a) and
/// the previous force pass's (ao), and the mass (as in PairIn); padded to one cache line.
struct alignas(64) AccIn {
  double ax, ay, az, aox, aoy, aoz, m, pad;
};

/// The momentum-bracket vectors t_ij = T_ij grad W_ij of one block of kLanes (8) compacted list
/// entries, as the force loop computed them (x of the 8 entries, then y, then z), kept for the
/// energy loop of the same pass (compatible energy; docs/solver.md, "Stored pair terms").
struct alignas(64) PairT {
  double t[3][8];
};

/// Packed artificial-stress inputs (with artificial stress on): the tensor R (xx, yy, zz, xy, xz,
/// yz) and W(dp, h).
struct alignas(64) AsIn {
  double R[6], wdp;
  double fv; ///< the Balsara factor f of the viscosity switch (physics.viscosity_switch), else 0
};

struct Solver::Ptrs {
  std::uint64_t n = 0;          ///< owned particles
  std::uint64_t nt = 0;         ///< owned + ghost rows
  std::uint64_t lo = 0, hi = 0; ///< the rows the pair loops run over (a slab of the owned ones)
  const std::uint64_t* id = nullptr;
  double *x, *y, *z, *vx, *vy, *vz, *m, *rho, *e, *h, *p, *cs, *T, *sp;
  std::int32_t *body, *mat;
  double *S[6] = {}, *dS[6] = {}, *R[6] = {};
  double* Sp[6] = {}; ///< the predicted S (Solver::prepare), kept only for the wall friction
  /// The return map's scale of the predicted trial stress (Solver::prepare; 1 when elastic): the
  /// force loop's Jaumann rate takes the same returned stress as the momentum bracket.
  double* rf = nullptr;

  double *eps_p = nullptr, *edot = nullptr, *dmg = nullptr, *cl = nullptr;
  std::uint8_t* failed = nullptr;
  double *ax, *ay, *az, *drho, *dh = nullptr, *h0 = nullptr, *Q, *Cc, *erate;
  double *xr, *yr, *zr, *vsig, *rl;
  std::uint8_t *disturbed, *active, *lone = nullptr;
  double *B, *Dd;
  double *xsx = nullptr, *xsy = nullptr, *xsz = nullptr, *wdp = nullptr;
  /// Distension rho_s/rho (only where a body is homogenised, foam.model = "p-alpha"; 1 in the
  /// other bodies' rows): committed by Solver::prepare, read by the kicks and the Jaumann rate.
  double* alpha = nullptr;
  double* fbal = nullptr; ///< the Balsara factor of the last force pass (viscosity switch)
  double *afx = nullptr, *afy = nullptr, *afz = nullptr; ///< wall friction's part of a
  const PairIn* q = nullptr; ///< packed pair inputs, nt + 1 rows (set by Solver::prepare)
  /// Packed accelerations, nt + 1 rows (compatible energy only): the previous ones and m set by
  /// Solver::prepare, the new ones by the force loop (and the wall friction).
  AccIn* qa = nullptr;
  const AsIn* qs = nullptr; ///< packed artificial stress, nt + 1 rows (set by force_pass)
  /// Which list entries the force loop found within the kernel support: bit k of particle i's
  /// words (from smask_off[i] on) for entry k of its list, so that the energy loop of the same
  /// pass takes the same neighbours without testing them again (compatible energy only).
  std::uint64_t* smask = nullptr;
  const std::uint32_t* smask_off = nullptr;
  /// Stored pair terms (compatible energy, the vectorised loops): `tcap` blocks at `tst`, handed
  /// out by `tnext` as the force loop reaches each particle; i's from block toff[i] on (kNoStore:
  /// none, the energy loop recomputes them).
  PairT* tst = nullptr;
  std::uint32_t* toff = nullptr;
  std::uint64_t tcap = 0;
  std::uint64_t* tnext = nullptr; ///< taken with std::atomic_ref
  std::uint64_t tpass = 0;        ///< this pass, unique in the process (take_blocks)
};

inline constexpr std::uint32_t kNoStore = ~std::uint32_t(0);

} // namespace sph

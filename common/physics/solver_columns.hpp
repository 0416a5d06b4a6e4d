// The table of the solver's columns (solver.cpp, solver_columns()): per column its name, type,
// flags, unit, the effect that needs it, how it starts, the hot loops' pointer it binds to, how
// it reflects in a mirror image and when it travels to MPI ghosts and mirror images. It alone
// drives Solver::setup_columns, Solver::bind, the ghosts (distributed.cpp), the mirror images
// (symmetry.cpp) and, through the flags, the snapshots and checkpoints. docs/solver.md.
#pragma once
#include "common/physics/solver_ptrs.hpp"

#include <cstdint>
#include <vector>

namespace sph {

/// Which effects need a solver column.
enum class Need {
  always,
  strength,
  strength_friction,
  failure,
  variable_h,
  xsph,
  friction,
  balsara,
  artificial_stress,
  porous
};

/// A body of the scene is homogenised (foam.model = "p-alpha").
bool any_porous(const Scene& sc);
bool needed(Need n, const Scene& sc);

/// How a column starts: from the particle file (checked by Solver::check_input when `required`),
/// zeros (or the file's values where it has the column), or, only when the file lacks it, a copy
/// of the column `from`, ones, or the spacing of the particle's body in the scene.
enum class Init { file, zero, copy, one, body_spacing };

/// How a column's value at a mirror image follows from its source's, the image being reflected
/// across the planes of its mask m (bit a: the plane normal to axis a): copied (a scalar), the
/// identity (the source's id with m in bits 61-63), a vector's component along axis `axis`
/// (negated when m reflects that axis), a position along `axis` (mirrored about the plane,
/// 2 p - v), or component `axis` of a symmetric tensor (xx, yy, zz, xy, xz, yz: a shear component
/// is negated when m reflects one of its two axes).
enum class Mirror : std::uint8_t { scalar, id, vector, position, tensor };

/// When a column travels to an MPI ghost and a mirror image (bits of SolverColumn::travel): with
/// a new ghost or image at the list build (round 0), and in the step's refresh rounds 1 (before
/// the activity test), 2 (after the equation of state) and 3 (the compatible energy sums); and
/// whether it is reflected in place, as its Mirror kind says, when its particle drifts through a
/// plane and is put back as its own image (Solver::reflect_crossed: position, velocity, S and the
/// rates the next prediction reads, a, dS, the XSPH velocity and the friction's part of a; x0,
/// bound to no pointer, keeps the particle's own start).
/// The packed pair rows (PairIn, AsIn in round 2, AccIn in round 3) travel as whole rows beside
/// the columns: Solver::prepare writes them row by row, so a row is one copy (and one
/// reflection, reflect_row in symmetry.cpp) rather than a column each.
enum Travel : unsigned {
  kAtBuild = 1u << 0,
  kRound1 = 1u << 1,
  kRound2 = 1u << 2,
  kRound3 = 1u << 3,
  kOnCrossing = 1u << 4,
};

/// One column of the solver's particle store.
struct SolverColumn {
  const char* name;
  ColumnType type;
  unsigned flags; ///< kPersist, kCheckpoint or kScratch (files: snapshots, checkpoints)
  const char* unit;
  Need need;
  Init init = Init::zero;
  const char* from = nullptr; ///< Init::copy: the column copied
  /// The pointer of Solver::Ptrs it binds to: one of these, or none.
  double* Solver::Ptrs::*f64 = nullptr;
  double* (Solver::Ptrs::*f64x6)[6] = nullptr; ///< component `axis` of a six-component tensor
  std::uint8_t* Solver::Ptrs::*u8 = nullptr;
  std::int32_t* Solver::Ptrs::*i32 = nullptr;
  const std::uint64_t* Solver::Ptrs::*u64 = nullptr;
  Mirror mirror = Mirror::scalar;
  int axis = 0;        ///< Mirror::vector, position: the axis; Mirror::tensor: the component
  unsigned travel = 0; ///< Travel bits
};

/// Every column the solver reads or adds, in the order Solver::setup_columns adds them.
const std::vector<SolverColumn>& solver_columns();

/// Column c's storage as Solver::bind set it in P; nullptr where it binds to no pointer.
inline void* bound_column(const Solver::Ptrs& P, const SolverColumn& c) {
  if (c.f64) return P.*c.f64;
  if (c.f64x6) return (P.*c.f64x6)[c.axis];
  if (c.u8) return P.*c.u8;
  if (c.i32) return P.*c.i32;
  if (c.u64) return const_cast<std::uint64_t*>(P.*c.u64);
  return nullptr;
}

} // namespace sph

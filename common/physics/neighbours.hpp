// Neighbour search: a sparse cell grid (memory grows with the occupied cells, not the
// bounding box) of cell size >= cutoff, particles sorted by cell for locality, and full
// neighbour lists in CSR form (no fixed per-particle limit). Periodic axes wrap.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace sph {

struct PeriodicBox {
  std::array<bool, 3> on{false, false, false};
  std::array<double, 3> lo{}, hi{};
  bool any() const { return on[0] || on[1] || on[2]; }
  double length(int a) const { return hi[a] - lo[a]; }
};

class NeighbourGrid {
public:
  /// Sort key order for particles: by cell (z, y, x major), ties by `ids`.
  /// Returns the permutation new[i] = old[perm[i]].
  static std::vector<std::uint64_t> cell_order(const double* x, const double* y, const double* z,
                                               const std::uint64_t* ids, std::uint64_t n,
                                               double cell, const PeriodicBox& box,
                                               const double* origin = nullptr);

  /// Builds full neighbour lists: j is a neighbour of i (j != i) when |x_i - x_j| < cutoff
  /// (minimum image on periodic axes). Lists are ordered by cell, then by index.
  /// `origin` (optional, 3 values) fixes the cell lattice so that cells do not depend on which
  /// particles take part; `skip` (optional) leaves particles out: they get empty lists and
  /// appear in no list. With `ids`, particles of one cell are listed in id order (else in index
  /// order), so a list's order does not depend on how the particles are laid out in memory: a
  /// rank of a domain decomposition, holding its own particles and ghost copies in any order,
  /// lists them as one process would. Only the first `n_lists` particles get lists (the rest,
  /// ghosts, appear in lists only). With `radius` (n values, radius_i + radius_j <= cutoff for
  /// every pair) j is listed for i only when |x_i - x_j| < radius_i + radius_j: bodies of
  /// different spacing get lists sized to their own kernel supports, not to the largest.
  void build(const double* x, const double* y, const double* z, std::uint64_t n, double cutoff,
             const PeriodicBox& box, const double* origin = nullptr,
             const std::uint8_t* skip = nullptr, const std::uint64_t* ids = nullptr,
             std::uint64_t n_lists = ~std::uint64_t(0), const double* radius = nullptr);

  std::uint64_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  const std::uint64_t* offsets() const { return offsets_.data(); }
  const std::uint32_t* indices() const { return indices_.data(); }
  std::uint64_t pair_count() const { return indices_.size(); }
  std::uint64_t occupied_cells() const { return cell_keys_.size(); }
  double cutoff() const { return cutoff_; }
  /// Bytes held by the grid and the lists.
  std::uint64_t memory_bytes() const;

private:
  std::vector<std::uint64_t> offsets_;
  std::vector<std::uint32_t> indices_;
  std::vector<std::uint64_t> cell_keys_;  // sorted unique occupied cell keys
  std::vector<std::uint64_t> cell_start_; // start of each cell in `order_` (size cells+1)
  std::vector<std::uint32_t> order_;      // particle indices sorted by cell
  double cutoff_ = 0;
};

} // namespace sph

#include "common/geometry/foam.hpp"
#include "common/core/union_find.hpp"

#include "common/core/error.hpp"
#include "common/geometry/pore_index.hpp"
#include "common/geometry/random.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <numeric>

namespace sph::geom {

namespace {

std::string num(double v, int prec = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", prec, v);
  return b;
}

// Dense index box -> site number (-1: no site there).
std::vector<std::int32_t> site_grid(const BodyLattice& L) {
  if (L.size() >= std::size_t(std::numeric_limits<std::int32_t>::max()))
    throw RuntimeFailure("foam statistics: too many sites in one body");
  std::vector<std::int32_t> g(std::size_t(L.n[0]) * L.n[1] * L.n[2], -1);
  for (std::size_t s = 0; s < L.size(); ++s) {
    const auto& q = L.ijk[s];
    g[L.cell(q[0], q[1], q[2])] = static_cast<std::int32_t>(s);
  }
  return g;
}

// Site at (i, j, k), -1 outside the index box or where there is none.
inline std::int32_t at(const BodyLattice& L, const std::vector<std::int32_t>& g, std::int32_t i,
                       std::int32_t j, std::int32_t k) {
  if (i < 0 || j < 0 || k < 0 || i >= L.n[0] || j >= L.n[1] || k >= L.n[2]) return -1;
  return g[L.cell(i, j, k)];
}

// Straight lattice lines: cubic along the three axes; hcp along the three close-packed
// directions of a layer. step(+1/-1) moves one site along direction dir.
struct Lines {
  bool hcp;
  int count() const { return 3; }
  void step(int dir, int sign, std::int32_t& i, std::int32_t& j, std::int32_t& k) const {
    if (!hcp) {
      (dir == 0 ? i : dir == 1 ? j : k) += sign;
      return;
    }
    if (dir == 0) {
      i += sign;
      return;
    }
    if (sign > 0) {
      std::int32_t p = (j + k) & 1;
      i += dir == 1 ? p : p - 1;
      j += 1;
    } else {
      std::int32_t p = (j - 1 + k) & 1;
      i -= dir == 1 ? p : p - 1;
      j -= 1;
    }
  }
};

} // namespace

PointBlocks lattice_blocks(const BodyLattice& L, int edge) {
  edge = std::max(1, edge);
  // Only the block layers that hold sites (a slab of a streamed generation holds a few): the
  // blocks are the same cubes of the index box whatever part of the lattice L holds.
  std::int32_t kmin = 0, kmax = -1;
  for (const auto& q : L.ijk) {
    if (kmax < kmin) kmin = kmax = q[2];
    kmin = std::min(kmin, q[2]);
    kmax = std::max(kmax, q[2]);
  }
  const std::int64_t kb0 = kmax < kmin ? 0 : kmin / edge;
  const std::int64_t bi = (L.n[0] + edge - 1) / edge, bj = (L.n[1] + edge - 1) / edge,
                     bk = kmax < kmin ? 0 : kmax / edge - kb0 + 1;
  PointBlocks B;
  B.start.assign(std::size_t(bi * bj * bk) + 1, 0);
  auto key = [&](const std::array<std::int32_t, 3>& q) {
    return std::size_t(((q[2] / edge - kb0) * bj + q[1] / edge) * bi + q[0] / edge);
  };
  for (const auto& q : L.ijk)
    ++B.start[key(q) + 1];
  for (std::size_t b = 1; b < B.start.size(); ++b)
    B.start[b] += B.start[b - 1];
  B.order.resize(L.size());
  std::vector<std::uint64_t> fill(B.start.begin(), B.start.end() - 1);
  for (std::size_t s = 0; s < L.size(); ++s)
    B.order[fill[key(L.ijk[s])]++] = std::uint32_t(s);
  return B;
}

// The cut's density against its target (relative_density): an InputError saying why it was
// not reached within `tolerance` (the pores too small, or the lattice too coarse).
static void check_density_reached(const FoamCut& c, const std::string& key, double tolerance) {
  if (!c.target || std::abs(c.density_count - *c.target) <= tolerance) return;
  std::string why =
      c.density_count > *c.target
          ? "the pores cannot remove enough: at alpha = " + num(c.alpha) +
                " the density is still " + num(c.density_count, 4)
          : "the particle count cannot resolve it: the nearest reachable density is " +
                num(c.density_count, 4) + " (use a finer spacing)";
  throw InputError(key + ".relative_density = " + num(*c.target) + ": not reached within " +
                   num(tolerance) + ": " + why);
}

FoamCut cut_foam(const BodyLattice& L, const PoreSet& P, const FoamParams& fp,
                 const std::string& key, double tolerance) {
  FoamCut c;
  c.total = L.size();
  c.target = fp.target;
  if (c.total == 0) throw InputError(key + ": the body holds no particle at this spacing");
  std::vector<double> r1(P.u.size());
  for (std::size_t i = 0; i < r1.size(); ++i)
    r1[i] = P.u[i] * P.d / 2.0;
  PoreIndex idx(P.center, r1);
  const std::size_t N = c.total;
  if (N >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(key + ": too many particles in one foam body");
  // Blocks of about half a pore pitch: one kd-tree query per block.
  const PointBlocks blocks = lattice_blocks(L, std::clamp(int(0.5 * P.d / L.dx), 2, 8));

  if (fp.alpha) {
    c.alpha = *fp.alpha;
  } else {
    const double target = *fp.target;
    c.solved = true;
    // A first estimate of alpha from a subsample of the sites.
    std::size_t stride = std::max<std::size_t>(1, N / 20000);
    std::vector<Vec3> sub;
    for (std::size_t i = 0; i < N; i += stride)
      sub.push_back(L.pos[i]);
    std::vector<double> a(sub.size());
    if (idx.size())
      idx.max_ratio_many(sub.data(), sub.size(), idx.max_radius() / P.alpha_floor, a.data());
    std::sort(a.begin(), a.end());
    std::size_t q =
        std::min(a.size() - 1, std::size_t(std::max(0.0, std::ceil(target * a.size()) - 1)));
    double est = a[q];
    double lo = P.alpha_floor;
    if (std::isfinite(est) && est > 0) lo = std::max(P.alpha_floor, 0.85 * est);
    for (;;) {
      // Critical alpha of each site: it lies in a pore iff alpha < A[s] (for alpha >= lo).
      std::vector<double> A(N);
      if (idx.size()) idx.max_ratio_blocks(L.pos.data(), blocks, idx.max_radius() / lo, A.data());
      ++c.tree_passes;
      std::size_t kept_lo = 0;
      for (double v : A)
        kept_lo += v <= lo;
      if (double(kept_lo) / N > target + 0.5 * tolerance && lo > P.alpha_floor) {
        lo = std::max(P.alpha_floor, lo * 0.8);
        continue;
      }
      std::size_t want = std::size_t(std::llround(target * double(N)));
      want = std::clamp(want, std::max<std::size_t>(kept_lo, 1), N);
      // Order statistics are needed only near `want`: select a window [w0, w1) around it
      // (and the element at w1) instead of sorting everything; sort all only if the window
      // holds no usable gap.
      const std::size_t W = 1u << 16;
      std::size_t w0 = want > W + 1 ? want - W - 1 : 0, w1 = std::min(N, want + W + 1);
      std::nth_element(A.begin(), A.begin() + w0, A.end());
      if (w1 < N) std::nth_element(A.begin() + w0, A.begin() + w1, A.end());
      std::sort(A.begin() + w0, A.begin() + w1);
      // Kept count k is reached by alpha in [max(lo, A[k-1]), A[k]) when that is not empty.
      auto feasible = [&](std::size_t k, double& alpha) {
        if (k < std::max<std::size_t>(kept_lo, 1) || k > N || k < w0 + 1 || k > w1) return false;
        double a0 = std::max(lo, A[k - 1]);
        if (k == N) {
          alpha = std::isfinite(a0) ? a0 * 1.25 : a0;
          return std::isfinite(alpha);
        }
        double a1 = A[k];
        if (!(a0 * (1 + 1e-9) < a1)) return false;
        alpha = std::isfinite(a1) ? 0.5 * (a0 + a1) : a0 * 1.25;
        return std::isfinite(alpha);
      };
      bool found = false;
      for (int attempt = 0; attempt < 2 && !found; ++attempt) {
        if (attempt == 1) { // no gap in the window: everything sorted
          std::sort(A.begin(), A.end());
          w0 = 0;
          w1 = N;
        }
        for (std::size_t delta = 0; delta <= N && !found; ++delta) {
          double al;
          if (feasible(want + delta, al)) {
            c.alpha = al;
            found = true;
          } else if (delta <= want && feasible(want - delta, al)) {
            c.alpha = al;
            found = true;
          }
          if (want + delta > w1 && (delta > want || want - delta < w0 + 1)) break;
        }
      }
      if (!found) c.alpha = lo;
      break;
    }
  }

  c.radii = P.radii(c.alpha);
  c.removed.assign(N, 0);
  if (idx.size()) {
    idx.set_radii(c.radii);
    idx.inside_blocks(L.pos.data(), blocks, c.removed.data());
  }
  ++c.tree_passes;
  std::size_t removed = 0;
  for (auto r : c.removed)
    removed += r;
  c.kept = N - removed;
  c.density_count = double(c.kept) / double(N);
  check_density_reached(c, key, tolerance);
  return c;
}

int pore_block_edge(const PoreSet& P, const BodyLattice& L) {
  return std::clamp(int(0.5 * P.d / L.dx), 2, 8);
}

void cut_slab(const BodyLattice& slab, const PoreIndex& idx, int edge,
              std::vector<std::uint8_t>& removed) {
  removed.assign(slab.size(), 0);
  if (idx.size() && slab.size())
    idx.inside_blocks(slab.pos.data(), lattice_blocks(slab, edge), removed.data());
}

namespace {

// Every rank's doubles, in rank order, on every rank (one rank: `mine`).
std::vector<double> gather_all(const Comm& comm, std::vector<double> mine) {
  if (!comm.distributed()) return mine;
  std::vector<char> buf(mine.size() * sizeof(double));
  std::memcpy(buf.data(), mine.data(), buf.size());
  std::vector<double> all;
  for (const auto& b : comm.allgather(buf)) {
    const std::size_t n = b.size() / sizeof(double);
    all.resize(all.size() + n);
    std::memcpy(all.data() + all.size() - n, b.data(), b.size());
  }
  return all;
}

// Order statistics of the critical alphas of a lattice too large to hold them (cut_foam_slabs):
// the values (>= 0, so their bit patterns sort like them) are recomputed by passes over the
// slabs. A pass histograms the bit patterns in 2^20 bins; the bins holding the two ends of the
// wanted rank range are narrowed pass by pass (20 bits each) until each holds at most kCap
// values or one value only; one last pass collects the values between them.
class RankSelect {
public:
  using Pass = std::function<void(const std::function<void(const double*, std::size_t)>&)>;
  static constexpr std::uint64_t kCap = std::uint64_t(1) << 22;
  static constexpr int kBits = 20;

  static std::uint64_t key(double v) {
    std::uint64_t k;
    std::memcpy(&k, &v, sizeof k);
    return k;
  }
  static double value(std::uint64_t k) {
    double v;
    std::memcpy(&v, &k, sizeof v);
    return v;
  }
  /// Histogram of all values at the first level (bits 62..43), from a pass the caller makes.
  static std::size_t top_bin(double v) { return std::size_t(key(v) >> 43); }

  /// Ranks [r0, r1] of the values, given the first-level histogram `top` of them all.
  RankSelect(const Pass& pass, const std::vector<std::uint64_t>& top, std::uint64_t r0,
             std::uint64_t r1, const Comm& comm)
      : r0_(r0) {
    End e[2];
    const std::uint64_t rank[2] = {r0, r1};
    for (int q = 0; q < 2; ++q)
      narrow(e[q], top, 0, 43 + kBits, rank[q]);
    while (!e[0].done || !e[1].done) {
      std::vector<std::uint64_t> h[2];
      int child[2] = {0, 0};
      for (int q = 0; q < 2; ++q)
        if (!e[q].done) {
          child[q] = std::max(0, e[q].shift - kBits);
          h[q].assign(std::size_t(1) << (e[q].shift - child[q]), 0);
        }
      pass([&](const double* a, std::size_t n) {
        for (int q = 0; q < 2; ++q) {
          if (e[q].done) continue;
          const std::uint64_t lo = e[q].klo, w = std::uint64_t(1) << e[q].shift;
          for (std::size_t i = 0; i < n; ++i) {
            const std::uint64_t k = key(a[i]);
            if (k >= lo && k - lo < w) ++h[q][(k - lo) >> child[q]];
          }
        }
      });
      for (int q = 0; q < 2; ++q)
        if (!e[q].done) {
          comm.allreduce(h[q].data(), int(h[q].size()), Comm::Op::sum);
          narrow(e[q], h[q], e[q].klo, e[q].shift, rank[q]);
        }
    }
    // A one-value end bin over the cap stays a run; the rest is collected.
    const bool run0 = e[0].count > kCap, run1 = e[1].count > kCap;
    const std::uint64_t lo = e[0].klo, hi = e[1].klo + ((std::uint64_t(1) << e[1].shift) - 1);
    std::vector<double> v;
    pass([&](const double* a, std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t k = key(a[i]);
        if (k < lo || k > hi || (run0 && k == e[0].klo) || (run1 && k == e[1].klo)) continue;
        v.push_back(a[i]);
      }
    });
    v = gather_all(comm, std::move(v));
    std::sort(v.begin(), v.end());
    base_ = e[0].base;
    if (run0) runs_.push_back({value(e[0].klo), e[0].count});
    for (double x : v)
      if (!runs_.empty() && runs_.back().first == x && !(run1 && key(x) == e[1].klo))
        ++runs_.back().second;
      else
        runs_.push_back({x, 1});
    if (run1 && !(run0 && e[1].klo == e[0].klo)) runs_.push_back({value(e[1].klo), e[1].count});
    std::uint64_t c = base_;
    for (auto& r : runs_) {
      c += r.second;
      ends_.push_back(c);
    }
    if (ends_.empty() || ends_.back() <= r1 || base_ > r0)
      throw RuntimeFailure("internal: streamed alpha solve lost ranks " + std::to_string(r0) +
                           ".." + std::to_string(r1));
  }
  /// The value of rank r (r0 <= r <= r1).
  double at(std::uint64_t r) const {
    auto it = std::upper_bound(ends_.begin(), ends_.end(), r);
    return runs_[std::size_t(it - ends_.begin())].first;
  }

private:
  struct End {
    std::uint64_t klo = 0, base = 0, count = 0;
    int shift = 0;
    bool done = false;
  };
  // From the histogram h of the keys in [klo, klo + 2^width) (bins of 2^(width - log2 |h|)),
  // the bin holding rank r.
  static void narrow(End& e, const std::vector<std::uint64_t>& h, std::uint64_t klo, int width,
                     std::uint64_t r) {
    int bw = width;
    for (std::size_t n = h.size(); n > 1; n >>= 1)
      --bw;
    std::uint64_t c = e.base;
    for (std::size_t b = 0; b < h.size(); ++b) {
      if (r < c + h[b]) {
        e.klo = klo + (std::uint64_t(b) << bw);
        e.base = c;
        e.count = h[b];
        e.shift = bw;
        e.done = e.count <= kCap || bw == 0;
        return;
      }
      c += h[b];
    }
    throw RuntimeFailure("internal: streamed alpha solve: rank " + std::to_string(r) +
                         " beyond the values");
  }
  std::uint64_t r0_, base_ = 0;
  std::vector<std::pair<double, std::uint64_t>> runs_;
  std::vector<std::uint64_t> ends_;
};

} // namespace

FoamCut cut_foam_slabs(const SlabWalk& W, const PoreSet& P, const FoamParams& fp,
                       const std::string& key, double tolerance, const Comm& comm) {
  FoamCut c;
  c.total = W.sites();
  c.target = fp.target;
  if (c.total == 0) throw InputError(key + ": the body holds no particle at this spacing");
  std::vector<double> r1(P.u.size());
  for (std::size_t i = 0; i < r1.size(); ++i)
    r1[i] = P.u[i] * P.d / 2.0;
  PoreIndex idx(P.center, r1);
  const std::size_t N = c.total;
  if (N >= std::numeric_limits<std::uint32_t>::max())
    throw InputError(key + ": too many particles in one foam body");
  const int edge = pore_block_edge(P, W.layout());
  // One pass of every site through the kd-tree: f(critical alphas of a slab) slab by slab.
  auto ratio_pass = [&](double reach) {
    return [&, reach](const std::function<void(const double*, std::size_t)>& f) {
      std::vector<double> A;
      W.each([&](const BodyLattice& s, std::size_t) {
        A.assign(s.size(), 0.0);
        if (idx.size())
          idx.max_ratio_blocks(s.pos.data(), lattice_blocks(s, edge), reach, A.data());
        f(A.data(), A.size());
      });
      ++c.tree_passes;
    };
  };

  if (fp.alpha) {
    c.alpha = *fp.alpha;
  } else {
    // The steps of cut_foam, with its sorted critical alphas A replaced by RankSelect.
    const double target = *fp.target;
    c.solved = true;
    std::size_t stride = std::max<std::size_t>(1, N / 20000);
    std::vector<Vec3> sub;
    W.each([&](const BodyLattice& s, std::size_t first) {
      for (std::size_t i = (stride - first % stride) % stride; i < s.size(); i += stride)
        sub.push_back(s.pos[i]);
    });
    std::vector<double> a(sub.size());
    if (idx.size())
      idx.max_ratio_many(sub.data(), sub.size(), idx.max_radius() / P.alpha_floor, a.data());
    a = gather_all(comm, std::move(a));
    std::sort(a.begin(), a.end());
    std::size_t q =
        std::min(a.size() - 1, std::size_t(std::max(0.0, std::ceil(target * a.size()) - 1)));
    double est = a[q];
    double lo = P.alpha_floor;
    if (std::isfinite(est) && est > 0) lo = std::max(P.alpha_floor, 0.85 * est);
    for (;;) {
      const auto pass = ratio_pass(idx.max_radius() / lo);
      std::size_t kept_lo = 0;
      std::vector<std::uint64_t> top(std::size_t(1) << RankSelect::kBits, 0);
      pass([&](const double* A, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
          kept_lo += A[i] <= lo;
          ++top[RankSelect::top_bin(A[i])];
        }
      });
      {
        std::uint64_t k = kept_lo;
        comm.allreduce(&k, 1, Comm::Op::sum);
        kept_lo = std::size_t(k);
        comm.allreduce(top.data(), int(top.size()), Comm::Op::sum);
      }
      if (double(kept_lo) / N > target + 0.5 * tolerance && lo > P.alpha_floor) {
        lo = std::max(P.alpha_floor, lo * 0.8);
        continue;
      }
      std::size_t want = std::size_t(std::llround(target * double(N)));
      want = std::clamp(want, std::max<std::size_t>(kept_lo, 1), N);
      // cut_foam's search for the kept count nearest `want` that a gap between two distinct
      // critical values allows, over the ranks of a window [w0, w1]: first its window, then
      // (where cut_foam sorts everything) windows 8 times wider until the nearest count found
      // is nearer than either edge of the window (or the window is everything).
      const std::size_t Wn = 1u << 16;
      std::size_t w0 = want > Wn + 1 ? want - Wn - 1 : 0, w1 = std::min(N, want + Wn + 1);
      bool found = false;
      for (int attempt = 0; !found; ++attempt) {
        if (attempt > 0) {
          if (w0 == 0 && w1 == N) break;
          const std::size_t D = 8 * (w1 - w0);
          w0 = want > D ? want - D : 0;
          w1 = std::min(N, want + D);
          if (w1 - w0 > (std::size_t(1) << 24))
            throw InputError(key + ".relative_density = " + num(target) +
                             ": no step of the particle count near the target within " +
                             std::to_string(w1 - w0) +
                             " sites, too many to solve in slabs (foamgen --stream); give "
                             "alpha instead, or run foamgen without --stream");
        }
        const RankSelect S(pass, top, w0, std::min(w1, N - 1), comm);
        auto feasible = [&](std::size_t k, double& alpha) {
          if (k < std::max<std::size_t>(kept_lo, 1) || k > N || k < w0 + 1 || k > w1) return false;
          double a0 = std::max(lo, S.at(k - 1));
          if (k == N) {
            alpha = std::isfinite(a0) ? a0 * 1.25 : a0;
            return std::isfinite(alpha);
          }
          double a1 = S.at(k);
          if (!(a0 * (1 + 1e-9) < a1)) return false;
          alpha = std::isfinite(a1) ? 0.5 * (a0 + a1) : a0 * 1.25;
          return std::isfinite(alpha);
        };
        for (std::size_t delta = 0; delta <= N; ++delta) {
          // In a widened window a count at this distance is the nearest of all only if the
          // window holds every count this near (counts below max(kept_lo, 1) never qualify).
          if (attempt > 0) {
            const bool low_ok = w0 == 0 || delta > want ||
                                want - delta < std::max<std::size_t>(kept_lo, 1) ||
                                want - delta >= w0 + 1;
            const bool high_ok = want + delta <= w1 || w1 == N;
            if (!low_ok || !high_ok) break;
          }
          double al;
          if (feasible(want + delta, al)) {
            c.alpha = al;
            found = true;
          } else if (delta <= want && feasible(want - delta, al)) {
            c.alpha = al;
            found = true;
          }
          if (found) break;
          if (want + delta > w1 && (delta > want || want - delta < w0 + 1)) break;
        }
      }
      if (!found) c.alpha = lo;
      break;
    }
  }

  c.radii = P.radii(c.alpha);
  if (idx.size()) idx.set_radii(c.radii);
  std::size_t removed = 0;
  std::vector<std::uint8_t> rm;
  W.each([&](const BodyLattice& s, std::size_t) {
    cut_slab(s, idx, edge, rm);
    for (auto r : rm)
      removed += r;
  });
  ++c.tree_passes;
  removed = std::size_t(comm.sum(std::uint64_t(removed)));
  c.kept = N - removed;
  c.density_count = double(c.kept) / double(N);
  check_density_reached(c, key, tolerance);
  return c;
}

Pieces connected_pieces(const BodyLattice& L, const std::vector<std::uint8_t>& in_set) {
  auto g = site_grid(L);
  auto offs = neighbour_offsets(L);
  const std::size_t N = L.size();
  UnionFind uf(N);
  for (std::size_t s = 0; s < N; ++s) {
    if (!in_set[s]) continue;
    const auto& q = L.ijk[s];
    for (const auto& o : offs[2 * (q[2] & 1) + (q[1] & 1)]) {
      std::int32_t t = at(L, g, q[0] + o[0], q[1] + o[1], q[2] + o[2]);
      if (t > std::int32_t(s) && in_set[t]) uf.unite(std::uint32_t(s), std::uint32_t(t));
    }
  }
  Pieces p;
  p.label.assign(N, -1);
  std::vector<std::int32_t> root_label(N, -1);
  for (std::size_t s = 0; s < N; ++s) {
    if (!in_set[s]) continue;
    std::uint32_t r = uf.find(std::uint32_t(s));
    if (root_label[r] < 0) {
      root_label[r] = std::int32_t(p.size.size());
      p.size.push_back(0);
    }
    p.label[s] = root_label[r];
    ++p.size[root_label[r]];
  }
  return p;
}

namespace {
// The statistics of foam_pore_stats (no warnings yet).
FoamStats pore_part(const ShapeSpec& shape, const PoreSet& P, const FoamCut& cut,
                    const FoamParams& fp, const FoamStatsOptions& opt) {
  FoamStats st;
  st.density_count = cut.density_count;
  PoreIndex idx(P.center, cut.radii);

  // --- Independent void estimate: Monte Carlo over the union of spheres clipped to the body.
  {
    Aabb b = shape_bounds(shape);
    Rng rng(mix_seed(fp.seed, 1));
    std::vector<Vec3> pts;
    pts.reserve(opt.mc_samples);
    std::uint64_t tries = 0;
    while (pts.size() < opt.mc_samples && tries < 100 * opt.mc_samples) {
      Vec3 p{rng.uniform(b.lo[0], b.hi[0]), rng.uniform(b.lo[1], b.hi[1]),
             rng.uniform(b.lo[2], b.hi[2])};
      ++tries;
      if (shape_contains(shape, p)) pts.push_back(p);
    }
    std::vector<std::uint8_t> in(pts.size());
    idx.inside_many(pts.data(), pts.size(), in.data());
    std::uint64_t hits = 0;
    for (auto v : in)
      hits += v;
    st.mc_samples = pts.size();
    double pv = pts.empty() ? 0.0 : double(hits) / double(pts.size());
    st.density_mc = 1.0 - pv;
    st.density_mc_stderr = pts.empty() ? 0.0 : std::sqrt(pv * (1 - pv) / double(pts.size()));
  }

  // --- Pores in the body and their sizes.
  std::vector<std::uint32_t> in_body;
  std::vector<std::uint8_t> crosses(P.center.size(), 0);
  for (std::size_t i = 0; i < P.center.size(); ++i) {
    double sd = shape_signed_distance(shape, P.center[i]);
    double r = cut.radii[i];
    if (sd < r && r > 0) {
      in_body.push_back(std::uint32_t(i));
      if (sd > -r) {
        crosses[i] = 1;
        ++st.pores_cut_surface;
      }
    }
  }
  st.pores_in_body = in_body.size();
  if (!in_body.empty()) {
    double s1 = 0, s2 = 0, mn = 1e300, mx = 0;
    for (auto i : in_body) {
      double D = 2 * cut.radii[i];
      s1 += D;
      s2 += D * D;
      mn = std::min(mn, D);
      mx = std::max(mx, D);
    }
    double n = double(in_body.size());
    st.pore_d_mean = s1 / n;
    st.pore_d_std = n > 1 ? std::sqrt(std::max(0.0, (s2 - s1 * s1 / n) / (n - 1))) : 0.0;
    st.pore_d_min = mn;
    st.pore_d_max = mx;
    int bins = (mx - mn > 1e-9 * mx) ? std::max(1, opt.histogram_bins) : 1;
    st.hist_edges.resize(bins + 1);
    for (int k = 0; k <= bins; ++k)
      st.hist_edges[k] = mn + (mx - mn) * k / bins;
    st.hist_counts.assign(bins, 0);
    for (auto i : in_body) {
      double D = 2 * cut.radii[i];
      int k = bins == 1 ? 0 : std::min(bins - 1, int((D - mn) / (mx - mn) * bins));
      ++st.hist_counts[k];
    }
  }

  // --- Irregularity of the arrangement: nearest-neighbour distances of the pore centres in
  // the body (cell hash of pitch d; a nearest neighbour is searched ring by ring until no
  // closer one can exist), the windows between overlapping pores, and the void
  // autocorrelation at a lag of one pitch.
  {
    const double d = P.d;
    std::vector<std::uint32_t> centred;
    for (auto i : in_body)
      if (shape_contains(shape, P.center[i])) centred.push_back(i);
    if (centred.size() >= 2 && d > 0) {
      Aabb b{};
      b.lo = b.hi = P.center[centred[0]];
      for (auto i : centred)
        for (int a = 0; a < 3; ++a) {
          b.lo[a] = std::min(b.lo[a], P.center[i][a]);
          b.hi[a] = std::max(b.hi[a], P.center[i][a]);
        }
      std::array<std::int64_t, 3> nc{};
      for (int a = 0; a < 3; ++a)
        nc[a] = std::max<std::int64_t>(1, std::int64_t((b.hi[a] - b.lo[a]) / d) + 1);
      auto cell_of = [&](const Vec3& p, int a) {
        return std::clamp<std::int64_t>(std::int64_t((p[a] - b.lo[a]) / d), 0, nc[a] - 1);
      };
      const std::size_t ncell = std::size_t(nc[0] * nc[1] * nc[2]);
      std::vector<std::uint32_t> start(ncell + 1, 0), items(centred.size());
      auto key = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        return std::size_t((k * nc[1] + j) * nc[0] + i);
      };
      for (auto i : centred)
        ++start[key(cell_of(P.center[i], 0), cell_of(P.center[i], 1), cell_of(P.center[i], 2)) + 1];
      for (std::size_t c = 1; c <= ncell; ++c)
        start[c] += start[c - 1];
      {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (auto i : centred)
          items[fill[key(cell_of(P.center[i], 0), cell_of(P.center[i], 1),
                         cell_of(P.center[i], 2))]++] = i;
      }
      std::vector<double> nn(centred.size());
      const std::int64_t maxring = std::max({nc[0], nc[1], nc[2]});
#pragma omp parallel for schedule(dynamic, 64)
      for (std::size_t q = 0; q < centred.size(); ++q) {
        const Vec3& p = P.center[centred[q]];
        const std::int64_t ci = cell_of(p, 0), cj = cell_of(p, 1), ck = cell_of(p, 2);
        double best = std::numeric_limits<double>::infinity();
        // Ring r holds the cells at Chebyshev distance r; a point there is at least (r-1) d
        // away, so the search ends once that exceeds the best distance found.
        for (std::int64_t r = 0; r <= maxring; ++r) {
          if (double(r - 1) * d > best) break;
          for (std::int64_t k = ck - r; k <= ck + r; ++k)
            for (std::int64_t j = cj - r; j <= cj + r; ++j)
              for (std::int64_t i = ci - r; i <= ci + r; ++i) {
                if (std::max({std::abs(i - ci), std::abs(j - cj), std::abs(k - ck)}) != r) continue;
                if (i < 0 || j < 0 || k < 0 || i >= nc[0] || j >= nc[1] || k >= nc[2]) continue;
                const std::size_t c = key(i, j, k);
                for (std::uint32_t t = start[c]; t < start[c + 1]; ++t) {
                  const std::uint32_t o = items[t];
                  if (o == centred[q]) continue;
                  const Vec3& w = P.center[o];
                  best = std::min(best, std::sqrt((w[0] - p[0]) * (w[0] - p[0]) +
                                                  (w[1] - p[1]) * (w[1] - p[1]) +
                                                  (w[2] - p[2]) * (w[2] - p[2])));
                }
              }
        }
        nn[q] = best / d;
      }
      auto moments = [](std::vector<double>& v, double& mean, double& cv, double& p05, double* p50,
                        double& p95) {
        double s1 = 0, s2 = 0;
        for (double x : v) {
          s1 += x;
          s2 += x * x;
        }
        const double n = double(v.size());
        mean = s1 / n;
        const double var = n > 1 ? std::max(0.0, (s2 - s1 * s1 / n) / (n - 1)) : 0.0;
        cv = mean > 0 ? std::sqrt(var) / mean : 0.0;
        std::sort(v.begin(), v.end());
        auto pct = [&](double f) { return v[std::size_t(std::llround(f * (n - 1)))]; };
        p05 = pct(0.05);
        if (p50) *p50 = pct(0.5);
        p95 = pct(0.95);
      };
      moments(nn, st.nn_mean, st.nn_cv, st.nn_p05, &st.nn_p50, st.nn_p95);

      std::vector<std::uint8_t> is_centred(P.center.size(), 0);
      for (auto i : centred)
        is_centred[i] = 1;
      std::vector<double> win;
      for (auto [i, j] : idx.overlapping_pairs()) {
        if (!is_centred[i] && !is_centred[j]) continue;
        const Vec3 &a = P.center[i], &c = P.center[j];
        const double D = std::sqrt((a[0] - c[0]) * (a[0] - c[0]) + (a[1] - c[1]) * (a[1] - c[1]) +
                                   (a[2] - c[2]) * (a[2] - c[2]));
        const double r1 = cut.radii[i], r2 = cut.radii[j];
        if (!(D > 0)) continue;
        // The lens plane lies x from centre i; the window is its circle of radius a.
        if (!(D > std::abs(r1 - r2)) || !(D < r1 + r2)) continue; // one swallows the other
        const double x = (D * D + r1 * r1 - r2 * r2) / (2 * D);
        win.push_back(2 * std::sqrt(std::max(0.0, r1 * r1 - x * x)) / d);
      }
      st.windows = win.size();
      st.windows_per_pore = 2.0 * double(win.size()) / double(centred.size());
      if (!win.empty())
        moments(win, st.window_mean, st.window_cv, st.window_p05, nullptr, st.window_p95);
    }
    // Void autocorrelation at lags of one and two pitches along the frame axes.
    const Frame fr = shape_frame(shape);
    const Aabb bb = shape_bounds(shape);
    for (int lag = 1; lag <= 2 && d > 0; ++lag)
      for (int a = 0; a < 3; ++a) {
        Rng rng(mix_seed(fp.seed, 2 + 3 * (lag - 1) + a));
        const double L = lag * d;
        std::vector<Vec3> pts;
        const std::uint64_t want = std::max<std::uint64_t>(1000, opt.mc_samples / 4);
        pts.reserve(2 * want);
        for (std::uint64_t tries = 0; pts.size() < 2 * want && tries < 200 * want; ++tries) {
          Vec3 p{rng.uniform(bb.lo[0], bb.hi[0]), rng.uniform(bb.lo[1], bb.hi[1]),
                 rng.uniform(bb.lo[2], bb.hi[2])};
          Vec3 q{p[0] + L * fr.e[a][0], p[1] + L * fr.e[a][1], p[2] + L * fr.e[a][2]};
          if (!shape_contains(shape, p) || !shape_contains(shape, q)) continue;
          pts.push_back(p);
          pts.push_back(q);
        }
        if (pts.size() < 200) continue; // the body is not that long along this axis
        std::vector<std::uint8_t> in(pts.size());
        idx.inside_many(pts.data(), pts.size(), in.data());
        double n1 = 0, n11 = 0;
        for (std::size_t k = 0; k < pts.size(); k += 2) {
          n1 += in[k] + in[k + 1];
          n11 += in[k] && in[k + 1];
        }
        const double m = double(pts.size() / 2);
        const double phi = n1 / (2 * m);
        if (phi > 0 && phi < 1)
          (lag == 1 ? st.void_corr_pitch : st.void_corr_two_pitches)[a] =
              (n11 / m - phi * phi) / (phi - phi * phi);
      }
  }

  // --- Open share from the sphere-overlap graph (by sphere volume).
  {
    const std::uint32_t M = std::uint32_t(P.center.size());
    UnionFind uf(M + 1);
    std::vector<std::uint8_t> inb(M, 0);
    for (auto i : in_body)
      inb[i] = 1;
    for (auto [i, j] : idx.overlapping_pairs())
      if (inb[i] && inb[j]) uf.unite(i, j);
    for (auto i : in_body)
      if (crosses[i]) uf.unite(i, M);
    double vall = 0, vopen = 0;
    for (auto i : in_body) {
      double v = std::pow(cut.radii[i], 3);
      vall += v;
      if (uf.find(i) == uf.find(M)) vopen += v;
    }
    st.open_share_pores = vall > 0 ? vopen / vall : 0.0;
  }

  return st;
}

// The warnings of the statistics (the lattice ones only where they were computed).
void finish_warnings(FoamStats& st, double dx) {
  if (st.lattice_stats && st.wall_particles_median < 2)
    st.warnings.push_back("fewer than two particles across the walls (median " +
                          num(st.wall_particles_median) + "; " + num(100 * st.thin_wall_share, 3) +
                          " % of the solid is one particle thick): reduce the spacing (now " +
                          num(dx * 1e3) + " mm)");
  if (st.lattice_stats && !st.holds_together)
    st.warnings.push_back("the solid does not hold together: the largest connected piece has " +
                          num(100 * st.largest_piece_share, 4) + " % of the solid particles (" +
                          std::to_string(st.solid_pieces) + " pieces)");
  if (st.mc_samples &&
      std::abs(st.density_mc - st.density_count) > std::max(0.01, 4 * st.density_mc_stderr))
    st.warnings.push_back("the particle-count density " + num(st.density_count, 4) +
                          " differs from the geometric (Monte Carlo) density " +
                          num(st.density_mc, 4) + ": the lattice resolves the pores coarsely");
}
} // namespace

FoamStats foam_pore_stats(const ShapeSpec& shape, const PoreSet& P, const FoamCut& cut,
                          const FoamParams& fp, const FoamStatsOptions& opt) {
  FoamStats st = pore_part(shape, P, cut, fp, opt);
  st.lattice_stats = false;
  finish_warnings(st, 0);
  return st;
}

FoamStats foam_stats(const BodyLattice& L, const ShapeSpec& shape, const PoreSet& P,
                     const FoamCut& cut, const FoamParams& fp, const FoamStatsOptions& opt) {
  FoamStats st = pore_part(shape, P, cut, fp, opt);
  const std::size_t N = L.size();
  // --- Lattice connectivity: solid pieces; void sites connected to the outside.
  auto g = site_grid(L);
  auto offs = neighbour_offsets(L);
  {
    std::vector<std::uint8_t> solid(N);
    for (std::size_t s = 0; s < N; ++s)
      solid[s] = cut.removed[s] ? 0 : 1;
    Pieces pc = connected_pieces(L, solid);
    std::uint64_t big = 0, tot = 0;
    for (auto v : pc.size) {
      big = std::max(big, v);
      tot += v;
    }
    st.solid_sites = tot;
    st.solid_pieces = pc.size.size();
    st.largest_piece_share = tot ? double(big) / double(tot) : 0.0;
    st.holds_together = st.largest_piece_share >= 0.99;
  }
  {
    const std::uint32_t OUT = std::uint32_t(N);
    UnionFind uf(N + 1);
    std::size_t nvoid = 0;
    for (std::size_t s = 0; s < N; ++s) {
      if (!cut.removed[s]) continue;
      ++nvoid;
      const auto& q = L.ijk[s];
      for (const auto& o : offs[2 * (q[2] & 1) + (q[1] & 1)]) {
        std::int32_t t = at(L, g, q[0] + o[0], q[1] + o[1], q[2] + o[2]);
        if (t < 0)
          uf.unite(std::uint32_t(s), OUT); // on the body's surface
        else if (cut.removed[t])
          uf.unite(std::uint32_t(s), std::uint32_t(t));
      }
    }
    st.void_sites = nvoid;
    std::size_t open = 0;
    std::vector<std::uint8_t> seen(N + 1, 0);
    std::uint32_t out_root = uf.find(OUT);
    st.site_class.assign(N, 0);
    for (std::size_t s = 0; s < N; ++s) {
      if (!cut.removed[s]) continue;
      std::uint32_t r = uf.find(std::uint32_t(s));
      st.site_class[s] = r == out_root ? 1 : 2;
      if (r == out_root)
        ++open;
      else if (!seen[r]) {
        seen[r] = 1;
        ++st.closed_voids;
      }
    }
    st.open_share = nvoid ? double(open) / double(nvoid) : 0.0;
  }

  // --- Wall resolution: at every solid site, the fewest consecutive solid sites through it
  // along any straight lattice line (cubic: the axes; hcp: the close-packed directions of
  // a layer). The median over the solid says how many particles the walls are across.
  {
    Lines lines{L.kind == LatticeKind::hcp};
    std::vector<std::uint16_t> run(N, std::numeric_limits<std::uint16_t>::max());
    auto solid_at = [&](std::int32_t i, std::int32_t j, std::int32_t k) {
      std::int32_t t = at(L, g, i, j, k);
      return t >= 0 && !cut.removed[t] ? t : -1;
    };
    for (int dir = 0; dir < lines.count(); ++dir) {
      for (std::size_t s = 0; s < N; ++s) {
        if (cut.removed[s]) continue;
        auto q = L.ijk[s];
        std::int32_t i = q[0], j = q[1], k = q[2];
        lines.step(dir, -1, i, j, k);
        if (solid_at(i, j, k) >= 0) continue; // not the start of a run
        // Count the run, then write its length to every site of it.
        std::uint32_t len = 0;
        i = q[0], j = q[1], k = q[2];
        for (std::int32_t t = std::int32_t(s); t >= 0; t = solid_at(i, j, k)) {
          ++len;
          lines.step(dir, +1, i, j, k);
        }
        std::uint16_t l16 = std::uint16_t(std::min<std::uint32_t>(len, 65535));
        i = q[0], j = q[1], k = q[2];
        for (std::int32_t t = std::int32_t(s); t >= 0; t = solid_at(i, j, k)) {
          run[t] = std::min(run[t], l16);
          lines.step(dir, +1, i, j, k);
        }
      }
    }
    std::vector<std::uint64_t> hist(65536, 0);
    std::uint64_t nsolid = 0;
    for (std::size_t s = 0; s < N; ++s)
      if (!cut.removed[s]) {
        ++hist[run[s]];
        ++nsolid;
      }
    if (nsolid) {
      std::uint64_t acc = 0;
      for (std::size_t v = 0; v < hist.size(); ++v) {
        acc += hist[v];
        if (2 * acc >= nsolid) {
          st.wall_particles_median = double(v);
          break;
        }
      }
      st.thin_wall_share = double(hist[1]) / double(nsolid);
    }
  }

  finish_warnings(st, L.dx);
  return st;
}

} // namespace sph::geom

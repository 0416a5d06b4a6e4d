// Domain decomposition of the solver over MPI ranks (docs/mpi.md).
//
// Each rank owns the particles inside its region, a box of a recursive coordinate bisection
// of the particles weighted by their cost, and holds ghost copies of the other ranks'
// particles that lie within the list cutoff of its region. Regions, ownership (migration) and
// ghost sets change only at a neighbour-list rebuild; between rebuilds the ghosts' fields are
// refreshed in three rounds per step (state before the pass, pair-term fields after the
// equation of state, accelerations for the compatible energy sums). Along periodic axes a
// particle is a ghost of the ranks whose region's nearest periodic image is within the cutoff
// (the lists and pair loops take the minimum image, as on one process); with symmetry planes
// each rank mirrors its ghosts as well as its own particles (symmetry.cpp).
//
// Why the result equals one rank's bit for bit: every rate of a particle is a sum over its
// neighbour list, and the list order depends only on cell and particle id (NeighbourGrid::build
// with ids), never on where a particle sits in memory; ghosts carry exact copies of their
// owner's values; the global decisions (time step, rebuild, dormancy, wake-up) are minima,
// maxima or logical ors, which are exact. Only the diagnostics' sums of per-rank sums differ
// from one rank's, within round-off.
#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/physics/solver.hpp"
#include "common/physics/solver_columns.hpp"
#include "common/physics/solver_ptrs.hpp"

#include <algorithm>
#include <cmath>
#include <compare>
#include <cstring>
#include <limits>
#include <numeric>

namespace sph {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

char* column_bytes(ParticleStore::Column& c) {
  return std::visit([](auto& v) { return reinterpret_cast<char*>(v.data()); }, c.data);
}
const char* column_bytes(const ParticleStore::Column& c) {
  return std::visit([](const auto& v) { return reinterpret_cast<const char*>(v.data()); }, c.data);
}

/// Appends rows `rows` of the chosen columns to `out`, column by column.
void pack_rows(const ParticleStore& ps, const std::vector<std::size_t>& cols,
               const std::uint32_t* rows, std::size_t nrows, std::vector<char>& out) {
  std::size_t bytes = 0;
  for (std::size_t c : cols)
    bytes += type_size(ps.columns()[c].type) * nrows;
  std::size_t at = out.size();
  out.resize(at + bytes);
  for (std::size_t c : cols) {
    const auto& col = ps.columns()[c];
    const std::size_t es = type_size(col.type);
    const char* src = column_bytes(col);
    for (std::size_t k = 0; k < nrows; ++k, at += es)
      std::memcpy(out.data() + at, src + std::size_t(rows[k]) * es, es);
  }
}

/// Appends the rows of a buffer made by pack_rows (same columns) to `ps`, ids kept.
void unpack_rows(ParticleStore& ps, const std::vector<std::size_t>& cols, const char* buf,
                 std::size_t bytes) {
  std::size_t row_bytes = 0;
  for (std::size_t c : cols)
    row_bytes += type_size(ps.columns()[c].type);
  if (row_bytes == 0 || bytes == 0) return;
  if (bytes % row_bytes != 0) throw RuntimeFailure("internal: ragged particle message");
  const std::size_t k = bytes / row_bytes;
  const std::uint64_t n0 = ps.size(), next = ps.next_id();
  ps.resize(n0 + k);
  ps.set_next_id(next);
  std::size_t at = 0;
  for (std::size_t c : cols) {
    auto& col = ps.columns()[c];
    const std::size_t es = type_size(col.type);
    std::memcpy(column_bytes(col) + n0 * es, buf + at, k * es);
    at += k * es;
  }
}

/// Makes room for `n` rows in every column at once, exactly: rows appended by unpack_rows, one
/// message after the other, would otherwise grow each column by doubling, leaving a rank with
/// room for up to twice its rows after a migration.
void reserve_rows(ParticleStore& ps, std::uint64_t n) {
  for (auto& c : ps.columns())
    std::visit([n](auto& v) { v.reserve(n); }, c.data);
}

/// The rows in the messages of pack_rows over `cols`.
std::uint64_t message_rows(const ParticleStore& ps, const std::vector<std::size_t>& cols,
                           const std::vector<std::vector<char>>& recv, int skip) {
  std::size_t row_bytes = 0;
  for (std::size_t c : cols)
    row_bytes += type_size(ps.columns()[c].type);
  std::uint64_t k = 0;
  for (int r = 0; r < int(recv.size()); ++r)
    if (r != skip && row_bytes) k += recv[r].size() / row_bytes;
  return k;
}

std::vector<std::size_t> all_columns(const ParticleStore& ps) {
  std::vector<std::size_t> c(ps.columns().size());
  std::iota(c.begin(), c.end(), 0);
  return c;
}

/// Squared distance from (x, y, z) to the box [lo, hi]; along a periodic axis of `per` to the
/// nearest of the box's periodic images: the box clipped to the periodic box, the point inside
/// that (wrapped at the list build), so the images one box length to either side are the only
/// ones that can be nearer. The axes are independent, so the sum of each axis's nearest is the
/// distance to the nearest image.
double box_dist2(const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                 const PeriodicBox& per, double x, double y, double z) {
  const double p[3] = {x, y, z};
  double d2 = 0;
  for (int a = 0; a < 3; ++a) {
    double d = std::max({0.0, lo[a] - p[a], p[a] - hi[a]});
    if (per.on[a]) {
      const double l = std::max(lo[a], per.lo[a]), h = std::min(hi[a], per.hi[a]);
      const double L = per.length(a);
      d = kInf;
      for (int k = -1; k <= 1; ++k) {
        const double q = p[a] + double(k) * L;
        d = std::min(d, std::max({0.0, l - q, q - h}));
      }
    }
    d2 += d * d;
  }
  return d2;
}

} // namespace

void agree_bodies(const Comm& comm, std::vector<std::uint8_t>& dormant,
                  std::vector<std::array<double, 3>>& v0, std::vector<std::uint8_t>& seen) {
  if (!comm.distributed()) return;
  const std::size_t nb = dormant.size();
  std::vector<char> mine(nb * (2 + 3 * sizeof(double)));
  char* w = mine.data();
  for (std::size_t b = 0; b < nb; ++b) {
    *w++ = char(dormant[b]);
    *w++ = char(seen[b]);
    std::memcpy(w, v0[b].data(), 3 * sizeof(double));
    w += 3 * sizeof(double);
  }
  auto all = comm.allgather(mine);
  std::vector<std::uint8_t> d(nb, 1), s(nb, 0);
  std::vector<std::array<double, 3>> v(nb);
  for (const auto& buf : all) {
    const char* r = buf.data();
    for (std::size_t b = 0; b < nb; ++b) {
      const bool db = r[0] != 0, sb = r[1] != 0;
      std::array<double, 3> vb;
      std::memcpy(vb.data(), r + 2, 3 * sizeof(double));
      r += 2 + 3 * sizeof(double);
      d[b] &= std::uint8_t(db);
      if (!sb) continue;
      if (!s[b])
        s[b] = 1, v[b] = vb;
      else if (v[b] != vb)
        d[b] = 0;
    }
  }
  dormant = d, seen = s, v0 = v;
}

int Solver::owner_of(double x, double y, double z) const {
  for (std::size_t r = 0; r < regions_.size(); ++r) {
    const Region& R = regions_[r];
    if (x >= R.lo[0] && x < R.hi[0] && y >= R.lo[1] && y < R.hi[1] && z >= R.lo[2] && z < R.hi[2])
      return int(r);
  }
  return comm_.rank(); // not a finite position: stays (the solver's checks report it)
}

void Solver::drop_ghosts() {
  mirror_src_.clear();
  mirror_mask_.clear();
  mirror_from_ = n_own_;
  if (ps_.size() == n_own_) return;
  const std::uint64_t next = ps_.next_id();
  ps_.resize(n_own_);
  ps_.set_next_id(next);
  for (auto& s : ghost_send_)
    s.clear();
  ghost_from_.assign(comm_.size() + 1, n_own_);
  bind();
}

// Cost weight of owned particle i for the bisection: evaluated last step 1, quiet 0.2, dormant
// 0.01.
double Solver::cost_weight(std::uint64_t i) const {
  const Ptrs& P = *p_;
  if (!dormant_.empty() && dormant_[P.body[i]]) return 0.01;
  return P.active[i] ? 1.0 : 0.2;
}

void Solver::decompose() {
  const Ptrs& P = *p_;
  std::vector<double> w(P.n);
  for (std::uint64_t i = 0; i < P.n; ++i)
    w[i] = cost_weight(i);
  const double* X[3] = {P.x, P.y, P.z};
  regions_.assign(comm_.size(), Region{{-kInf, -kInf, -kInf}, {kInf, kInf, kInf}});
  auto inside = [&](const Region& R, std::uint64_t i) {
    for (int a = 0; a < 3; ++a)
      if (!(X[a][i] >= R.lo[a] && X[a][i] < R.hi[a])) return false;
    return true;
  };
  // Depth first over groups of ranks; every rank takes part in every group's reductions.
  struct Job {
    int r0, r1;
    Region R;
  };
  std::vector<Job> todo{{0, comm_.size(), regions_[0]}};
  while (!todo.empty()) {
    Job j = todo.back();
    todo.pop_back();
    if (j.r1 - j.r0 == 1) {
      regions_[j.r0] = j.R;
      continue;
    }
    double bb[7] = {kInf, kInf, kInf, kInf, kInf, kInf, 0.0}; // lo, -hi
    for (std::uint64_t i = 0; i < P.n; ++i)
      if (inside(j.R, i))
        for (int a = 0; a < 3; ++a)
          bb[a] = std::min(bb[a], X[a][i]), bb[3 + a] = std::min(bb[3 + a], -X[a][i]);
    comm_.allreduce(bb, 6, Comm::Op::min);
    int axis = 0;
    double ext = -1;
    for (int a = 0; a < 3; ++a)
      if (bb[a] <= -bb[3 + a] && -bb[3 + a] - bb[a] > ext) ext = -bb[3 + a] - bb[a], axis = a;
    const int nl = (j.r1 - j.r0) / 2;
    double cut;
    if (ext < 0) { // no particle in this region: any cut inside it will do
      const double lo = j.R.lo[0], hi = j.R.hi[0];
      cut = std::isfinite(lo) && std::isfinite(hi) ? 0.5 * (lo + hi)
            : std::isfinite(lo)                    ? lo + 1.0
            : std::isfinite(hi)                    ? hi - 1.0
                                                   : 0.0;
      axis = 0;
    } else {
      double W = 0;
      for (std::uint64_t i = 0; i < P.n; ++i)
        if (inside(j.R, i)) W += w[i];
      W = comm_.sum(W);
      const double target = W * double(nl) / double(j.r1 - j.r0);
      double lo = bb[axis], hi = -bb[3 + axis];
      hi += 1e-9 * std::max(1.0, std::fabs(hi)); // the cut is exclusive on the right
      for (int it = 0; it < 40 && hi - lo > 0; ++it) {
        const double c = 0.5 * (lo + hi);
        double wl = 0;
        for (std::uint64_t i = 0; i < P.n; ++i)
          if (X[axis][i] < c && inside(j.R, i)) wl += w[i];
        wl = comm_.sum(wl);
        (wl < target ? lo : hi) = c;
      }
      cut = hi;
    }
    Region L = j.R, Rr = j.R;
    L.hi[axis] = cut;
    Rr.lo[axis] = cut;
    todo.push_back({j.r0 + nl, j.r1, Rr});
    todo.push_back({j.r0, j.r0 + nl, L});
  }
}

bool Solver::migrate(bool by_ref) {
  const Ptrs& P = *p_;
  const double* X = by_ref ? P.xr : P.x;
  const double* Y = by_ref ? P.yr : P.y;
  const double* Z = by_ref ? P.zr : P.z;
  const int me = comm_.rank(), np = comm_.size();
  std::vector<std::vector<std::uint32_t>> go(np);
  std::vector<std::uint8_t> keep(P.n, 1);
  bool moved = false;
  for (std::uint64_t i = 0; i < P.n; ++i) {
    const int r = owner_of(X[i], Y[i], Z[i]);
    if (r != me) go[r].push_back(std::uint32_t(i)), keep[i] = 0, moved = true;
  }
  if (!comm_.any(moved)) return false;
  const auto cols = all_columns(ps_);
  std::vector<std::vector<char>> send(np);
  for (int r = 0; r < np; ++r)
    if (!go[r].empty()) pack_rows(ps_, cols, go[r].data(), go[r].size(), send[r]);
  auto recv = comm_.exchange(send);
  ps_.keep(keep);
  reserve_rows(ps_, ps_.size() + message_rows(ps_, cols, recv, me));
  for (int r = 0; r < np; ++r)
    if (r != me) unpack_rows(ps_, cols, recv[r].data(), recv[r].size());
  n_own_ = ps_.size();
  bind();
  return true;
}

void Solver::distribute(bool by_ref) {
  if (regions_.empty()) decompose();
  migrate(by_ref);
  // Rebalance when the heaviest rank carries over 10 % more than the mean.
  const Ptrs& P = *p_;
  double w = 0;
  for (std::uint64_t i = 0; i < P.n; ++i)
    w += cost_weight(i);
  double v[2] = {w, w};
  comm_.allreduce(v, 1, Comm::Op::sum);
  comm_.allreduce(v + 1, 1, Comm::Op::max);
  const double mean = v[0] / comm_.size();
  if (v[1] > 1.1 * mean) {
    decompose();
    migrate(by_ref);
  }
}

void Solver::make_ghosts(double cutoff) {
  const Ptrs& P = *p_;
  const int me = comm_.rank(), np = comm_.size();
  ghost_send_.assign(np, {});
  // A hair over the cutoff: the lists compare distances rounded otherwise (the minimum image
  // across a periodic box, a mirror image's coordinates), and a ghost too many is harmless.
  const double c2 = cutoff * cutoff * (1.0 + 1e-9);
  for (std::uint64_t i = 0; i < P.n; ++i) {
    if (!skip_.empty() && skip_[i]) continue; // dormant: in no list anywhere
    for (int r = 0; r < np; ++r)
      if (r != me &&
          box_dist2(regions_[r].lo, regions_[r].hi, box_, P.xr[i], P.yr[i], P.zr[i]) < c2)
        ghost_send_[r].push_back(std::uint32_t(i));
  }
  // What a ghost needs before the step's refreshes (refresh_ghosts) bring the rest: the columns
  // that travel at the build (solver_columns(): identity, mass, body, material, spacing for
  // contact, and the positions the lists are built from).
  std::vector<std::size_t> cols;
  for (const SolverColumn& c : solver_columns())
    if ((c.travel & kAtBuild) && needed(c.need, scene_))
      cols.push_back(std::size_t(&ps_.column(c.name) - ps_.columns().data()));
  std::vector<std::vector<char>> send(np);
  for (int r = 0; r < np; ++r)
    if (!ghost_send_[r].empty())
      pack_rows(ps_, cols, ghost_send_[r].data(), ghost_send_[r].size(), send[r]);
  auto recv = comm_.exchange(send);
  reserve_rows(ps_, ps_.size() + message_rows(ps_, cols, recv, me));
  ghost_from_.assign(np + 1, n_own_);
  for (int r = 0; r < np; ++r) {
    ghost_from_[r] = ps_.size();
    if (r != me) unpack_rows(ps_, cols, recv[r].data(), recv[r].size());
  }
  ghost_from_[np] = ps_.size();
  bind();
  if (!skip_.empty()) skip_.resize(p_->nt, 0); // ghosts are never dormant
}

void Solver::refresh_ghosts(int round) {
  if (!comm_.distributed()) {
    refresh_mirrors(round);
    return;
  }
  Ptrs& P = *p_;
  struct Field {
    char* base;
    std::size_t size;
  };
  std::vector<Field> f;
  // The columns of this round (solver_columns(), bound by bind()).
  const unsigned bit = 1u << round;
  for (const SolverColumn& c : solver_columns()) {
    if (!(c.travel & bit) || !needed(c.need, scene_)) continue;
    void* base = bound_column(P, c);
    if (base) f.push_back({static_cast<char*>(base), type_size(c.type)});
  }
  // Whole packed rows (solver_ptrs.hpp) as one field each: the pair loops' rows (prepare) in
  // round 2, the packed accelerations, new and previous, for the compatible energy sums in 3.
  auto rows = [&](auto& v) {
    if (!v.empty()) f.push_back({reinterpret_cast<char*>(v.data()), sizeof(v[0])});
  };
  if (round == 2) {
    rows(pk_);
    if (P.qs) rows(pks_);
  } else if (round == 3) {
    rows(pka_);
  }
  std::size_t row = 0;
  for (const Field& x : f)
    row += x.size;
  const int np = comm_.size();
  std::vector<std::vector<char>> send(np), recv(np);
  for (int r = 0; r < np; ++r) {
    const auto& rows = ghost_send_[r];
    if (!rows.empty()) {
      send[r].resize(rows.size() * row);
      char* out = send[r].data();
      for (const Field& x : f)
        for (std::uint32_t i : rows) {
          std::memcpy(out, x.base + std::size_t(i) * x.size, x.size);
          out += x.size;
        }
    }
    recv[r].resize((ghost_from_[r + 1] - ghost_from_[r]) * row);
  }
  recv[comm_.rank()].clear();
  comm_.exchange_known(send, recv);
  for (int r = 0; r < np; ++r) {
    if (r == comm_.rank()) continue;
    const std::uint64_t g0 = ghost_from_[r], k = ghost_from_[r + 1] - g0;
    if (k == 0) continue; // nothing from this rank (and no buffer to read)
    const char* in = recv[r].data();
    for (const Field& x : f) {
      std::memcpy(x.base + g0 * x.size, in, k * x.size);
      in += k * x.size;
    }
  }
  refresh_mirrors(round);
}

ParticleStore Solver::gather(const ParticleStore* local) const {
  const ParticleStore& L = local ? *local : ps_;
  const std::uint64_t n = local ? L.size() : n_own_;
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < L.columns().size(); ++c)
    if (L.columns()[c].flags & (kWrite | kCheckpoint)) cols.push_back(c);
  std::vector<std::uint32_t> rows(n);
  std::iota(rows.begin(), rows.end(), 0u);
  std::vector<char> mine;
  pack_rows(L, cols, rows.data(), rows.size(), mine);
  auto all = comm_.gather(mine);
  ParticleStore out;
  if (comm_.rank() != 0) return out;
  for (std::size_t c : cols) {
    const auto& col = L.columns()[c];
    out.add(col.name, col.type, col.flags, col.unit);
  }
  std::vector<std::size_t> oc(cols.size());
  for (std::size_t k = 0; k < cols.size(); ++k)
    oc[k] = std::size_t(&out.column(L.columns()[cols[k]].name) - out.columns().data());
  for (const auto& buf : all)
    unpack_rows(out, oc, buf.data(), buf.size());
  out.meta = L.meta;
  out.set_next_id(next_id0_);
  // The row order one process has: by cell of the last list build, then id; by id before.
  std::vector<std::uint64_t> perm;
  const std::uint64_t* id = out.u64(col::id);
  if (initialised_ && out.has(col::xr)) {
    perm =
        NeighbourGrid::cell_order(out.f64(col::xr), out.f64(col::yr), out.f64(col::zr), id,
                                  out.size(), grid_.cutoff(), box_, dom_lo_.data(), grid_.axes());
  } else {
    perm.resize(out.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::sort(perm.begin(), perm.end(),
              [&](std::uint64_t a, std::uint64_t b) { return id[a] < id[b]; });
  }
  out.permute(perm);
  return out;
}

namespace {
/// A row's place in one process's order: (cell, id), or (0, id) by id alone.
struct OrderKey {
  std::uint64_t cell, id;
  auto operator<=>(const OrderKey&) const = default;
};
} // namespace

ParticleStore Solver::output_share(std::uint64_t& first, std::uint64_t& total,
                                   const ParticleStore* local) const {
  const ParticleStore& L = local ? *local : ps_;
  const std::uint64_t n = local ? L.size() : n_own_;
  std::vector<std::size_t> cols;
  for (std::size_t c = 0; c < L.columns().size(); ++c)
    if (L.columns()[c].flags & (kWrite | kCheckpoint)) cols.push_back(c);
  // gather()'s order: by cell of the last list build, then id; by id before the first build.
  const bool by_cell =
      initialised_ && L.has(col::xr) && (L.column(col::xr).flags & (kWrite | kCheckpoint));
  auto keys_of = [&](const ParticleStore& S, std::uint64_t m) {
    std::vector<OrderKey> k(m);
    const std::uint64_t* id = S.u64(col::id);
    std::vector<std::uint64_t> cell;
    if (by_cell)
      cell = NeighbourGrid::cell_keys(S.f64(col::xr), S.f64(col::yr), S.f64(col::zr), m,
                                      grid_.cutoff(), box_, dom_lo_.data(), grid_.axes());
    for (std::uint64_t i = 0; i < m; ++i)
      k[i] = {by_cell ? cell[i] : 0, id[i]};
    return k;
  };
  auto sorted_order = [](const std::vector<OrderKey>& k) {
    std::vector<std::uint64_t> perm(k.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::sort(perm.begin(), perm.end(),
              [&](std::uint64_t a, std::uint64_t b) { return k[a] < k[b]; });
    return perm;
  };
  const std::vector<OrderKey> key = keys_of(L, n);
  const std::vector<std::uint64_t> perm = sorted_order(key);

  // Splitters from regular samples of every rank's sorted keys.
  const int np = comm_.size();
  constexpr std::uint64_t kSamples = 64;
  std::vector<char> mine;
  const std::uint64_t ns = std::min(n, kSamples);
  mine.resize(ns * sizeof(OrderKey));
  for (std::uint64_t j = 0; j < ns; ++j)
    std::memcpy(mine.data() + j * sizeof(OrderKey), &key[perm[j * n / ns]], sizeof(OrderKey));
  std::vector<OrderKey> samples;
  for (const auto& buf : comm_.allgather(mine)) {
    const std::size_t k0 = samples.size(), k = buf.size() / sizeof(OrderKey);
    samples.resize(k0 + k);
    if (k) std::memcpy(samples.data() + k0, buf.data(), k * sizeof(OrderKey));
  }
  std::sort(samples.begin(), samples.end());
  std::vector<OrderKey> split; // rank d gets the keys in [split[d - 1], split[d])
  for (int d = 1; d < np && !samples.empty(); ++d)
    split.push_back(samples[std::size_t(d) * samples.size() / std::size_t(np)]);

  // Each rank's rows, in key order, to the rank whose key range holds them: the counts first,
  // then one column at a time (so that no more than the share and one column's messages are
  // held at once, not a second copy of every row).
  std::vector<std::vector<std::uint32_t>> rows(np);
  for (std::uint64_t j = 0; j < n; ++j) {
    const std::uint64_t i = perm[j];
    const auto d = std::upper_bound(split.begin(), split.end(), key[i]) - split.begin();
    rows[std::size_t(d)].push_back(std::uint32_t(i));
  }
  std::vector<std::vector<char>> send(np), recv(np);
  for (int d = 0; d < np; ++d) {
    const std::uint64_t k = rows[d].size();
    send[d].resize(sizeof k);
    std::memcpy(send[d].data(), &k, sizeof k);
  }
  recv = comm_.exchange(send);
  std::vector<std::uint64_t> from(np + 1, 0);
  for (int r = 0; r < np; ++r) {
    std::uint64_t k = 0;
    if (recv[r].size() == sizeof k) std::memcpy(&k, recv[r].data(), sizeof k);
    from[r + 1] = from[r] + k;
  }
  ParticleStore out;
  for (std::size_t c : cols) {
    const auto& col = L.columns()[c];
    out.add(col.name, col.type, col.flags, col.unit);
  }
  out.resize(from[np]);
  for (std::size_t c : cols) {
    const auto& src = L.columns()[c];
    auto& dst = out.column(src.name);
    const std::size_t es = type_size(src.type);
    const char* in = column_bytes(src);
    for (int d = 0; d < np; ++d) {
      send[d].resize(rows[d].size() * es);
      char* w = send[d].data();
      for (std::uint32_t i : rows[d]) {
        std::memcpy(w, in + std::size_t(i) * es, es);
        w += es;
      }
      recv[d].resize((from[d + 1] - from[d]) * es);
    }
    recv[comm_.rank()].clear();
    comm_.exchange_known(send, recv);
    char* o = column_bytes(dst);
    for (int r = 0; r < np; ++r)
      if (!recv[r].empty()) std::memcpy(o + from[r] * es, recv[r].data(), recv[r].size());
  }
  send = {};
  recv = {};
  out.meta = L.meta;
  out.set_next_id(next_id0_);
  out.permute(sorted_order(keys_of(out, out.size())));

  std::vector<char> cnt(sizeof(std::uint64_t));
  const std::uint64_t m = out.size();
  std::memcpy(cnt.data(), &m, sizeof m);
  first = total = 0;
  const auto counts = comm_.allgather(cnt);
  for (int r = 0; r < np; ++r) {
    std::uint64_t c = 0;
    std::memcpy(&c, counts[r].data(), sizeof c);
    if (r < comm_.rank()) first += c;
    total += c;
  }
  return out;
}

} // namespace sph

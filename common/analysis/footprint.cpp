#include "common/analysis/footprint.hpp"

#include "common/core/columns.hpp"

#include <algorithm>
#include <cmath>

namespace sph {

Footprint::Footprint(const ParticleStore& ps, const std::vector<std::uint64_t>& idx,
                     const std::vector<double>& spacing, const PlaneFrame& frame, double scale,
                     bool initial) {
  if (idx.empty()) return;
  const Positions pos = initial ? initial_positions(ps) : current_positions(ps);
  sq_.reserve(idx.size());
  double smax = 0, smin = std::numeric_limits<double>::infinity();
  bbox_ = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
           -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (auto i : idx) {
    Vec3 p{pos.x[i], pos.y[i], pos.z[i]};
    const double half = 0.5 * spacing[i] * scale;
    const double w = dot(p, frame.n);
    Square s{dot(p, frame.u), dot(p, frame.v), half, w + half, w - half};
    sq_.push_back(s);
    smax = std::max(smax, 2 * half);
    smin = std::min(smin, 2 * half);
    bbox_[0] = std::min(bbox_[0], s.u - half);
    bbox_[1] = std::min(bbox_[1], s.v - half);
    bbox_[2] = std::max(bbox_[2], s.u + half);
    bbox_[3] = std::max(bbox_[3], s.v + half);
  }
  cell_ = smax;
  eps_ = 1e-9 * smin;
  const double inv = 1.0 / cell_;
  for (std::uint32_t k = 0; k < sq_.size(); ++k) {
    const Square& s = sq_[k];
    const auto i0 = static_cast<std::int64_t>(std::floor((s.u - s.half - eps_) * inv));
    const auto i1 = static_cast<std::int64_t>(std::floor((s.u + s.half + eps_) * inv));
    const auto j0 = static_cast<std::int64_t>(std::floor((s.v - s.half - eps_) * inv));
    const auto j1 = static_cast<std::int64_t>(std::floor((s.v + s.half + eps_) * inv));
    for (auto i = i0; i <= i1; ++i)
      for (auto j = j0; j <= j1; ++j)
        cells_[key(i, j)].push_back(k);
  }
  for (auto& [k, list] : cells_)
    std::sort(list.begin(), list.end(), [&](auto a, auto b) {
      if (sq_[a].top != sq_[b].top) return sq_[a].top > sq_[b].top;
      return a < b;
    });
}

bool Footprint::covered(const P2& p) const {
  return std::isfinite(top(p));
}

bool Footprint::covered_within(const P2& p, double tol) const {
  if (sq_.empty()) return false;
  const double inv = 1.0 / cell_;
  // Squares are listed in the cells they overlap: search the cells within tol of p.
  const auto i0 = static_cast<std::int64_t>(std::floor((p[0] - tol) * inv));
  const auto i1 = static_cast<std::int64_t>(std::floor((p[0] + tol) * inv));
  const auto j0 = static_cast<std::int64_t>(std::floor((p[1] - tol) * inv));
  const auto j1 = static_cast<std::int64_t>(std::floor((p[1] + tol) * inv));
  for (auto i = i0; i <= i1; ++i)
    for (auto j = j0; j <= j1; ++j)
      if (const auto* list = cell_list(i, j))
        for (auto k : *list) {
          const Square& s = sq_[k];
          if (std::abs(p[0] - s.u) <= s.half + tol + eps_ &&
              std::abs(p[1] - s.v) <= s.half + tol + eps_)
            return true;
        }
  return false;
}

double Footprint::top(const P2& p) const {
  if (sq_.empty()) return -std::numeric_limits<double>::infinity();
  const double inv = 1.0 / cell_;
  const auto* list = cell_list(static_cast<std::int64_t>(std::floor(p[0] * inv)),
                               static_cast<std::int64_t>(std::floor(p[1] * inv)));
  if (list)
    for (auto k : *list) {
      const Square& s = sq_[k];
      if (std::abs(p[0] - s.u) <= s.half + eps_ && std::abs(p[1] - s.v) <= s.half + eps_)
        return s.top;
    }
  return -std::numeric_limits<double>::infinity();
}

namespace {
// Slab intersection of the ray p + t d (t >= 0) with [lo, hi] on one axis; narrows [t0, t1].
inline bool slab(double p, double d, double lo, double hi, double& t0, double& t1) {
  if (d == 0) return p >= lo && p <= hi;
  double a = (lo - p) / d, b = (hi - p) / d;
  if (a > b) std::swap(a, b);
  t0 = std::max(t0, a);
  t1 = std::min(t1, b);
  return t0 <= t1;
}
} // namespace

double Footprint::cast(const P2& p, const P2& d, double tol) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (sq_.empty()) return inf;
  if (tol > 0.0 ? covered_within(p, tol) : covered(p)) return 0.0;
  // Where the ray leaves the bounding box (or misses it).
  double b0 = 0, b1 = inf;
  if (!slab(p[0], d[0], bbox_[0], bbox_[2], b0, b1) ||
      !slab(p[1], d[1], bbox_[1], bbox_[3], b0, b1))
    return inf;
  const double inv = 1.0 / cell_;
  std::int64_t i = static_cast<std::int64_t>(std::floor(p[0] * inv));
  std::int64_t j = static_cast<std::int64_t>(std::floor(p[1] * inv));
  const int si = d[0] > 0 ? 1 : (d[0] < 0 ? -1 : 0);
  const int sj = d[1] > 0 ? 1 : (d[1] < 0 ? -1 : 0);
  double tmx = si == 0 ? inf : ((static_cast<double>(i) + (si > 0 ? 1 : 0)) * cell_ - p[0]) / d[0];
  double tmy = sj == 0 ? inf : ((static_cast<double>(j) + (sj > 0 ? 1 : 0)) * cell_ - p[1]) / d[1];
  const double dtx = si == 0 ? inf : cell_ / std::abs(d[0]);
  const double dty = sj == 0 ? inf : cell_ / std::abs(d[1]);
  double t_enter = 0;
  while (t_enter <= b1) {
    const double t_exit = std::min(tmx, tmy);
    if (const auto* list = cell_list(i, j)) {
      double best = inf;
      for (auto k : *list) {
        const Square& s = sq_[k];
        double t0 = 0, t1 = inf;
        const double h = s.half + eps_ + tol;
        if (slab(p[0], d[0], s.u - h, s.u + h, t0, t1) &&
            slab(p[1], d[1], s.v - h, s.v + h, t0, t1))
          best = std::min(best, t0);
      }
      if (best <= t_exit) return best;
    }
    if (tmx < tmy) {
      t_enter = tmx;
      tmx += dtx;
      i += si;
    } else {
      t_enter = tmy;
      tmy += dty;
      j += sj;
    }
  }
  return inf;
}

} // namespace sph

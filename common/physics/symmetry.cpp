// Symmetry planes (run.symmetry): the model is the part of a mirror-symmetric problem on the +
// side of planes normal to x, y and/or z through run.symmetry_point. Each owned particle and MPI
// ghost within the list cutoff of a plane (or of two or three planes together) gets a mirror
// image per plane combination, appended after the owned rows and the ghosts at every list
// rebuild. On several ranks each rank mirrors its own rows and its ghosts, no image is sent: the
// image of a particle on the model's side is never nearer to a particle on that side than the
// particle itself, so the ghosts (every particle within the cutoff of the rank's region) are the
// sources of every image an owned particle lists, and each rank lists what one process lists. An
// image carries its source's state reflected: position mirrored, the velocity and acceleration
// components along a reflected axis negated, the stress-like tensors' off-diagonal components
// that mix a reflected and an unreflected axis negated; scalars copied: which columns, and each
// one's kind, come from the column table (solver_columns.hpp), the packed pair rows from
// reflect_row below. The pair loops then see the complete neighbourhood, so the plane carries no
// shear and no normal motion in the mean: a frictionless rigid wall or the mid-plane of a
// symmetric impact. docs/solver.md.
#include "common/core/error.hpp"
#include "common/physics/solver.hpp"
#include "common/physics/solver_columns.hpp"
#include "common/physics/solver_ptrs.hpp"
#include "common/physics/strength.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sph {

namespace {
// Tensor components in the order xx, yy, zz, xy, xz, yz: the axes each one mixes.
constexpr int kTa[6] = {0, 1, 2, 0, 0, 1}, kTb[6] = {0, 1, 2, 1, 2, 2};

/// Value v of kind `kind` along `axis` (solver_columns.hpp, Mirror) reflected across the planes
/// of mask m; p2 = 2 p, p the plane normal to `axis` (kind position).
inline double reflect_value(double v, Mirror kind, int axis, int m, double p2) {
  switch (kind) {
  case Mirror::position:
    return m >> axis & 1 ? p2 - v : v;
  case Mirror::vector:
    return m >> axis & 1 ? -v : v;
  case Mirror::tensor:
    return ((m >> kTa[axis]) ^ (m >> kTb[axis])) & 1 ? -v : v;
  case Mirror::scalar:
  case Mirror::id:
    break;
  }
  return v;
}

/// The images n0 + g (g < k) of the sources src[g] reflected across the planes of mask[g].
struct Images {
  std::uint64_t n0, k;
  const std::uint32_t* src;
  const std::uint8_t* mask;
};

template <class T> void copy_images(T* f, const Images& im) {
#pragma omp parallel for schedule(static)
  for (std::uint64_t g = 0; g < im.k; ++g)
    f[im.n0 + g] = f[im.src[g]];
}

/// An f64 column of kind K along `axis` at the images (p2 = 2 p, p the plane normal to `axis`):
/// the kind is a template argument, so the loop does the kind's work alone.
template <Mirror K> void reflect_images(double* f, int axis, double p2, const Images& im) {
#pragma omp parallel for schedule(static)
  for (std::uint64_t g = 0; g < im.k; ++g)
    f[im.n0 + g] = reflect_value(f[im.src[g]], K, axis, im.mask[g], p2);
}

void reflect_images(double* f, Mirror kind, int axis, double p2, const Images& im) {
  switch (kind) {
  case Mirror::position:
    return reflect_images<Mirror::position>(f, axis, p2, im);
  case Mirror::vector:
    return reflect_images<Mirror::vector>(f, axis, p2, im);
  case Mirror::tensor:
    return reflect_images<Mirror::tensor>(f, axis, p2, im);
  case Mirror::scalar:
  case Mirror::id:
    return copy_images(f, im);
  }
}

/// The columns of solver_columns() that travel with `bit` (Travel), from their sources to the
/// images, each reflected as its row of the table says.
void mirror_columns(const Solver::Ptrs& P, const Scene& sc, unsigned bit, const Images& im) {
  for (const SolverColumn& c : solver_columns()) {
    if (!(c.travel & bit) || !needed(c.need, sc)) continue;
    void* base = bound_column(P, c);
    if (!base) continue;
    switch (c.type) {
    case ColumnType::f64:
      reflect_images(static_cast<double*>(base), c.mirror, c.axis,
                     2.0 * sc.run.symmetry_point[c.axis], im);
      break;
    case ColumnType::u8:
      copy_images(static_cast<std::uint8_t*>(base), im);
      break;
    case ColumnType::i32:
      copy_images(static_cast<std::int32_t*>(base), im);
      break;
    case ColumnType::u64: {
      std::uint64_t* id = static_cast<std::uint64_t*>(base);
      if (c.mirror != Mirror::id) {
        copy_images(id, im);
        break;
      }
      // unique, and fixed by the source: a stable order
      for (std::uint64_t g = 0; g < im.k; ++g)
        id[im.n0 + g] = id[im.src[g]] | std::uint64_t(im.mask[g]) << 61;
      break;
    }
    }
  }
}

/// A symmetric tensor (xx, yy, zz, xy, xz, yz) reflected along the mask's axes: the diagonal
/// is unchanged, a shear component changes sign when one of its two axes is reflected.
template <class T> void reflect_tensor(T* t, int m) {
  for (int c = 3; c < 6; ++c)
    if (((m >> kTa[c]) ^ (m >> kTb[c])) & 1) t[c] = -t[c];
}

// The packed rows (solver_ptrs.hpp) reflected member by member: Solver::prepare and the force
// loop write them as whole rows, so an image's row is its source's, copied and reflected in one
// go (p2[a] = 2 p_a).
void reflect_row(PairIn& r, int m, const double* p2) {
  pair_real* pos[3] = {&r.x, &r.y, &r.z};
  pair_real* vel[3] = {&r.vx, &r.vy, &r.vz};
  for (int a = 0; a < 3; ++a)
    if (m >> a & 1) *pos[a] = pair_real(p2[a] - *pos[a]), *vel[a] = -*vel[a];
  reflect_tensor(r.s, m);
}
void reflect_row(AsIn& r, int m, const double*) {
  reflect_tensor(r.R, m);
}
void reflect_row(AccIn& r, int m, const double*) {
  double* acc[3] = {&r.ax, &r.ay, &r.az};
  double* acco[3] = {&r.aox, &r.aoy, &r.aoz};
  for (int a = 0; a < 3; ++a)
    if (m >> a & 1) *acc[a] = -*acc[a], *acco[a] = -*acco[a];
}

template <class Row> void mirror_rows(Row* q, const double* p2, const Images& im) {
#pragma omp parallel for schedule(static)
  for (std::uint64_t g = 0; g < im.k; ++g) {
    Row r = q[im.src[g]];
    reflect_row(r, im.mask[g], p2);
    q[im.n0 + g] = r;
  }
}
} // namespace

// Particles must start on the model's side, at least a quarter spacing off each plane (a
// particle on a plane would sit on its own image).
void Solver::check_symmetry_side() const {
  const int sm = scene_.run.symmetry_mask();
  if (!sm) return;
  const Ptrs& P = *p_;
  const double* c[3] = {P.x, P.y, P.z};
  for (int a = 0; a < 3; ++a) {
    if (!(sm >> a & 1)) continue;
    const double p0 = scene_.run.symmetry_point[a];
    for (std::uint64_t i = 0; i < P.n; ++i)
      if (!(c[a][i] - p0 >= 0.25 * P.sp[i])) {
        std::ostringstream o;
        o << "particle " << P.id[i] << " of body '" << ps_.meta.body_names[P.body[i]]
          << "' lies at " << char('x' + a) << " = " << c[a][i] << " m, not on the model's side "
          << "of the symmetry plane " << char('x' + a) << " = " << p0
          << " m (run.symmetry, run.symmetry_point): the particles must lie at " << char('x' + a)
          << " >= " << p0
          << " + a quarter spacing (a lattice offset by half a spacing from the plane)";
        throw InputError(o.str());
      }
  }
}

// A particle that has drifted through a plane is put back as its own image (the mirrored
// motion of its image on the other side, which by symmetry is what crossed into the model).
void Solver::reflect_crossed() {
  const int sm = scene_.run.symmetry_mask();
  if (!sm) return;
  Ptrs& P = *p_;
  struct Field {
    double* f;
    Mirror kind;
    int axis;
  };
  std::vector<Field> f; // what is reflected with the particle (solver_columns(), kOnCrossing)
  for (const SolverColumn& c : solver_columns())
    if ((c.travel & kOnCrossing) && c.type == ColumnType::f64 && needed(c.need, scene_))
      if (void* base = bound_column(P, c))
        f.push_back({static_cast<double*>(base), c.mirror, c.axis});
  const double* c[3] = {P.x, P.y, P.z};
  for (int a = 0; a < 3; ++a) {
    if (!(sm >> a & 1)) continue;
    const double p0 = scene_.run.symmetry_point[a], p2 = 2.0 * p0;
    const int m = 1 << a;
    for (std::uint64_t i = 0; i < P.n; ++i)
      if (c[a][i] < p0)
        for (const Field& x : f)
          x.f[i] = reflect_value(x.f[i], x.kind, x.axis, m, p2);
  }
}

void Solver::make_mirrors(double cutoff) {
  mirror_src_.clear();
  mirror_mask_.clear();
  mirror_from_ = ps_.size();
  const int sm = scene_.run.symmetry_mask();
  if (!sm) return;
  {
    const Ptrs& P = *p_;
    const double* c[3] = {P.xr, P.yr, P.zr};
    const double c2 = cutoff * cutoff;
    const auto& p0 = scene_.run.symmetry_point;
    // every row so far: the owned ones and the ghosts
    for (std::uint64_t i = 0; i < P.nt; ++i) {
      if (!skip_.empty() && skip_[i]) continue; // dormant: in no list
      for (int m = 1; m < 8; ++m) {
        if (m & ~sm) continue;
        double d2 = 0;
        for (int a = 0; a < 3; ++a)
          if (m >> a & 1) {
            const double d = c[a][i] - p0[a];
            d2 += d * d;
          }
        if (d2 < c2) {
          mirror_src_.push_back(std::uint32_t(i));
          mirror_mask_.push_back(std::uint8_t(m));
        }
      }
    }
  }
  const std::uint64_t n0 = ps_.size(), k = mirror_src_.size();
  if (k == 0) return;
  const std::uint64_t next = ps_.next_id();
  ps_.resize(n0 + k);
  ps_.set_next_id(next);
  bind();
  const Ptrs& P = *p_;
  mirror_columns(P, scene_, kAtBuild, Images{n0, k, mirror_src_.data(), mirror_mask_.data()});
  if (!skip_.empty()) skip_.resize(P.nt, 0);
}

void Solver::refresh_mirrors(int round) {
  const std::uint64_t k = mirror_src_.size();
  if (k == 0) return;
  const Images im{mirror_from_, k, mirror_src_.data(), mirror_mask_.data()};
  mirror_columns(*p_, scene_, 1u << round, im);
  double p2[3];
  for (int a = 0; a < 3; ++a)
    p2[a] = 2.0 * scene_.run.symmetry_point[a];
  if (round == 2) { // the packed rows of the pair loops (Solver::prepare), reflected
    mirror_rows(pk_.data(), p2, im);
    if (p_->qs) mirror_rows(pks_.data(), p2, im);
  } else if (round == 3) { // the packed accelerations, new and previous
    mirror_rows(pka_.data(), p2, im);
  }
}

} // namespace sph

namespace sph {

// Coulomb friction on the symmetry planes named in run.wall_friction, which makes them rigid
// walls: the mirror images keep the material out and carry the normal reaction; the friction
// is the tangential traction the mirrors cannot give. A particle whose centre lies within its
// own spacing d = (m / rho)^(1/3) of the wall is in contact over the area d^2, pressed on it by
// the normal traction sigma_n = p - S_aa of its predicted state (compression; none in
// tension). Its acceleration along the wall gets a_f opposing w = v_t + dt a_t, the tangential
// velocity the step's two half kicks would give it without friction, of magnitude
// min(tau d^2 / m, |w| / dt), tau = min(mu sigma_n, Y / sqrt(3)) (Coulomb, capped by the
// layer's shear strength; none without strength, for a failed or a melted particle): sliding under
// the Coulomb limit, or sticking (w brought to zero, never reversed) when the limit would stop it.
// a_f is kept (columns afx, afy, afz): the energy update gives a particle half of -vbar.a as its
// share of a pair's work, and adds the other half of -vbar.a_f, so the whole friction work becomes
// the particle's internal energy (kinetic + internal energy stays conserved: the wall is rigid and
// takes no heat). Runs after the pair loop, before the compatible energy pass (which must see the
// final accelerations).
void Solver::wall_friction(double dt) {
  if (!(dt > 0.0)) return;
  Ptrs& P = *p_;
  const bool str = scene_.physics.strength;
  const bool fail = scene_.physics.failure;
  const double* c[3] = {P.x, P.y, P.z};
  const double* vv[3] = {P.vx, P.vy, P.vz};
  double* aa[3] = {P.ax, P.ay, P.az};
  double* af[3] = {P.afx, P.afy, P.afz};
  for (int a = 0; a < 3; ++a)
    std::fill(af[a], af[a] + P.n, 0.0);
  if (!str) return; // a fluid carries no shear: no traction along the wall
  for (int a = 0; a < 3; ++a) {
    const double mu = scene_.run.wall_friction[a];
    if (!(mu > 0.0)) continue;
    const double p0 = scene_.run.symmetry_point[a];
    const int t1 = (a + 1) % 3, t2 = (a + 2) % 3;
#pragma omp parallel for schedule(static)
    for (std::uint64_t i = 0; i < P.n; ++i) {
      if (!P.active[i]) continue;
      const double vol = P.m[i] / P.q[i].rho; // at the predicted density
      const double d = std::cbrt(vol);
      if (!(c[a][i] - p0 < d)) continue;
      const double sn = P.p[i] - P.Sp[a][i];
      if (!(sn > 0.0) || (fail && P.failed[i])) continue;
      // Coulomb, but no more than the contact layer's shear strength k = Y / sqrt(3): where
      // mu sigma_n exceeds it the metal shears rather than slides (Coulomb-Tresca), and a
      // melted layer (Y = 0) slides freely.
      const MaterialParams& mp = mats_[P.mat[i]];
      const double k = yield_stress(mp.strength, P.eps_p[i], P.edot[i], P.T[i]) / std::sqrt(3.0);
      const double tau = std::min(mu * sn, k);
      if (!(tau > 0.0)) continue;
      const double w1 = vv[t1][i] + dt * aa[t1][i], w2 = vv[t2][i] + dt * aa[t2][i];
      const double wn = std::hypot(w1, w2);
      if (!(wn > 0.0)) continue;
      const double f = std::min(tau * d * d / P.m[i], wn / dt);
      aa[t1][i] -= f * w1 / wn, af[t1][i] -= f * w1 / wn;
      aa[t2][i] -= f * w2 / wn, af[t2][i] -= f * w2 / wn;
      if (P.qa) P.qa[i].ax = P.ax[i], P.qa[i].ay = P.ay[i], P.qa[i].az = P.az[i];
    }
  }
}

} // namespace sph

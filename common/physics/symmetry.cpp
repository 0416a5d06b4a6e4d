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
// that mix a reflected and an unreflected axis negated; scalars copied. The pair loops then see
// the complete neighbourhood, so the plane carries no shear and no normal motion in the mean: a
// frictionless rigid wall or the mid-plane of a symmetric impact. docs/solver.md.
#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/physics/solver.hpp"
#include "common/physics/solver_ptrs.hpp"
#include "common/physics/strength.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace sph {

namespace {
// Tensor components in the order xx, yy, zz, xy, xz, yz: the axes each one mixes.
constexpr int kTa[6] = {0, 1, 2, 0, 0, 1}, kTb[6] = {0, 1, 2, 1, 2, 2};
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
  double* c[3] = {P.x, P.y, P.z};
  double* v[3] = {P.vx, P.vy, P.vz};
  for (int a = 0; a < 3; ++a) {
    if (!(sm >> a & 1)) continue;
    const double p0 = scene_.run.symmetry_point[a];
    for (std::uint64_t i = 0; i < P.n; ++i)
      if (c[a][i] < p0) {
        c[a][i] = 2.0 * p0 - c[a][i];
        v[a][i] = -v[a][i];
        if (P.S[0]) // the deviatoric stress is reflected with the particle
          for (int t = 3; t < 6; ++t)
            if ((kTa[t] == a) != (kTb[t] == a)) P.S[t][i] = -P.S[t][i];
      }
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
  Ptrs& P = *p_;
  std::uint64_t* id = ps_.u64(col::id);
  const auto& p0 = scene_.run.symmetry_point;
  for (std::uint64_t g = 0; g < k; ++g) {
    const std::uint64_t r = n0 + g, s = mirror_src_[g];
    const int m = mirror_mask_[g];
    id[r] = id[s] | std::uint64_t(m) << 61; // unique, and fixed by the source: a stable order
    P.body[r] = P.body[s];
    P.mat[r] = P.mat[s];
    P.m[r] = P.m[s];
    P.sp[r] = P.sp[s];
    P.rl[r] = P.rl[s];
    double* c[6] = {P.x, P.y, P.z, P.xr, P.yr, P.zr};
    for (int q = 0; q < 6; ++q) {
      const int a = q % 3;
      c[q][r] = m >> a & 1 ? 2.0 * p0[a] - c[q][s] : c[q][s];
    }
  }
  if (!skip_.empty()) skip_.resize(P.nt, 0);
}

void Solver::refresh_mirrors(int round) {
  const std::uint64_t k = mirror_src_.size();
  if (k == 0) return;
  Ptrs& P = *p_;
  const std::uint64_t n0 = mirror_from_;
  const std::uint32_t* src = mirror_src_.data();
  const std::uint8_t* mask = mirror_mask_.data();
  auto copy = [&](double* f) {
    if (!f) return;
#pragma omp parallel for schedule(static)
    for (std::uint64_t g = 0; g < k; ++g)
      f[n0 + g] = f[src[g]];
  };
  // A vector field: component a negated (pos = false) or mirrored about the plane (pos = true).
  auto vec = [&](double* f, int a, bool pos) {
    if (!f) return;
    const double p2 = 2.0 * scene_.run.symmetry_point[a];
#pragma omp parallel for schedule(static)
    for (std::uint64_t g = 0; g < k; ++g) {
      const double v = f[src[g]];
      f[n0 + g] = mask[g] >> a & 1 ? (pos ? p2 - v : -v) : v;
    }
  };
  if (round == 1) {
    double* pos[3] = {P.x, P.y, P.z};
    double* vel[3] = {P.vx, P.vy, P.vz};
    for (int a = 0; a < 3; ++a) {
      vec(pos[a], a, true);
      vec(vel[a], a, false);
    }
    for (std::uint64_t g = 0; g < k; ++g)
      P.disturbed[n0 + g] = P.disturbed[src[g]];
  } else if (round == 2) { // the packed rows (Solver::prepare), reflected
    // A symmetric tensor (xx, yy, zz, xy, xz, yz) reflected along the mask's axes: the diagonal
    // is unchanged, a shear component changes sign when one of its two axes is reflected.
    auto reflect_tensor = [](double* t, int m) {
      for (int c = 3; c < 6; ++c)
        if (((m >> kTa[c]) ^ (m >> kTb[c])) & 1) t[c] = -t[c];
    };
    copy(P.p);
    double p2[3];
    for (int a = 0; a < 3; ++a)
      p2[a] = 2.0 * scene_.run.symmetry_point[a];
    PairIn* q = pk_.data();
    AsIn* qs = P.qs ? pks_.data() : nullptr;
#pragma omp parallel for schedule(static)
    for (std::uint64_t g = 0; g < k; ++g) {
      const int m = mask[g];
      PairIn r = q[src[g]];
      double* pos[3] = {&r.x, &r.y, &r.z};
      double* vel[3] = {&r.vx, &r.vy, &r.vz};
      for (int a = 0; a < 3; ++a)
        if (m >> a & 1) *pos[a] = p2[a] - *pos[a], *vel[a] = -*vel[a];
      reflect_tensor(r.s, m);
      q[n0 + g] = r;
      if (qs) {
        AsIn u = qs[src[g]];
        reflect_tensor(u.R, m);
        qs[n0 + g] = u;
      }
    }
  } else {
    AccIn* qa = pka_.data();
#pragma omp parallel for schedule(static)
    for (std::uint64_t g = 0; g < k; ++g) {
      const int m = mask[g];
      AccIn r = qa[src[g]];
      double* acc[3] = {&r.ax, &r.ay, &r.az};
      double* acco[3] = {&r.aox, &r.aoy, &r.aoz};
      for (int a = 0; a < 3; ++a)
        if (m >> a & 1) *acc[a] = -*acc[a], *acco[a] = -*acco[a];
      qa[n0 + g] = r;
    }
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

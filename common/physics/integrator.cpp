// Time integration of the SPH solver (docs/solver.md, "Time integration"; dt from the CFL and
// acceleration limits of physics.md):
//   kick 1:  v += dt/2 a, e += dt/2 de1, rho += dt/2 drho, S += dt/2 dS; predicted
//            state X* = X_n + dt Xdot_n for the force evaluation; drift x += dt v.
//   forces at the predicted state -> a, drho, dS, and the energy sums B, C, D;
//   kick 2:  the same half kicks with the new rates, then plasticity and failure.
// Compatible energy: with g_ij = T_ij grad W_ij (T the momentum bracket), each half kick
// changes e_i by dt/4 (-vbar_i.a_i + sum_j m_j vbar_j.g_ij), vbar the mean velocity of the
// kick, so that sum_i m_i (v^2/2 + e) is conserved to round-off. The sum over vbar_j is split
// into B = sum m_j v*_j.g_ij (force pass), C = sum m_j a_j.g_ij and D = sum m_j a_old_j.g_ij
// (a second pass once all a_j are known).
#include "common/physics/solver.hpp"
#include "common/physics/solver_internal.hpp"
#include "common/physics/solver_ptrs.hpp"

#include "common/core/error.hpp"
#include "common/physics/artificial_stress.hpp"
#include "common/physics/kernel.hpp"
#include "common/physics/pair/artificial_stress.hpp"
#include "common/physics/pair_loops.hpp"
#include "common/physics/porous.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <omp.h>
#include <sstream>

namespace sph {

namespace {

// The return map of a kick (physics.md "Plasticity"): particle i's deviatoric stress, already
// advanced by its trial rate over the half step h, back to the flow surface at the kicked state's
// temperature and melt temperature, with its plastic strain, strain rate and Johnson-Cook damage;
// the temperature column set to the kicked state's.
inline void return_stress(const Solver::Ptrs& P, const MaterialParams& mp, std::uint64_t i,
                          double h, bool fail) {
  SymTensor3 S{P.S[0][i], P.S[1][i], P.S[2][i], P.S[3][i], P.S[4][i], P.S[5][i]};
  // A distended particle (P-alpha): the matrix's temperature and melt temperature at the matrix
  // density alpha rho, its strength divided by alpha (porous_strength).
  const double a = P.alpha ? P.alpha[i] : 1.0;
  const double rho_m = a != 1.0 ? a * P.rho[i] : P.rho[i];
  const double T = temperature(mp.thermal, rho_m, P.e[i]);
  if (fail && P.failed[i]) {
    S = SymTensor3{};
  } else {
    StrengthParams porous_q;
    const StrengthParams& q =
        a != 1.0 ? (porous_q = porous_strength(mp.strength, a), porous_q) : mp.strength;
    const double Tm = melt_temperature(mp.thermal, rho_m);
    const double G = shear_modulus(q, T, Tm);
    const double seq = von_mises(S);
    double rate;
    const double deps = return_map(S, q, P.eps_p[i], T, Tm, G, h, P.edot[i], &rate);
    P.edot[i] = rate;
    if (G <= 0.0) S = SymTensor3{};
    P.eps_p[i] += deps;
    if (fail && mp.failure.kind == FailureKind::johnson_cook && deps > 0.0) {
      P.dmg[i] += jc_damage_increment(mp.failure, deps, P.p[i], seq, P.edot[i], T, Tm);
      if (P.dmg[i] >= 1.0) {
        P.dmg[i] = 1.0;
        P.failed[i] = 1;
        S = SymTensor3{};
      }
    }
  }
  P.S[0][i] = S.xx, P.S[1][i] = S.yy, P.S[2][i] = S.zz;
  P.S[3][i] = S.xy, P.S[4][i] = S.xz, P.S[5][i] = S.yz;
  P.T[i] = T;
}

// The switches and constants of one prediction (Solver::prepare).
struct Prediction {
  bool str, fail, vh, as, kick;
  double eps_a, hlo, hhi, h2;
  const double* rho_floor;    ///< per material
  const PorousParams* porous; ///< per body (P.alpha set: some body is homogenised)
};

// The predicted state of particle i at the force evaluation: the half-kicked state (step)
// advanced by the other half kick with the same rates, when it has any (`moving`).
struct Predicted {
  double vx, vy, vz, e, rho, h;
  double S[6];
};
inline Predicted predict(const Solver::Ptrs& P, const Prediction& c, std::uint64_t i, bool moving) {
  Predicted s{P.vx[i], P.vy[i], P.vz[i], P.e[i], P.rho[i], P.h[i], {0, 0, 0, 0, 0, 0}};
  if (c.str)
    for (int k = 0; k < 6; ++k)
      s.S[k] = P.S[k][i];
  if (moving) {
    s.vx += c.h2 * P.ax[i];
    s.vy += c.h2 * P.ay[i];
    s.vz += c.h2 * P.az[i];
    s.e += c.h2 * P.erate[i];
    s.rho = std::max(s.rho + c.h2 * P.drho[i], c.rho_floor[P.mat[i]]);
    if (c.vh) s.h = advance_h(P, i, s.h, c.h2, c.hlo, c.hhi);
    if (c.str)
      for (int k = 0; k < 6; ++k)
        s.S[k] += c.h2 * P.dS[k][i];
  }
  return s;
}

// Tuler-Butcher damage of particle i over the step (2 h2) at its predicted stress, the returned
// deviatoric stress with strength; failed at D >= 1, from this evaluation on: no tension (p =
// max(p, 0)), no deviatoric stress, the longitudinal sound speed without shear.
inline void tuler_butcher_damage(const Solver::Ptrs& P, const Prediction& c,
                                 const MaterialParams& mp, std::uint64_t i, Predicted& s,
                                 double c2) {
  SymTensor3 S;
  if (c.str) S = {s.S[0], s.S[1], s.S[2], s.S[3], s.S[4], s.S[5]};
  P.dmg[i] += tb_damage_increment(mp.failure, tb_tensile_stress(P.p[i], S), 2.0 * c.h2);
  if (!(P.dmg[i] >= 1.0)) return;
  P.dmg[i] = 1.0;
  P.failed[i] = 1;
  P.p[i] = failed_pressure(P.p[i]);
  if (c.str) {
    P.cl[i] = std::sqrt(c2);
    P.rf[i] = 0.0;
    for (int k = 0; k < 6; ++k)
      s.S[k] = 0.0;
  }
}

// The equation of state, temperature, failure and (with strength) the longitudinal sound speed
// at the predicted state of an active particle, into its columns; the predicted trial stress
// through the return map as the kicks' (over the half step it was advanced by), without
// committing its plastic strain: the forces see the returned stress, and the scale is kept
// (column rf) for the force loop's Jaumann rate; then Tuler-Butcher damage over the step, when the
// material has it. Anything but ok leaves the columns as they were.
inline EosStatus evaluate_state(const Solver::Ptrs& P, const Prediction& c,
                                const MaterialParams& mp, std::uint64_t i, bool moving,
                                Predicted& s) {
  double p, c2;
  EosStatus st;
  double a = 1.0; // distension (P-alpha), 1 for a body that is not homogenised
  const PorousParams* pq =
      P.alpha && c.porous[P.body[i]].alpha0 != 1.0 ? &c.porous[P.body[i]] : nullptr;
  if (pq) {
    // P = P_s(alpha rho, e)/alpha with alpha on the crush curve, never above its last value;
    // the sound speed that of the matrix at alpha rho (at frozen alpha, dP/drho|_s = c_s^2).
    auto matrix = [&mp](double r, double e, double& ps, double& c2s) {
      return eos_evaluate(mp.eos, r, e, ps, c2s);
    };
    st = porous_state(matrix, *pq, s.rho, s.e, P.alpha[i], a, p, c2);
  } else {
    st = eos_evaluate(mp.eos, s.rho, s.e, p, c2);
  }
  if (st != EosStatus::ok) return st;
  if (pq) P.alpha[i] = a; // compaction is committed at the prediction (irreversible)
  const double rho_m = a != 1.0 ? a * s.rho : s.rho;
  P.T[i] = temperature(mp.thermal, rho_m, s.e);
  if (c.fail) {
    if (tensile_failure(mp.failure, p)) P.failed[i] = 1, P.dmg[i] = 1.0; // damage shows it
    if (P.failed[i]) p = failed_pressure(p);
  }
  P.p[i] = p;
  P.cs[i] = std::sqrt(c2);
  if (c.str) {
    StrengthParams porous_q;
    const StrengthParams& q =
        a != 1.0 ? (porous_q = porous_strength(mp.strength, a), porous_q) : mp.strength;
    const double Tm = melt_temperature(mp.thermal, rho_m);
    const double G = (c.fail && P.failed[i]) ? 0.0 : shear_modulus(q, P.T[i], Tm);
    P.cl[i] = std::sqrt(longitudinal_c2(c2, G, s.rho));
    double f = 1.0;
    if (G <= 0.0) {
      f = 0.0;
    } else if (moving) {
      SymTensor3 St{s.S[0], s.S[1], s.S[2], s.S[3], s.S[4], s.S[5]};
      double rate;
      return_map(St, q, P.eps_p[i], P.T[i], Tm, G, c.h2, P.edot[i], &rate, &f);
    }
    P.rf[i] = f;
    if (f != 1.0)
      for (int k = 0; k < 6; ++k)
        s.S[k] *= f;
  }
  if (c.fail && mp.failure.kind == FailureKind::tuler_butcher && !P.failed[i])
    tuler_butcher_damage(P, c, mp, i, s, c2);
  return st;
}

// The pair loops' packed row of particle i (and its artificial stress row), with the bracket
// stress s = (S - p I)/rho^2 at the predicted state.
inline void pack_row(const Solver::Ptrs& P, bool str, std::uint64_t i, const Predicted& s,
                     double ir2, PairIn& r, AsIn* qs) {
  r.x = P.x[i], r.y = P.y[i], r.z = P.z[i], r.h = s.h;
  r.vx = s.vx, r.vy = s.vy, r.vz = s.vz, r.m = P.m[i];
  r.rho = s.rho, r.cs = P.cs[i];
  const double pr = P.p[i] * ir2;
  if (str) {
    r.s[0] = s.S[0] * ir2 - pr, r.s[1] = s.S[1] * ir2 - pr, r.s[2] = s.S[2] * ir2 - pr;
    r.s[3] = s.S[3] * ir2, r.s[4] = s.S[4] * ir2, r.s[5] = s.S[5] * ir2;
  } else {
    r.s[0] = r.s[1] = r.s[2] = -pr;
    r.s[3] = r.s[4] = r.s[5] = 0.0;
  }
  if (qs) {
    for (int c = 0; c < 6; ++c)
      qs[i].R[c] = P.R[c] ? P.R[c][i] : 0.0;
    qs[i].wdp = P.wdp ? P.wdp[i] : 0.0;
    qs[i].fv = P.fbal ? P.fbal[i] : 0.0;
  }
}

std::atomic<std::uint64_t> g_passes{0}; // unique over all solvers (the pair-term store's shares)

} // namespace

void Solver::step() {
  if (!initialised_) first_evaluation();
  compute_dt();
  const double dt = dt_;
  kick_drift(dt);
  for (int a = 0; a < 3; ++a)
    ref_d_[a] += dt * ref_v_[a];
  if (needs_rebuild(dt)) rebuild();
  force_pass(dt);
  post_kick2(dt);
  time_ += dt;
  ++step_;
}

void Solver::advance_to(double t_end, const std::function<bool(const Solver&)>& on_step) {
  while (time_ < t_end && step_ < scene_.run.max_steps) {
    step();
    if (on_step && !on_step(*this)) break;
  }
}

void Solver::first_evaluation() {
  // First force evaluation at the initial state (dt = 0): every particle is evaluated.
  rebuild();
  Ptrs& Q = *p_;
  std::fill(Q.ax, Q.ax + Q.n, 0.0), std::fill(Q.ay, Q.ay + Q.n, 0.0);
  std::fill(Q.az, Q.az + Q.n, 0.0);
  force_pass(0.0); // at the state itself: no prediction
  for (std::uint64_t i = 0; i < Q.n; ++i) {
    Q.Q[i] = Q.B[i];
    Q.erate[i] = 0.5 * (-(Q.vx[i] * Q.ax[i] + Q.vy[i] * Q.ay[i] + Q.vz[i] * Q.az[i]) + Q.B[i]);
    bool dist = Q.ax[i] != 0.0 || Q.ay[i] != 0.0 || Q.az[i] != 0.0 || Q.drho[i] != 0.0 ||
                Q.erate[i] != 0.0 || Q.p[i] != 0.0;
    if (scene_.physics.strength)
      for (int c = 0; c < 6; ++c)
        dist |= Q.dS[c][i] != 0.0 || Q.S[c][i] != 0.0;
    Q.disturbed[i] = dist;
  }
  if (scene_.run.quiet_skipping) initial_dormancy();
  initialised_ = true;
}

// Kick 1 and drift (the predicted state is formed after any rebuild, in prepare).
void Solver::kick_drift(double dt) {
  const Ptrs R = *p_;
  const double h2 = 0.5 * dt, q4 = 0.25 * dt;
  const bool str = scene_.physics.strength;
  const bool fail = scene_.physics.failure;
  const bool vh = scene_.physics.variable_h;
  const bool xs = scene_.physics.xsph.has_value();
#pragma omp parallel for schedule(static) firstprivate(R)
  for (std::uint64_t i = 0; i < R.n; ++i) {
    const double ax = R.ax[i], ay = R.ay[i], az = R.az[i];
    if (has_rates(R.disturbed[i], ax, ay, az)) {
      const double vbx = R.vx[i] + q4 * ax, vby = R.vy[i] + q4 * ay, vbz = R.vz[i] + q4 * az;
      double de1 = compatible_ ? 0.5 * (-(vbx * ax + vby * ay + vbz * az) + R.Q[i] + q4 * R.Cc[i])
                               : R.erate[i];
      if (compatible_ && R.afx) de1 -= 0.5 * (vbx * R.afx[i] + vby * R.afy[i] + vbz * R.afz[i]);
      R.erate[i] = de1; // the prediction's energy rate (prepare)
      R.vx[i] += h2 * ax;
      R.vy[i] += h2 * ay;
      R.vz[i] += h2 * az;
      R.e[i] += h2 * de1;
      R.rho[i] = std::max(R.rho[i] + h2 * R.drho[i], rho_floor_[R.mat[i]]);
      if (vh)
        R.h[i] =
            advance_h(R, i, R.h[i], h2, scene_.physics.h_min_factor, scene_.physics.h_max_factor);
      if (str) {
        for (int c = 0; c < 6; ++c)
          R.S[c][i] += h2 * R.dS[c][i];
        return_stress(R, mats_[R.mat[i]], i, h2, fail);
      }
    }
    double ux = R.vx[i], uy = R.vy[i], uz = R.vz[i];
    if (xs) ux += R.xsx[i], uy += R.xsy[i], uz += R.xsz[i];
    R.x[i] += dt * ux;
    R.y[i] += dt * uy;
    R.z[i] += dt * uz;
  }
}

void Solver::prepare(double dt) {
  // A private copy per thread (firstprivate): stores through the columns cannot change it, so
  // the column pointers stay in registers (the same in the other per-particle loops).
  const Ptrs P = *p_;
  const bool as = scene_.physics.artificial_stress.has_value();
  const Prediction c{scene_.physics.strength,
                     scene_.physics.failure,
                     scene_.physics.variable_h,
                     as,
                     dt > 0.0,
                     as ? scene_.physics.artificial_stress->epsilon : 0.0,
                     scene_.physics.h_min_factor,
                     scene_.physics.h_max_factor,
                     0.5 * dt,
                     rho_floor_.data(),
                     porous_.data()};
  std::int64_t bad = -1;
  int bad_status = 0;
  double bad_rho = 0, bad_e = 0;
  // A particle not evaluated this step has never been disturbed (the flag is sticky): its state
  // and so everything below is what the first call computed (p, cs and T are kept in columns, R
  // and W(dp) with artificial stress in scratch columns).
  const bool all = !prepared_;
  prepared_ = true;
  PairIn* q;
  AccIn* qa;
  AsIn* qs;
  packed_rows(q, qa, qs);
#pragma omp parallel for schedule(static) firstprivate(P)
  for (std::uint64_t i = 0; i < P.n; ++i) {
    const bool moving = c.kick && has_rates(P.disturbed[i], P.ax[i], P.ay[i], P.az[i]);
    Predicted s = predict(P, c, i, moving);
    const double ir2 = 1.0 / (s.rho * s.rho);
    if (all || P.active[i]) {
      if (P.active[i]) {
        const EosStatus st = evaluate_state(P, c, mats_[P.mat[i]], i, moving, s);
        if (st != EosStatus::ok) {
#pragma omp critical(sph_eos_bad)
          if (bad < 0 || std::int64_t(i) < bad)
            bad = std::int64_t(i), bad_status = int(st), bad_rho = s.rho, bad_e = s.e;
          continue;
        }
      }
      if (c.str && c.fail && P.failed[i])
        for (int k = 0; k < 6; ++k)
          s.S[k] = 0.0;
      if (as) {
        SymTensor3 S;
        if (c.str) S = {s.S[0], s.S[1], s.S[2], s.S[3], s.S[4], s.S[5]};
        SymTensor3 R = artificial_stress(total_stress(P.p[i], S), s.rho, c.eps_a);
        P.R[0][i] = R.xx, P.R[1][i] = R.yy, P.R[2][i] = R.zz;
        P.R[3][i] = R.xy, P.R[4][i] = R.xz, P.R[5][i] = R.yz;
        P.wdp[i] = W(P.sp[i], s.h);
      }
    }
    if (P.Sp[0]) // kept only for the wall friction (symmetry.cpp)
      for (int k = 0; k < 6; ++k)
        P.Sp[k][i] = s.S[k];
    pack_row(P, c.str, i, s, ir2, q[i], qs);
  }
  p_->q = q;
  p_->qa = qa;
  p_->qs = qs;
  if (bad >= 0) {
    std::ostringstream o;
    o << "equation of state out of its valid range (" << to_string(EosStatus(bad_status))
      << ") at predicted rho = " << bad_rho << " kg/m^3, e = " << bad_e << " J/kg";
    fail_particle(std::uint64_t(bad), o.str());
  }
}

// The packed rows of the pair loops (PairIn; AccIn with the compatible energy update, AsIn with
// artificial stress), nt + 1 rows each, with the dummy row that pads neighbour lists
// (compact_list) after the last: far from everything, at rest, massless, unstressed.
void Solver::packed_rows(PairIn*& q, AccIn*& qa, AsIn*& qs) {
  const std::uint64_t nt = p_->nt;
  if (pk_.size() < nt + 1) pk_.resize(nt + 1);
  q = pk_.data();
  q[nt] = PairIn{};
  q[nt].x = q[nt].y = q[nt].z = 1e30;
  q[nt].h = 1.0;
  q[nt].rho = 1.0;
  qa = nullptr;
  if (compatible_) {
    if (pka_.size() < nt + 1) pka_.resize(nt + 1);
    qa = pka_.data();
    qa[nt] = AccIn{}; // the dummy row (massless in PairIn)
  }
  qs = nullptr;
  // With artificial stress or the viscosity switch; the dummy row brings f = 0 (W = 0 far
  // away), R = 0 and fv = 0.
  if (scene_.physics.artificial_stress || scene_.physics.balsara) {
    if (pks_.size() < nt + 1) pks_.resize(nt + 1);
    qs = pks_.data();
    qs[nt] = AsIn{};
    qs[nt].wdp = 1.0;
  }
}

void Solver::force_pass(double dt) {
  // Which particles must be evaluated: disturbed ones and those with a disturbed neighbour
  // or a neighbour in other motion. The rest have exactly zero rates (see docs/solver.md).
  const bool skip = scene_.run.quiet_skipping && initialised_;
  refresh_ghosts(1);
  mark_active(skip);
  prepare(dt);
  refresh_ghosts(2);
  const PairConsts K = pair_consts(dt);
  const PairLoops loops = pair_loops(effect_bits(scene_, box_, any_pressure_only_), K.as_ni < 0);
  bind_support_masks();
  // The store of pair terms for the energy loop (only the vectorised instantiations use it; the
  // scalar ones, `pad` false in the loops, neither store nor read).
  const bool store = compatible_ && scene_.run.store_pair_terms;
  const std::vector<std::uint64_t> slabs = store ? force_slabs() : std::vector<std::uint64_t>{};
  last_slabs_ = slabs.empty() ? 0 : slabs.size() - 1;
  if (!slabs.empty())
    slab_passes(slabs, K, loops);
  else
    whole_pass(store, K, loops);
  check_finite_rates();
}

// The active flags (column active) of this pass, and their count over all ranks.
void Solver::mark_active(bool skip) {
  const Ptrs& P = *p_;
  std::uint64_t nact = 0;
#pragma omp parallel for schedule(static) reduction(+ : nact)
  for (std::uint64_t i = 0; i < P.n; ++i) {
    std::uint8_t a = 1;
    if (skip && !P.disturbed[i]) {
      a = 0;
      const std::uint32_t* L = grid_.list(i);
      const std::uint32_t nl = grid_.count(i);
      for (std::uint32_t k = 0; k < nl; ++k) {
        const std::uint32_t j = L[k];
        if (P.disturbed[j] || P.vx[j] != P.vx[i] || P.vy[j] != P.vy[i] || P.vz[j] != P.vz[i]) {
          a = 1;
          break;
        }
      }
    }
    P.active[i] = a;
    nact += a;
  }
  n_active_ = comm_.sum(nact);
}

// The constants the pair functions read in a pass of step dt (pair/geometry.hpp).
PairConsts Solver::pair_consts(double dt) const {
  PairConsts K{};
  const auto& av = scene_.physics.viscosity;
  K.alpha = scene_.physics.viscosity_on ? av.alpha : 0.0;
  K.beta = scene_.physics.viscosity_on ? av.beta : 0.0;
  K.eta2 = av.eta * av.eta;
  K.beta_s = scene_.run.signal_beta;
  K.as_n = scene_.physics.artificial_stress ? scene_.physics.artificial_stress->n : 0.0;
  K.xsph = scene_.physics.xsph.value_or(0.0);
  for (int a = 0; a < 3; ++a)
    K.L[a] = box_.on[a] ? box_.length(a) : 0.0;
  K.pressure_only = pressure_only_.data();
  K.bulk = bulk_.data();
  K.nb = int(ps_.meta.body_names.size());
  K.h2 = 0.5 * dt;
  K.as_ni = artificial_stress_exponent(K.as_n);
  return K;
}

// With the compatible energy update: room for the kernel-support bits of every list (one word
// per 64 entries; Ptrs::smask), made once per list build.
void Solver::bind_support_masks() {
  Ptrs& P = *p_;
  if (!compatible_) {
    P.smask = nullptr;
    return;
  }
  if (smask_gen_ != grid_.generation()) {
    smask_gen_ = grid_.generation();
    smask_off_.resize(P.n);
    std::uint64_t w = 0;
    for (std::uint64_t i = 0; i < P.n; ++i) {
      smask_off_[i] = std::uint32_t(w);
      w += (grid_.count(i) + 63) / 64;
    }
    if (w > std::numeric_limits<std::uint32_t>::max())
      throw RuntimeFailure("neighbour lists too long for the support masks");
    smask_.resize(w);
  }
  P.smask = smask_.data();
  P.smask_off = smask_off_.data();
}

// Slabs of whole cell layers along the slowest axis (one process, no ghost or mirror rows): a
// slab's energy sums need the new accelerations of its own and the two next slabs only, so
// they follow the force loop slab by slab, and the store of pair terms holds two slabs at a
// time instead of the whole pass (streamed past the caches all the same: written like cached
// data, the stores' line fills made (a) slower, performance.md). The slabs' first rows and the
// end; empty: the whole pass at once.
std::vector<std::uint64_t> Solver::force_slabs() const {
  const Ptrs& P = *p_;
  std::vector<std::uint64_t> slabs;
  if (P.nt == P.n && !comm_.distributed() && !scene_.run.any_wall_friction()) {
    const std::vector<std::uint64_t>& L = grid_.layer_starts();
    const std::uint64_t want = std::max<std::uint64_t>(slab_min_, P.n / kSlabsMax);
    if (L.size() >= 2 && L.back() == P.n) {
      slabs.push_back(0);
      for (std::size_t k = 1; k < L.size(); ++k)
        if (L[k] - slabs.back() >= want || k + 1 == L.size()) slabs.push_back(L[k]);
      // the last slab merged with the one before when short
      if (slabs.size() > 2 && slabs[slabs.size() - 1] - slabs[slabs.size() - 2] < want / 2)
        slabs.erase(slabs.end() - 2);
    }
    if (slabs.size() < 3) slabs.clear(); // one slab: the whole pass
  }
  return slabs;
}

// The force loop slab by slab, each slab's energy loop once the next slab's forces are known,
// the pair terms in the two halves of the store in turn.
void Solver::slab_passes(const std::vector<std::uint64_t>& slabs, const PairConsts& K,
                         const PairLoops& loops) {
  Ptrs& P = *p_;
  if (toff_.size() < P.n) toff_.resize(P.n);
  const std::uint64_t half = tst_.size() / 2;
  std::uint64_t used[2] = {0, 0}, need = 0;
  Ptrs E = P;
  for (std::size_t k = 0; k + 1 < slabs.size(); ++k) {
    P.lo = slabs[k], P.hi = slabs[k + 1];
    P.tst = tst_.data() + (k % 2) * half;
    P.tcap = half;
    P.toff = toff_.data();
    used[k % 2] = 0;
    P.tnext = &used[k % 2];
    P.tpass = ++g_passes;
    pair_evals_ += loops.force(P, K, grid_, mats_);
    need = std::max(need, used[k % 2]);
    if (k >= 1) {
      E = P;
      E.lo = slabs[k - 1], E.hi = slabs[k];
      E.tst = tst_.data() + ((k - 1) % 2) * half;
      loops.energy(E, K, grid_);
    }
  }
  E = P;
  E.lo = slabs[slabs.size() - 2], E.hi = slabs.back();
  loops.energy(E, K, grid_);
  grow_store(need, 2); // room for the largest slab of the next pass in each half
}

// The force loop over every owned particle, the wall friction, then the energy loop.
void Solver::whole_pass(bool store, const PairConsts& K, const PairLoops& loops) {
  Ptrs& P = *p_;
  P.lo = 0, P.hi = P.n;
  if (store) {
    if (toff_.size() < P.n) toff_.resize(P.n);
    P.tst = tst_.data();
    P.tcap = tst_.size();
    P.toff = toff_.data();
    tnext_ = 0;
    P.tnext = &tnext_;
    P.tpass = ++g_passes;
  } else {
    P.tst = nullptr;
    P.toff = nullptr;
  }
  pair_evals_ += loops.force(P, K, grid_, mats_);
  if (initialised_ && scene_.run.any_wall_friction()) wall_friction(dt_);
  if (compatible_) {
    refresh_ghosts(3);
    loops.energy(P, K, grid_);
  }
  if (store) grow_store(tnext_, 1); // room for all of the next pass
}

void Solver::grow_store(std::uint64_t need, std::uint64_t parts) {
  // parts equal parts of `need` blocks each and 1/8 more, within the memory budget
  if (need * parts > tst_.size() && tst_.size() < tstore_budget_) {
    const std::uint64_t want = std::min(need + need / 8, tstore_budget_ / parts);
    ColumnVec<PairT>().swap(tst_);
    tst_.resize(parts * want);
  }
}

void Solver::limit_pair_store(std::uint64_t bytes) {
  tstore_budget_ = std::min<std::uint64_t>(bytes / sizeof(PairT), kNoStore - 1);
  if (tst_.size() > tstore_budget_) {
    ColumnVec<PairT>().swap(tst_);
    tst_.resize(tstore_budget_);
  }
}

std::uint64_t Solver::pair_store_bytes() const {
  return tst_.size() * sizeof(PairT);
}

void Solver::check_finite_rates() {
  const Ptrs& P = *p_;
  std::int64_t bad = -1;
  const char* field = "";
#pragma omp parallel for schedule(static)
  for (std::uint64_t i = 0; i < P.n; ++i) {
    if (!P.active[i]) continue;
    const char* f = nullptr;
    if (!std::isfinite(P.ax[i]) || !std::isfinite(P.ay[i]) || !std::isfinite(P.az[i]))
      f = "acceleration";
    else if (!std::isfinite(P.drho[i]))
      f = "density rate";
    else if (!std::isfinite(P.B[i]) || !std::isfinite(P.Cc[i]) || !std::isfinite(P.Dd[i]))
      f = "energy rate";
    else if (P.dS[0])
      for (int c = 0; c < 6; ++c)
        if (!std::isfinite(P.dS[c][i])) f = "stress rate";
    if (f) {
#pragma omp critical(sph_nonfinite)
      if (bad < 0 || std::int64_t(i) < bad) bad = std::int64_t(i), field = f;
    }
  }
  if (bad >= 0) fail_particle(std::uint64_t(bad), std::string("non-finite ") + field);
}

[[noreturn]] void Solver::fail_particle(std::uint64_t i, const std::string& what) {
  const Ptrs& P = *p_;
  std::ostringstream o;
  o.precision(6);
  o << what << " at step " << step_ << ", t = " << time_ << " s: particle id " << P.id[i]
    << " of body '" << ps_.meta.body_names[P.body[i]] << "' (material '"
    << ps_.meta.material_names[P.mat[i]] << "'), x = (" << P.x[i] << ", " << P.y[i] << ", "
    << P.z[i] << ") m, v = (" << P.vx[i] << ", " << P.vy[i] << ", " << P.vz[i]
    << ") m/s, rho = " << P.rho[i] << " kg/m^3, e = " << P.e[i] << " J/kg, p = " << P.p[i] << " Pa";
  throw RuntimeFailure(o.str());
}

void Solver::compute_dt() {
  const Ptrs& P = *p_;
  const double cfl = scene_.run.cfl;
  const bool str = scene_.physics.strength;
  // Ties go to the smallest id, so the limiter does not depend on the particles' layout.
  struct Best {
    double dt;
    std::int64_t i;
    int why;
    std::uint64_t id;
  };
  constexpr std::uint64_t kNoId = ~std::uint64_t(0);
  Best best{std::numeric_limits<double>::infinity(), -1, 0, kNoId};
  // The time-bin estimate (Solver::binned_particle_steps), against the last step's dt (the
  // reference changes by a few per cent a step; the bins are powers of two): the particles
  // evaluated by the last force pass, each weighted 2^-k for its bin k = floor(log2(dt_i/dt)).
  const double idt = dt_ > 0.0 ? 1.0 / dt_ : 0.0;
  double ev = 0, bw = 0;
#pragma omp parallel reduction(+ : ev, bw)
  {
    Best mine{std::numeric_limits<double>::infinity(), -1, 0, kNoId};
#pragma omp for schedule(static) nowait
    for (std::uint64_t i = 0; i < P.n; ++i) {
      const double c = str ? P.cl[i] : P.cs[i];
      // The pairwise signal velocity (Monaghan 1997) max_j c_i + c_j - beta_s min(0, w_ij),
      // Galilean-invariant: the force loop's max_j (c_j - beta_s min(0, w_ij)) takes the bulk
      // sound speed of the packed rows, and with strength the neighbour's shear part
      // (c_l - c) is taken as the particle's own, so that a uniform solid at rest has 2 c_l.
      // A particle with no neighbour within its kernel support (a free fragment of the debris
      // cloud) exchanges nothing, so its sound speed does not limit the step: its motion does
      // (it must not move deep into a kernel in one step), floored at a tenth of its sound
      // speed so that a lone particle at rest still bounds the step.
      double sig;
      if (P.lone[i]) {
        const double v = std::sqrt(P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
        sig = std::max(v, 0.1 * c);
      } else {
        sig = c + P.vsig[i] + (str ? c - P.cs[i] : 0.0);
      }
      double d = cfl * P.h[i] / sig;
      int why = 0;
      const double a = std::sqrt(P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i] + P.az[i] * P.az[i]);
      if (a > 0) {
        const double da = 0.25 * std::sqrt(P.h[i] / a);
        if (da < d) d = da, why = 1;
      }
      // The relative density change of a step stays below C (an expanding or collapsing
      // neighbourhood: drho/rho = -div v, Galilean-invariant), so the explicit continuity update
      // cannot drive rho through zero in one step.
      const double dr = std::abs(P.drho[i]) / P.rho[i];
      if (dr > 0.0) {
        const double dd = cfl / dr;
        if (dd < d) d = dd, why = 2;
      }
      if (idt > 0.0 && P.active[i]) {
        int k;
        std::frexp(std::min(d * idt, 1e9), &k); // d/dt in [2^(k-1), 2^k): bin k - 1
        ev += 1.0;
        bw += std::ldexp(1.0, -std::clamp(k - 1, 0, 30));
      }
      if (d < mine.dt || (d == mine.dt && P.id[i] < mine.id))
        mine = {d, std::int64_t(i), why, P.id[i]};
    }
#pragma omp critical(sph_dt)
    if (mine.dt < best.dt || (mine.dt == best.dt && mine.id < best.id)) best = mine;
  }
  dt_ = best.dt;
  int why = best.why;
  std::uint64_t lim_id = best.id;
  if (comm_.distributed()) {
    dt_ = comm_.min(best.dt);
    double c[2] = {best.dt == dt_ ? double(best.id) : 1e300, 0.0};
    comm_.allreduce(c, 1, Comm::Op::min);
    lim_id = c[0] < 1e300 ? std::uint64_t(c[0]) : kNoId;
    c[1] = best.i >= 0 && best.id == lim_id ? double(best.why) : 0.0;
    comm_.allreduce(c + 1, 1, Comm::Op::max);
    why = int(c[1]);
  }
  evals_ += ev, bin_evals_ += bw;
  static const char* const kWhy[3] = {"cfl", "acceleration", "density"};
  limiter_ = kWhy[why];
  if (lim_id != kNoId) limiter_ += " #" + std::to_string(lim_id);
  // run.dt_initial caps the first step (a gentle start for a violent initial state).
  if (step_ == 0 && scene_.run.dt_initial && *scene_.run.dt_initial < dt_) {
    dt_ = *scene_.run.dt_initial;
    limiter_ = "dt_initial";
  }
  if (!(dt_ >= scene_.run.dt_floor)) { // every rank stops; the one holding the particle names it
    std::ostringstream o;
    o << "time step " << dt_ << " s fell below run.dt_floor = " << scene_.run.dt_floor
      << " s (limited by " << kWhy[why] << ")";
    if (best.i >= 0 && (best.id == lim_id || !comm_.distributed()))
      fail_particle(std::uint64_t(best.i), o.str());
    throw RuntimeFailure(o.str() + " at particle id " + std::to_string(lim_id) +
                         " on another rank");
  }
}

void Solver::post_kick2(double dt) {
  const Ptrs P = *p_;
  const bool str = scene_.physics.strength;
  const bool fail = scene_.physics.failure;
  const bool vh = scene_.physics.variable_h;
  const double hlo = scene_.physics.h_min_factor, hhi = scene_.physics.h_max_factor;
  const double h2 = 0.5 * dt, q4 = 0.25 * dt;
#pragma omp parallel for schedule(static) firstprivate(P)
  for (std::uint64_t i = 0; i < P.n; ++i) {
    if (!P.active[i]) continue; // quiet: every rate is zero
    const double ax = P.ax[i], ay = P.ay[i], az = P.az[i];
    // v here is v_{n+1/2}; the kick's mean velocity is v + dt/4 a.
    const double vbx = P.vx[i] + q4 * ax, vby = P.vy[i] + q4 * ay, vbz = P.vz[i] + q4 * az;
    double Qn, de2;
    if (compatible_) {
      Qn = P.B[i] + h2 * P.Cc[i] - h2 * P.Dd[i];
      de2 = 0.5 * (-(vbx * ax + vby * ay + vbz * az) + Qn - q4 * P.Cc[i]);
      if (P.afx) de2 -= 0.5 * (vbx * P.afx[i] + vby * P.afy[i] + vbz * P.afz[i]);
    } else { // standard rate at the force evaluation's velocities
      Qn = 0.0;
      const PairIn& r = P.q[i]; // the predicted velocity is in the packed row
      de2 = 0.5 * (-(r.vx * ax + r.vy * ay + r.vz * az) + P.B[i]);
      if (P.afx) de2 -= 0.5 * (r.vx * P.afx[i] + r.vy * P.afy[i] + r.vz * P.afz[i]);
    }
    P.Q[i] = Qn;
    P.erate[i] = de2;
    P.vx[i] += h2 * ax;
    P.vy[i] += h2 * ay;
    P.vz[i] += h2 * az;
    P.e[i] += h2 * de2;
    P.rho[i] = std::max(P.rho[i] + h2 * P.drho[i], rho_floor_[P.mat[i]]);
    if (vh) {
      P.h[i] = advance_h(P, i, P.h[i], h2, hlo, hhi);
    }
    bool dist =
        ax != 0.0 || ay != 0.0 || az != 0.0 || P.drho[i] != 0.0 || de2 != 0.0 || P.p[i] != 0.0;
    if (str) {
      for (int c = 0; c < 6; ++c) {
        P.S[c][i] += h2 * P.dS[c][i];
        dist |= P.dS[c][i] != 0.0;
      }
      return_stress(P, mats_[P.mat[i]], i, h2, fail);
    }
    if (dist) P.disturbed[i] = 1;
  }
}

} // namespace sph

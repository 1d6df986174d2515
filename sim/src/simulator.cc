#include "tausynth/sim/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tausynth::sim {

// ---------------------------------------------------------------------------------------------
// Disturbance

Disturbance Disturbance::Zero(int p) {
  if (p < 1) throw std::invalid_argument("Disturbance::Zero: p must be >= 1");
  Disturbance d;
  d.kind_ = Kind::kZero;
  d.p_ = p;
  return d;
}

Disturbance Disturbance::FromFunction(int p, Function f) {
  if (p < 1) throw std::invalid_argument("Disturbance::FromFunction: p must be >= 1");
  if (!f) throw std::invalid_argument("Disturbance::FromFunction: f is empty");
  Disturbance d;
  d.kind_ = Kind::kFunction;
  d.p_ = p;
  d.f_ = std::move(f);
  return d;
}

Disturbance Disturbance::FromScalarFunction(std::function<double(double)> f) {
  if (!f) throw std::invalid_argument("Disturbance::FromScalarFunction: f is empty");
  return FromFunction(1, [f = std::move(f)](double t, double* w) { w[0] = f(t); });
}

Disturbance Disturbance::FromSamples(Eigen::MatrixXd samples, double spacing_s, bool periodic) {
  if (samples.rows() < 1 || samples.cols() < 1)
    throw std::invalid_argument("Disturbance::FromSamples: samples must be non-empty (p x S)");
  if (!samples.allFinite()) throw std::invalid_argument("Disturbance::FromSamples: samples must be finite");
  if (!(spacing_s > 0.0) || !std::isfinite(spacing_s))
    throw std::invalid_argument("Disturbance::FromSamples: spacing_s must be finite and > 0");
  Disturbance d;
  d.kind_ = Kind::kSamples;
  d.p_ = static_cast<int>(samples.rows());
  d.samples_ = std::move(samples);
  d.spacing_s_ = spacing_s;
  d.periodic_ = periodic;
  return d;
}

void Disturbance::Eval(double t, double* w) const {
  switch (kind_) {
    case Kind::kZero:
      for (int i = 0; i < p_; ++i) w[i] = 0.0;
      return;
    case Kind::kFunction:
      f_(t, w);
      return;
    case Kind::kSamples:
      break;
  }
  const long S = static_cast<long>(samples_.cols());
  const double pos = t / spacing_s_;
  const double r = std::round(pos);
  auto wrap = [&](long j) {
    if (periodic_) {
      j %= S;
      return j < 0 ? j + S : j;
    }
    return std::clamp(j, 0L, S - 1);
  };
  if (std::abs(pos - r) <= 1e-9 * std::max(1.0, std::abs(pos))) {
    const long j = wrap(static_cast<long>(r));
    for (int i = 0; i < p_; ++i) w[i] = samples_(i, j);
    return;
  }
  if (!periodic_ && S < 4) {  // too few points for a cubic: linear
    const long j0 = std::clamp(static_cast<long>(std::floor(pos)), 0L, std::max(0L, S - 2));
    const long j1 = std::min(j0 + 1, S - 1);
    const double u = std::clamp(pos - static_cast<double>(j0), 0.0, 1.0);
    for (int i = 0; i < p_; ++i) w[i] = (1 - u) * samples_(i, j0) + u * samples_(i, j1);
    return;
  }
  // 4-point Lagrange on j0..j0+3 with pos between j0+1 and j0+2 (shifted inwards at the ends of
  // a non-periodic record).
  long j0 = static_cast<long>(std::floor(pos)) - 1;
  if (!periodic_) j0 = std::clamp(j0, 0L, S - 4);
  const double u = pos - static_cast<double>(j0 + 1);
  const double L0 = -u * (u - 1) * (u - 2) / 6.0;
  const double L1 = (u + 1) * (u - 1) * (u - 2) / 2.0;
  const double L2 = -(u + 1) * u * (u - 2) / 2.0;
  const double L3 = (u + 1) * u * (u - 1) / 6.0;
  const long a = wrap(j0), b = wrap(j0 + 1), c = wrap(j0 + 2), d = wrap(j0 + 3);
  for (int i = 0; i < p_; ++i)
    w[i] = L0 * samples_(i, a) + L1 * samples_(i, b) + L2 * samples_(i, c) + L3 * samples_(i, d);
}

// ---------------------------------------------------------------------------------------------
// Options and enums

bool SimulatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return fail("dt_s must be finite and > 0");
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) return fail("duration_s must be finite and >= 0");
  if (output_stride < 1) return fail("output_stride must be >= 1");
  if (!(metrics_start_s >= 0.0) || !std::isfinite(metrics_start_s))
    return fail("metrics_start_s must be finite and >= 0");
  if (breakpoint_count < 0) return fail("breakpoint_count must be >= 0");
  if (max_delay_iterations < 1) return fail("max_delay_iterations must be >= 1");
  if (!(delay_iteration_tol > 0.0)) return fail("delay_iteration_tol must be > 0");
  if (!(divergence_bound > 0.0)) return fail("divergence_bound must be > 0");
  if (duration_s / dt_s > 4e12) return fail("duration_s / dt_s is too large");
  return true;
}

std::string ToString(SimulationTermination t) {
  switch (t) {
    case SimulationTermination::kNotRun: return "not_run";
    case SimulationTermination::kCompleted: return "completed";
    case SimulationTermination::kDiverged: return "diverged";
  }
  return "unknown";
}

SimulationTermination SimulationTerminationFromString(const std::string& s) {
  if (s == "not_run") return SimulationTermination::kNotRun;
  if (s == "completed") return SimulationTermination::kCompleted;
  if (s == "diverged") return SimulationTermination::kDiverged;
  throw std::invalid_argument("SimulationTermination: unknown name '" + s + "'");
}

std::string SimulationResult::BriefReport() const {
  std::ostringstream s;
  s << "simulation " << ToString(termination) << ": " << steps << " steps";
  if (substeps) s << " (+" << substeps << " breakpoint sub-steps)";
  if (delay_iterations) s << ", " << delay_iterations << " delay iterations";
  s << ", t_end = " << t_end_s << " s, " << wall_s << " s wall";
  if (!message.empty()) s << "; " << message;
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// The integrator

namespace {

// Everything the integrator needs, in dynamic form, validated.
struct Problem {
  const DelayedPlant* plant;
  const PlantOutputs* out;
  Eigen::MatrixXd K;
  double tau_s;
  const Disturbance* w;
  SimulatorOptions opt;
  long steps;  // N
};

template <int N, int M>
class Integrator {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using UVec = Eigen::Matrix<double, M, 1>;
  using AMat = Eigen::Matrix<double, N, N>;
  using B2Mat = Eigen::Matrix<double, N, M>;
  using KMat = Eigen::Matrix<double, M, N>;
  using CMat = Eigen::Matrix<double, Eigen::Dynamic, N, (N == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;
  using DMat = Eigen::Matrix<double, Eigen::Dynamic, M, (M == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;
  using RingMat = Eigen::Matrix<double, M, Eigen::Dynamic>;
  static constexpr int M2 = M == Eigen::Dynamic ? Eigen::Dynamic : 2 * M;
  using YVec = Eigen::Matrix<double, M2, 1>;  // (u(b), u̇(b)) of a tentative step
  using YMat = Eigen::Matrix<double, M2, M2>;

  explicit Integrator(const Problem& pr) : pr_(pr), opt_(pr.opt) {
    const DelayedPlant& g = *pr.plant;
    n_ = g.n();
    m_ = g.m();
    p_ = g.p();
    q_ = pr.out->q();
    dt_ = opt_.dt_s;
    h2_ = 0.5 * dt_;
    N_ = pr.steps;
    A_ = g.A;
    B2_ = g.B2;
    K_ = pr.K;
    B1_ = g.B1;
    C_ = pr.out->C;
    D_ = pr.out->D;
    E_ = pr.out->E;
    has_E_ = !E_.isZero(0.0);
    bound2_ = opt_.divergence_bound * opt_.divergence_bound;
    if (!std::isfinite(bound2_)) bound2_ = std::numeric_limits<double>::max();

    // The delay in steps; a delay within 1e-9 steps of a whole number is taken as whole, so that
    // breakpoints on grid nodes do not produce vanishing sub-steps.
    tau_ = pr.tau_s;
    // With K = 0 (open loop) the delay has no effect: no history, no breakpoints.
    no_delay_ = !(tau_ > 0.0) || K_.isZero(0.0);
    const double r = tau_ / dt_;
    const double rr = std::round(r);
    if (!no_delay_ && std::abs(r - rr) <= 1e-9 * std::max(1.0, r)) {
      d_int_ = static_cast<long>(rr);
      frac_ = 0.0;
      whole_steps_ = true;
    } else {
      d_int_ = static_cast<long>(std::floor(r));
      frac_ = r - static_cast<double>(d_int_);
      whole_steps_ = false;
    }
    if (!no_delay_ && d_int_ == 0) whole_steps_ = false;  // τ < dt is always the iterated path

    // Breakpoints jτ that do not fall on grid nodes (those need no sub-step).
    const double T = static_cast<double>(N_) * dt_;
    if (!no_delay_ && !whole_steps_) {
      for (int j = 1; j <= opt_.breakpoint_count; ++j) {
        const double b = j * tau_;
        if (b >= T) break;
        const double pos = b / dt_;
        if (std::abs(pos - std::round(pos)) <= 1e-9 * std::max(1.0, pos)) continue;
        bp_times_.push_back(b);
      }
    }
    const double bp_max = bp_times_.empty() ? 0.0 : bp_times_.back();
    if (no_delay_) {
      k_fast_ = 0;
    } else if (d_int_ == 0) {
      k_fast_ = N_;  // τ < dt: every step iterated
    } else {
      k_fast_ = std::max(d_int_ + 1, static_cast<long>(std::ceil(bp_max / dt_)) + d_int_ + 1);
      k_fast_ = std::min(k_fast_, N_);
    }

    // Ring of grid nodes: the generic path looks back at most d_int + 3 nodes.
    long cap = 8;
    while (cap < d_int_ + 8) cap <<= 1;
    mask_ = cap - 1;
    ringU_ = RingMat::Zero(m_, cap);
    ringDU_ = RingMat::Zero(m_, cap);

    // Hermite weights of the fast loop. t_k − τ = t_{j0} + θ0 dt with j0 = k − d_int − 1;
    // t_k + dt/2 − τ lies in interval j0 + jh_off at θh.
    const double th0 = 1.0 - frac_;
    double thh = th0 + 0.5;
    jh_off_ = 0;
    if (thh > 1.0) {
      thh -= 1.0;
      jh_off_ = 1;
    }
    HermiteWeights(th0, dt_, w_end_);
    HermiteWeights(thh, dt_, w_half_);

    // Disturbance. Sampled w is read in place (B1 w is formed per step: a copy B1 W of a long
    // record would be allocated and page-faulted afresh by every Monte Carlo run).
    sampled_ = pr.w->is_sampled();
    if (sampled_) {
      W_ = &pr.w->samples();
      if (p_ == 1) b1_ = B1_.col(0);
      S_ = static_cast<long>(W_->cols());
      periodic_ = pr.w->is_periodic();
      const double ratio = h2_ / pr.w->spacing_s();
      stride_ = std::lround(ratio);
    }
    wbuf_.resize(p_);

    x_ = Vec::Zero(n_);
    f_ = Vec::Zero(n_);
    xb_ = Vec::Zero(n_);
    fb_ = Vec::Zero(n_);
    k1_ = Vec::Zero(n_);
    k2_ = Vec::Zero(n_);
    k3_ = Vec::Zero(n_);
    k4_ = Vec::Zero(n_);
    tmp_ = Vec::Zero(n_);
    ch_ = Vec::Zero(n_);
    cb_ = Vec::Zero(n_);
    g_ = Vec::Zero(n_);
    ud_ = UVec::Zero(m_);
    udh_ = UVec::Zero(m_);
    udb_ = UVec::Zero(m_);
    ua_ = UVec::Zero(m_);
    dua_ = UVec::Zero(m_);
    ub_ = UVec::Zero(m_);
    dub_ = UVec::Zero(m_);
    prev_u_ = UVec::Zero(m_);
    prev_du_ = UVec::Zero(m_);
    y_.resize(q_);
    if (no_delay_) Acl_ = A_ + B2_ * K_;
  }

  void Run(SimulationResult* res) {
    const auto t0 = std::chrono::steady_clock::now();
    acc_.Reset(q_);
    const long stride = opt_.output_stride;
    const long nstore = N_ / stride + 1;
    if (opt_.store_outputs) {
      res->y.resize(q_, nstore);
      res->t_s.resize(nstore);
    }
    if (opt_.store_states) {
      res->x.resize(n_, nstore);
      if (!opt_.store_outputs) res->t_s.resize(nstore);
    }
    res_ = res;
    store_any_ = opt_.store_outputs || opt_.store_states;
    metrics_k0_ = static_cast<long>(std::ceil(opt_.metrics_start_s / dt_ - 1e-9));

    // t = 0: x = 0, u(−τ) = 0, ẋ(0+) = B1 w(0) (the right derivative; the history has ẋ = 0).
    ForcingAtHalf(0, g_);
    f_ = g_;
    ud_.setZero();
    if (no_delay_) f_.noalias() += B2_ * (K_ * x_);
    ringU_.col(0).setZero();
    ringDU_.col(0).noalias() = K_ * f_;
    last_grid_ = 0;
    Record(0, x_, ud_);

    long k = 0;
    bool ok = true;
    if (no_delay_) {
      ok = RunNoDelay(&k);
    } else {
      for (; k < k_fast_ && ok; ++k) ok = GenericStep(k);
      if (ok) ok = RunFast(&k);
    }
    res->steps = k;
    res->t_end_s = static_cast<double>(k) * dt_;
    if (ok) {
      res->termination = SimulationTermination::kCompleted;
    } else {
      res->termination = SimulationTermination::kDiverged;
      std::ostringstream s;
      s << "state not finite or beyond divergence_bound at t = " << res->t_end_s << " s";
      res->message = s.str();
      const long kept = k / stride + 1;
      if (opt_.store_outputs) {
        res->y.conservativeResize(q_, std::min(kept, nstore));
        res->t_s.conservativeResize(std::min(kept, nstore));
      }
      if (opt_.store_states) {
        res->x.conservativeResize(n_, std::min(kept, nstore));
        if (!opt_.store_outputs) res->t_s.conservativeResize(std::min(kept, nstore));
      }
    }
    res->metrics = acc_.Finish(dt_, pr_.out->names);
    res->wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }

 private:
  static void HermiteWeights(double th, double h, double w[4]) {
    const double t2 = th * th, t3 = t2 * th;
    w[0] = 2 * t3 - 3 * t2 + 1;     // p0
    w[1] = (t3 - 2 * t2 + th) * h;  // h m0
    w[2] = -2 * t3 + 3 * t2;        // p1
    w[3] = (t3 - t2) * h;           // h m1
  }

  static void Hermite(double ta, const UVec& ua, const UVec& dua, double tb, const UVec& ub,
                      const UVec& dub, double t, UVec& out) {
    double w[4];
    const double h = tb - ta;
    HermiteWeights((t - ta) / h, h, w);
    out = w[0] * ua + w[1] * dua + w[2] * ub + w[3] * dub;
  }

  // B1 w at sample j: a scaled column for one disturbance (the paper's road), else a product.
  void Forcing(long j, Vec& g) const {
    if (p_ == 1) {
      g = b1_ * (*W_)(0, j);
    } else {
      g.noalias() = B1_ * W_->col(j);
    }
  }

  // B1 w at half-step index hs (t = hs dt/2).
  void ForcingAtHalf(long hs, Vec& g) {
    if (sampled_) {
      long j = hs * stride_;
      if (periodic_) j %= S_;
      Forcing(j, g);
      return;
    }
    pr_.w->Eval(static_cast<double>(hs) * h2_, wbuf_.data());
    g.noalias() = B1_ * wbuf_;
  }

  // B1 w at the half step and the end of step k into ch_, cb_. With samples, *i0 is the column of
  // t_k on entry and of t_{k+1} on return (a running index: no division in the hot loop).
  void ForcingOfStep(long k, long* i0) {
    if (sampled_) {
      long i1 = *i0 + stride_;
      if (periodic_ && i1 >= S_) i1 -= S_;
      long i2 = i1 + stride_;
      if (periodic_ && i2 >= S_) i2 -= S_;
      Forcing(i1, ch_);
      Forcing(i2, cb_);
      *i0 = i2;
    } else {
      ForcingAtHalf(2 * k + 1, ch_);
      ForcingAtHalf(2 * k + 2, cb_);
    }
  }

  // B1 w at any t >= 0.
  void ForcingAt(double t, Vec& g) {
    const double pos = t / h2_;
    const double r = std::round(pos);
    if (std::abs(pos - r) <= 1e-9 * std::max(1.0, pos)) {
      ForcingAtHalf(static_cast<long>(r), g);
      return;
    }
    pr_.w->Eval(t, wbuf_.data());
    g.noalias() = B1_ * wbuf_;
  }

  void Record(long k, const Vec& x, const UVec& ud) {
    for (int i = 0; i < q_; ++i) y_[i] = C_.row(i).dot(x) + D_.row(i).dot(ud);
    if (has_E_) {
      if (sampled_) {
        long j = 2 * k * stride_;
        if (periodic_) j %= S_;
        for (int i = 0; i < q_; ++i) y_[i] += E_.row(i).dot(W_->col(j));
      } else {
        pr_.w->Eval(static_cast<double>(k) * dt_, wbuf_.data());
        for (int i = 0; i < q_; ++i) y_[i] += E_.row(i).dot(wbuf_);
      }
    }
    if (k >= metrics_k0_) acc_.Add(y_.data());
    if (!store_any_) return;
    if (k % opt_.output_stride == 0) {
      const long c = k / opt_.output_stride;
      if (opt_.store_outputs) {
        res_->y.col(c) = y_;
        res_->t_s(c) = static_cast<double>(k) * dt_;
      }
      if (opt_.store_states) {
        res_->x.col(c) = x;
        if (!opt_.store_outputs) res_->t_s(c) = static_cast<double>(k) * dt_;
      }
    }
  }

  bool Finite(const Vec& x) const { return x.squaredNorm() <= bound2_ && x.allFinite(); }

  // ---- generic path: breakpoints, τ < dt, start-up --------------------------------------------

  struct Tentative {
    double ta, tb;
    UVec ua, dua, ub, dub;
  };
  struct Node {
    double t;
    UVec u, du;
  };

  // u(θ) from the history (zero for θ <= 0), from the current step's tentative polynomial when
  // θ lies beyond the last known node.
  void Lookup(double th, const Tentative* tent, UVec& out) const {
    if (th <= 0.0) {
      out.setZero();
      return;
    }
    if (tent && th > tent->ta) {
      Hermite(tent->ta, tent->ua, tent->dua, tent->tb, tent->ub, tent->dub, th, out);
      return;
    }
    const double t_last = static_cast<double>(last_grid_) * dt_;
    // Known nodes bracketing θ: grid nodes, with any breakpoint nodes between them.
    double tl, tr;
    UVec const *ul, *dul, *ur = nullptr, *dur = nullptr;
    long j;
    if (th > t_last) {
      j = last_grid_;
    } else {
      j = std::clamp(static_cast<long>(std::floor(th / dt_)), 0L, std::max(0L, last_grid_ - 1));
    }
    tl = static_cast<double>(j) * dt_;
    gl_u_ = ringU_.col(j & mask_);
    gl_du_ = ringDU_.col(j & mask_);
    ul = &gl_u_;
    dul = &gl_du_;
    const double tj1 = tl + dt_;
    tr = tj1;
    for (const Node& b : bp_nodes_) {
      if (b.t <= tl || b.t >= tj1) continue;
      if (b.t < th) {
        tl = b.t;
        ul = &b.u;
        dul = &b.du;
      } else {
        tr = b.t;
        ur = &b.u;
        dur = &b.du;
        break;
      }
    }
    if (!ur) {
      if (j + 1 > last_grid_) {
        // θ at (or a rounding error beyond) the last known node.
        out = *ul + (th - tl) * *dul;
        return;
      }
      gr_u_ = ringU_.col((j + 1) & mask_);
      gr_du_ = ringDU_.col((j + 1) & mask_);
      ur = &gr_u_;
      dur = &gr_du_;
      tr = tj1;
    }
    Hermite(tl, *ul, *dul, tr, *ur, *dur, th, out);
  }

  // RK4 over [a, b]; x_, f_ hold the state and ẋ at a. Iterated when the delayed point of the
  // last stage lies inside [a, b].
  void SubStep(double a, double b) {
    const double h = b - a;
    ua_.noalias() = K_ * x_;
    dua_.noalias() = K_ * f_;
    const bool iterate = (b - tau_ > a);
    Tentative tent{a, b, ua_, dua_, ua_ + h * dua_, dua_};
    if (iterate && have_prev_) {
      // Start from the previous interval's Hermite polynomial extrapolated to b (O(h⁴) guess,
      // so that the fixed point is reached in two or three passes).
      const double hp = a - prev_t_;
      const double sx = (b - prev_t_) / hp;
      double w[4];
      HermiteWeights(sx, hp, w);
      tent.ub = w[0] * prev_u_ + w[1] * prev_du_ + w[2] * ua_ + w[3] * dua_;
      const double d00 = (6 * sx * sx - 6 * sx) / hp, d10 = 3 * sx * sx - 4 * sx + 1;
      const double d01 = -d00, d11 = 3 * sx * sx - 2 * sx;
      tent.dub = d00 * prev_u_ + d10 * prev_du_ + d01 * ua_ + d11 * dua_;
    }
    prev_t_ = a;
    prev_u_ = ua_;
    prev_du_ = dua_;
    have_prev_ = true;
    ForcingAt(a + 0.5 * h, g_);
    ch_ = g_;  // B1 w(a + h/2); the delayed part is added below
    ForcingAt(b, g_);
    const Vec gh = ch_, gb = g_;
    // One pass: the step from the tentative end values y = (u(b), u̇(b)) to F(y) = (K x(b), K ẋ(b)).
    auto pass = [&] {
      Lookup(a + 0.5 * h - tau_, iterate ? &tent : nullptr, udh_);
      Lookup(b - tau_, iterate ? &tent : nullptr, udb_);
      ch_ = gh;
      ch_.noalias() += B2_ * udh_;
      cb_ = gb;
      cb_.noalias() += B2_ * udb_;
      RkStages(h);
      ub_.noalias() = K_ * xb_;
      dub_.noalias() = K_ * fb_;
    };
    // Whether F(y) = y to the tolerance; y takes the value F(y) either way.
    auto settled = [&] {
      ++res_->delay_iterations;
      const double change = std::max((ub_ - tent.ub).cwiseAbs().maxCoeff(), h * (dub_ - tent.dub).cwiseAbs().maxCoeff());
      const double scale = std::max(ub_.cwiseAbs().maxCoeff(), h * dub_.cwiseAbs().maxCoeff());
      tent.ub = ub_;
      tent.dub = dub_;
      return change <= opt_.delay_iteration_tol * scale || !(scale < std::numeric_limits<double>::max());
    };
    // A whole step with the delayed point inside it: F is affine (RK4 and the Hermite
    // interpolation are linear in y) with the same linear part J every whole step, measured
    // once. After the first pass one solve of (I − J) gives the fixed point; the next pass
    // confirms it, and the plain iteration goes on only if that fails.
    const bool whole = iterate && std::abs(h - dt_) <= 1e-9 * dt_;
    const YVec y0 = whole ? Stack(tent.ub, tent.dub) : YVec();
    for (int it = 0; it < opt_.max_delay_iterations; ++it) {
      pass();
      if (!iterate || settled()) break;
      if (whole && it == 0 && opt_.max_delay_iterations > 1) {  // a pass left to confirm
        const YVec f0 = Stack(tent.ub, tent.dub);  // F(y0): settled() moved y there
        if (!affine_ready_) MeasureAffinePart(y0, f0, &tent, pass);
        YVec y = y0 + affine_lu_.solve(f0 - y0);
        if (!y.allFinite()) y = f0;
        tent.ub = y.head(m_);
        tent.dub = y.tail(m_);
      }
    }
    x_ = xb_;
    f_ = fb_;
    ud_ = udb_;
  }

  YVec Stack(const UVec& u, const UVec& du) const {
    YVec y(2 * m_);
    y << u, du;
    return y;
  }

  // The linear part J of the whole-step map y ↦ F(y), column by column from 2m passes at
  // y0 + δ eᵢ (exact up to rounding: F is affine), and the LU factors of I − J.
  template <class Pass>
  void MeasureAffinePart(const YVec& y0, const YVec& f0, Tentative* tent, Pass& pass) {
    const int d = 2 * m_;
    YMat J(d, d);
    const double delta = std::max({y0.cwiseAbs().maxCoeff(), f0.cwiseAbs().maxCoeff(), 1e-300});
    for (int i = 0; i < d; ++i) {
      YVec y = y0;
      y(i) += delta;
      tent->ub = y.head(m_);
      tent->dub = y.tail(m_);
      pass();
      J.col(i) = (Stack(ub_, dub_) - f0) / delta;
    }
    affine_lu_.compute(YMat::Identity(d, d) - J);
    affine_ready_ = true;
  }

  // Classical RK4 from (x_, f_) over h, with the constant parts ch_ (half step) and cb_ (end):
  // ẋ = A x + c. Sets xb_ and fb_ = ẋ at the end.
  void RkStages(double h) {
    tmp_ = x_ + (0.5 * h) * f_;
    k2_.noalias() = A_ * tmp_;
    k2_ += ch_;
    tmp_ = x_ + (0.5 * h) * k2_;
    k3_.noalias() = A_ * tmp_;
    k3_ += ch_;
    tmp_ = x_ + h * k3_;
    k4_.noalias() = A_ * tmp_;
    k4_ += cb_;
    xb_ = x_ + (h / 6.0) * (f_ + 2.0 * (k2_ + k3_) + k4_);
    fb_.noalias() = A_ * xb_;
    fb_ += cb_;
  }

  bool GenericStep(long k) {
    const double a0 = static_cast<double>(k) * dt_;
    const double b0 = static_cast<double>(k + 1) * dt_;
    double a = a0;
    for (double bp : bp_times_) {
      if (bp <= a0 || bp >= b0) continue;
      SubStep(a, bp);
      ++res_->substeps;
      if (!Finite(x_)) return false;
      bp_nodes_.push_back(Node{bp, ub_, dub_});
      a = bp;
    }
    SubStep(a, b0);
    if (!Finite(x_)) return false;
    ringU_.col((k + 1) & mask_) = ub_;
    ringDU_.col((k + 1) & mask_) = dub_;
    last_grid_ = k + 1;
    Record(k + 1, x_, ud_);
    return true;
  }

  // ---- fast paths --------------------------------------------------------------------------

  // τ >= dt, no breakpoint in the step or in the history it reads.
  bool RunFast(long* kio) {
    long k = *kio;
    long i0 = 0;  // sample column of t_k
    if (sampled_) {
      i0 = 2 * k * stride_;
      if (periodic_) i0 %= S_;
    }
    const double* we = w_end_;
    const double* wh = w_half_;
    for (; k < N_; ++k) {
      const long j0 = k - d_int_ - 1;
      const long jh = j0 + jh_off_;
      const long a0 = jh & mask_, a1 = (jh + 1) & mask_;
      const long e0 = (j0 + 1) & mask_, e1 = (j0 + 2) & mask_;
      udh_ = wh[0] * ringU_.col(a0) + wh[1] * ringDU_.col(a0) + wh[2] * ringU_.col(a1) + wh[3] * ringDU_.col(a1);
      udb_ = we[0] * ringU_.col(e0) + we[1] * ringDU_.col(e0) + we[2] * ringU_.col(e1) + we[3] * ringDU_.col(e1);
      ForcingOfStep(k, &i0);
      ch_.noalias() += B2_ * udh_;
      cb_.noalias() += B2_ * udb_;
      RkStages(dt_);
      x_ = xb_;
      f_ = fb_;
      if (!(x_.squaredNorm() <= bound2_)) {  // false for NaN too
        *kio = k + 1;
        return false;
      }
      const long c = (k + 1) & mask_;
      ringU_.col(c).noalias() = K_ * x_;
      ringDU_.col(c).noalias() = K_ * f_;
      Record(k + 1, x_, udb_);
    }
    *kio = k;
    return true;
  }

  // τ = 0: ẋ = (A + B2 K) x + B1 w.
  bool RunNoDelay(long* kio) {
    long k = *kio;
    const AMat A_save = A_;
    A_ = Acl_;
    long i0 = 0;
    bool ok = true;
    for (; k < N_; ++k) {
      ForcingOfStep(k, &i0);
      RkStages(dt_);
      x_ = xb_;
      f_ = fb_;
      if (!(x_.squaredNorm() <= bound2_)) {
        ok = false;
        ++k;
        break;
      }
      ud_.noalias() = K_ * x_;
      Record(k + 1, x_, ud_);
    }
    A_ = A_save;
    *kio = k;
    return ok;
  }

  const Problem& pr_;
  SimulatorOptions opt_;
  int n_ = 0, m_ = 0, p_ = 0, q_ = 0;
  double dt_ = 0, h2_ = 0, tau_ = 0, frac_ = 0, bound2_ = 0;
  long N_ = 0, d_int_ = 0, k_fast_ = 0, mask_ = 0, jh_off_ = 0, last_grid_ = 0, metrics_k0_ = 0;
  bool no_delay_ = true, whole_steps_ = false, has_E_ = false, store_any_ = false;
  double w_end_[4] = {0, 0, 0, 0}, w_half_[4] = {0, 0, 0, 0};
  AMat A_, Acl_;
  B2Mat B2_;
  KMat K_;
  Eigen::MatrixXd B1_, E_;
  CMat C_;
  DMat D_;
  bool sampled_ = false, periodic_ = false;
  long S_ = 0, stride_ = 1;
  const Eigen::MatrixXd* W_ = nullptr;  // the sampled disturbance (p × S), not owned
  Vec b1_;                               // B1 when p = 1
  Eigen::VectorXd wbuf_, y_;
  RingMat ringU_, ringDU_;
  std::vector<double> bp_times_;
  std::vector<Node> bp_nodes_;
  Vec x_, f_, xb_, fb_, k1_, k2_, k3_, k4_, tmp_, ch_, cb_, g_;
  UVec ud_, udh_, udb_, ua_, dua_, ub_, dub_;
  mutable UVec gl_u_, gl_du_, gr_u_, gr_du_;
  UVec prev_u_, prev_du_;
  double prev_t_ = 0.0;
  bool have_prev_ = false;
  // τ < dt: the LU factors of I − J, J the linear part of a whole step's fixed-point map.
  Eigen::PartialPivLU<YMat> affine_lu_;
  bool affine_ready_ = false;
  MetricsAccumulator acc_;
  SimulationResult* res_ = nullptr;
};

template <int N, int M>
void RunWith(const Problem& pr, SimulationResult* res) {
  Integrator<N, M> integ(pr);
  integ.Run(res);
}

template <int M>
void DispatchN(const Problem& pr, SimulationResult* res) {
  switch (pr.plant->n()) {
    case 1: return RunWith<1, M>(pr, res);
    case 2: return RunWith<2, M>(pr, res);
    case 3: return RunWith<3, M>(pr, res);
    case 4: return RunWith<4, M>(pr, res);
    case 5: return RunWith<5, M>(pr, res);
    case 6: return RunWith<6, M>(pr, res);
    case 8: return RunWith<8, M>(pr, res);
    default: return RunWith<Eigen::Dynamic, M>(pr, res);
  }
}

}  // namespace

SimulationResult Simulate(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd& K,
                          double tau_s, const Disturbance& w, const SimulatorOptions& options) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument("Simulate: plant: " + why);
  if (!outputs.IsValid(plant, &why)) throw std::invalid_argument("Simulate: outputs: " + why);
  if (K.rows() != plant.m() || K.cols() != plant.n())
    throw std::invalid_argument("Simulate: K must be m x n (" + std::to_string(plant.m()) + "x" +
                                std::to_string(plant.n()) + ")");
  if (!K.allFinite()) throw std::invalid_argument("Simulate: K must be finite");
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s)) throw std::invalid_argument("Simulate: tau_s must be finite and >= 0");
  if (!options.IsValid(&why)) throw std::invalid_argument("Simulate: options: " + why);
  if (w.p() != plant.p())
    throw std::invalid_argument("Simulate: w has p = " + std::to_string(w.p()) + ", the plant has p = " +
                                std::to_string(plant.p()));
  const double r = options.duration_s / options.dt_s;
  const long steps = static_cast<long>(std::ceil(r - 1e-9));
  if (w.is_sampled()) {
    const double ratio = 0.5 * options.dt_s / w.spacing_s();
    const double rr = std::round(ratio);
    if (rr < 1.0 || std::abs(ratio - rr) > 1e-9 * ratio)
      throw std::invalid_argument("Simulate: w: dt/2 must be a whole multiple of the sample spacing");
    if (!w.is_periodic() && (w.samples().cols() - 1) < 2 * steps * static_cast<long>(rr))
      throw std::invalid_argument("Simulate: w: the samples do not cover [0, duration]");
  }
  Problem pr{&plant, &outputs, K, tau_s, &w, options, std::max(0L, steps)};
  SimulationResult res;
  if (plant.m() == 1)
    DispatchN<1>(pr, &res);
  else
    DispatchN<Eigen::Dynamic>(pr, &res);
  return res;
}

}  // namespace tausynth::sim

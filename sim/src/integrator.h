#pragma once
// The integrator behind Simulate (simulator.h, "Method"): the generic path steps through the
// start-up and the derivative breakpoints (and every step when τ < dt), then a tight loop with
// fixed-size Eigen types and no allocation takes over: the delayed input from the history's fixed
// Hermite weights (τ >= dt), or none at all (τ = 0, or open loop).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Dense>

#include "delay_grid.h"
#include "delay_history.h"
#include "exponential_step.h"
#include "fixed_point_step.h"
#include "rk4_kernel.h"
#include "step_forcing.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::sim::internal {

/// Everything the integrator needs, in dynamic form, validated by Simulate.
struct Problem {
  const DelayedPlant* plant;
  const PlantOutputs* out;
  Eigen::MatrixXd K;
  double tau_s;
  const Disturbance* w;
  SimulatorOptions opt;
  long steps;  // N
  bool exponential = false;  // no delay and beyond RK4's limit: the exact discretisation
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

  explicit Integrator(const Problem& pr)
      : pr_(pr),
        opt_(pr.opt),
        n_(pr.plant->n()),
        q_(pr.out->q()),
        dt_(opt_.dt_s),
        N_(pr.steps),
        B2_(pr.plant->B2),
        K_(pr.K),
        grid_(PlaceDelay(pr.tau_s, opt_.dt_s, pr.steps, opt_.breakpoint_count, K_.isZero(0.0))),
        forcing_(*pr.w, pr.plant->B1, opt_.dt_s),
        step_(K_, B2_, pr.tau_s, opt_.dt_s, opt_.max_delay_iterations, opt_.delay_iteration_tol) {
    const int m = pr.plant->m();
    C_ = pr.out->C;
    D_ = pr.out->D;
    E_ = pr.out->E;
    has_E_ = !E_.isZero(0.0);
    has_deadline_ = std::isfinite(opt_.wall_limit_s);
    if (has_deadline_)
      deadline_ = std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>(opt_.wall_limit_s));
    bound2_ = opt_.divergence_bound * opt_.divergence_bound;
    if (!std::isfinite(bound2_)) bound2_ = std::numeric_limits<double>::max();
    // The generic path looks back at most d + 3 grid nodes.
    history_.Reset(m, grid_.whole_steps, dt_);
    const AMat A = pr.plant->A;
    if (grid_.no_delay) {
      const AMat Acl = A + B2_ * K_;  // τ = 0: ẋ = (A + B2 K) x + B1 w
      rk_.Reset(Acl, n_);
    } else {
      rk_.Reset(A, n_);
    }
    g_ = Vec::Zero(n_);
    ud_ = UVec::Zero(m);
    udh_ = UVec::Zero(m);
    udb_ = UVec::Zero(m);
    y_.resize(q_);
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
    forcing_.AtHalf(0, g_);
    rk_.f = g_;
    ud_.setZero();
    if (grid_.no_delay) rk_.f.noalias() += B2_ * (K_ * rk_.x);
    history_.U(0).setZero();
    history_.DU(0).noalias() = K_ * rk_.f;
    history_.set_last_grid(0);
    Record(0, rk_.x, ud_);

    long k = 0;
    bool ok = true;
    if (grid_.no_delay) {
      ok = pr_.exponential ? RunExponential(&k) : RunNoDelay(&k);
    } else {
      for (; k < grid_.first_fast_step && ok; ++k) ok = GenericStep(k);
      if (ok) ok = RunFast(&k);
    }
    res->steps = k;
    res->t_end_s = static_cast<double>(k) * dt_;
    if (ok) {
      res->termination = SimulationTermination::kCompleted;
    } else {
      std::ostringstream s;
      if (timed_out_) {
        res->termination = SimulationTermination::kTimeLimit;
        s << "stopped by the wall-clock limit of " << opt_.wall_limit_s << " s at t = " << res->t_end_s << " s";
      } else {
        res->termination = SimulationTermination::kDiverged;
        s << "state not finite or beyond divergence_bound at t = " << res->t_end_s << " s";
      }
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
  // SimulatorOptions::wall_limit_s, looked at every 4096 steps.
  bool OutOfTime(long k) {
    if ((k & 4095) != 0 || !has_deadline_) return false;
    timed_out_ = std::chrono::steady_clock::now() > deadline_;
    return timed_out_;
  }

  // Outputs y_k = C x_k + D u(t_k − τ) + E w(t_k): metrics, and the stored columns.
  void Record(long k, const Vec& x, const UVec& ud) {
    for (int i = 0; i < q_; ++i) y_[i] = C_.row(i).dot(x) + D_.row(i).dot(ud);
    if (has_E_) {
      const Eigen::Map<const Eigen::VectorXd> w(forcing_.WAtNode(k), pr_.plant->p());
      for (int i = 0; i < q_; ++i) y_[i] += E_.row(i).dot(w);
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

  // Generic path: step k in sub-steps that end on the breakpoints inside it, each kept as a node.
  bool GenericStep(long k) {
    const double a0 = static_cast<double>(k) * dt_;
    const double b0 = static_cast<double>(k + 1) * dt_;
    double a = a0;
    for (double bp : grid_.breakpoints_s) {
      if (bp <= a0 || bp >= b0) continue;
      step_.Run(a, bp, history_, forcing_, rk_, &res_->delay_iterations);
      ++res_->substeps;
      if (!Finite(rk_.x)) return false;
      history_.AddBreakpointNode(bp, step_.ub(), step_.dub());
      a = bp;
    }
    step_.Run(a, b0, history_, forcing_, rk_, &res_->delay_iterations);
    ud_ = step_.ud();
    if (!Finite(rk_.x)) return false;
    history_.SetGridNode(k + 1, step_.ub(), step_.dub());
    Record(k + 1, rk_.x, ud_);
    return true;
  }

  // Fast path, τ >= dt: no breakpoint in the step or in the history it reads.
  bool RunFast(long* kio) {
    long k = *kio;
    long i0 = forcing_.ColumnOfStep(k);  // sample column of t_k
    const long d = grid_.whole_steps, jh_off = grid_.half_offset;
    const double* we = grid_.w_end;
    const double* wh = grid_.w_half;
    for (; k < N_; ++k) {
      if (OutOfTime(k)) {
        *kio = k;
        return false;
      }
      const long j0 = k - d - 1;
      history_.Interpolate(j0 + jh_off, wh, udh_);
      history_.Interpolate(j0 + 1, we, udb_);
      forcing_.OfStep(k, &i0, rk_.ch, rk_.cb);
      rk_.ch.noalias() += B2_ * udh_;
      rk_.cb.noalias() += B2_ * udb_;
      rk_.Stages(dt_);
      rk_.Advance();
      if (!(rk_.x.squaredNorm() <= bound2_)) {  // false for NaN too
        *kio = k + 1;
        return false;
      }
      history_.U(k + 1).noalias() = K_ * rk_.x;
      history_.DU(k + 1).noalias() = K_ * rk_.f;
      Record(k + 1, rk_.x, udb_);
    }
    *kio = k;
    return true;
  }

  // Fast path, τ = 0 (or open loop): ẋ = (A + B2 K) x + B1 w, rk_.A = A + B2 K.
  bool RunNoDelay(long* kio) {
    long k = *kio;
    long i0 = 0;
    for (; k < N_; ++k) {
      if (OutOfTime(k)) {
        *kio = k;
        return false;
      }
      forcing_.OfStep(k, &i0, rk_.ch, rk_.cb);
      rk_.Stages(dt_);
      rk_.Advance();
      if (!(rk_.x.squaredNorm() <= bound2_)) {
        *kio = k + 1;
        return false;
      }
      ud_.noalias() = K_ * rk_.x;
      Record(k + 1, rk_.x, ud_);
    }
    *kio = k;
    return true;
  }

  // τ = 0 (or open loop) beyond RK4's limit: the exact step of ẋ = (A + B2 K) x + B1 w
  // (exponential_step.h), B1 w at the start, half step and end of each step.
  bool RunExponential(long* kio) {
    long k = *kio;
    long i0 = 0;
    ExponentialStep<N> ex;
    ex.Reset(pr_.plant->A + pr_.plant->B2 * pr_.K, dt_);
    Vec ga = g_;  // B1 w(0)
    for (; k < N_; ++k) {
      if (OutOfTime(k)) {
        *kio = k;
        return false;
      }
      forcing_.OfStep(k, &i0, rk_.ch, rk_.cb);
      ex.Step(rk_.x, ga, rk_.ch, rk_.cb);
      ga = rk_.cb;
      if (!(rk_.x.squaredNorm() <= bound2_)) {
        *kio = k + 1;
        return false;
      }
      ud_.noalias() = K_ * rk_.x;
      Record(k + 1, rk_.x, ud_);
    }
    *kio = k;
    return true;
  }

  const Problem& pr_;
  SimulatorOptions opt_;
  int n_ = 0, q_ = 0;
  double dt_ = 0, bound2_ = 0;
  long N_ = 0, metrics_k0_ = 0;
  bool has_E_ = false, store_any_ = false;
  B2Mat B2_;
  KMat K_;
  CMat C_;
  DMat D_;
  Eigen::MatrixXd E_;
  DelayGrid grid_;
  Rk4Kernel<N> rk_;
  DelayHistory<M> history_;
  StepForcing<N> forcing_;
  FixedPointStep<N, M> step_;
  Vec g_;
  UVec ud_, udh_, udb_;
  Eigen::VectorXd y_;
  MetricsAccumulator acc_;
  SimulationResult* res_ = nullptr;
  bool has_deadline_ = false, timed_out_ = false;
  std::chrono::steady_clock::time_point deadline_;
};

}  // namespace tausynth::sim::internal

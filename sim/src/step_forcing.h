#pragma once
// The disturbance term B1 w(t) at the times an RK4 step needs it (grid nodes, half steps, and
// any time for a sub-step), and w itself at grid nodes for the outputs' E w. Sampled w is read in
// place: B1 w is formed per step, because a copy B1 W of a long record would be allocated and
// page-faulted afresh by every Monte Carlo run.

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "tausynth/sim/simulator.h"

namespace tausynth::sim::internal {

template <int N>
class StepForcing {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;

  /// w and B1 (n x p) outlive this object; sampled w fits the step (Simulate checks it).
  StepForcing(const Disturbance& w, const Eigen::MatrixXd& B1, double dt_s)
      : w_(&w), B1_(B1), p_(w.p()), dt_(dt_s), h2_(0.5 * dt_s) {
    sampled_ = w.is_sampled();
    if (sampled_) {
      W_ = &w.samples();
      if (p_ == 1) b1_ = B1_.col(0);
      S_ = static_cast<long>(W_->cols());
      periodic_ = w.is_periodic();
      const double ratio = h2_ / w.spacing_s();
      stride_ = std::lround(ratio);
    }
    wbuf_.resize(p_);
  }

  /// B1 w at half-step index hs (t = hs dt/2).
  void AtHalf(long hs, Vec& g) {
    if (sampled_) {
      long j = hs * stride_;
      if (periodic_) j %= S_;
      AtSample(j, g);
      return;
    }
    w_->Eval(static_cast<double>(hs) * h2_, wbuf_.data());
    g.noalias() = B1_ * wbuf_;
  }

  /// The sample column of t_k (0 when w is a function).
  long ColumnOfStep(long k) const {
    if (!sampled_) return 0;
    long i0 = 2 * k * stride_;
    if (periodic_) i0 %= S_;
    return i0;
  }

  /// B1 w at the half step and the end of step k into ch, cb. With samples, *i0 is the column of
  /// t_k on entry and of t_{k+1} on return (a running index: no division in the hot loop).
  void OfStep(long k, long* i0, Vec& ch, Vec& cb) {
    if (sampled_) {
      long i1 = *i0 + stride_;
      if (periodic_ && i1 >= S_) i1 -= S_;
      long i2 = i1 + stride_;
      if (periodic_ && i2 >= S_) i2 -= S_;
      AtSample(i1, ch);
      AtSample(i2, cb);
      *i0 = i2;
    } else {
      AtHalf(2 * k + 1, ch);
      AtHalf(2 * k + 2, cb);
    }
  }

  /// B1 w at any t >= 0 (inlined: a sub-step calls it twice per step when τ < dt).
  EIGEN_ALWAYS_INLINE void At(double t, Vec& g) {
    const double pos = t / h2_;
    const double r = std::round(pos);
    if (std::abs(pos - r) <= 1e-9 * std::max(1.0, pos)) {
      AtHalf(static_cast<long>(r), g);
      return;
    }
    w_->Eval(t, wbuf_.data());
    g.noalias() = B1_ * wbuf_;
  }

  /// w(t_k) (p numbers), valid until the next call.
  const double* WAtNode(long k) {
    if (sampled_) {
      long j = 2 * k * stride_;
      if (periodic_) j %= S_;
      return W_->col(j).data();
    }
    w_->Eval(static_cast<double>(k) * dt_, wbuf_.data());
    return wbuf_.data();
  }

 private:
  // B1 w at sample j: a scaled column for one disturbance (the paper's road), else a product.
  void AtSample(long j, Vec& g) const {
    if (p_ == 1) {
      g = b1_ * (*W_)(0, j);
    } else {
      g.noalias() = B1_ * W_->col(j);
    }
  }

  const Disturbance* w_;
  Eigen::MatrixXd B1_;
  int p_ = 0;
  double dt_ = 0.0, h2_ = 0.0;  // the step and its half
  bool sampled_ = false, periodic_ = false;
  long S_ = 0, stride_ = 1;
  const Eigen::MatrixXd* W_ = nullptr;  // the sampled disturbance (p × S), not owned
  Vec b1_;                               // B1 when p = 1
  Eigen::VectorXd wbuf_;
};

}  // namespace tausynth::sim::internal

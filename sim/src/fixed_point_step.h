#pragma once
// One RK4 step over any [a, b] of the generic path (start-up, derivative breakpoints, τ < dt).
// When τ < b − a the delayed point u(s − τ) of the later stages lies inside the step itself, so
// the step depends on its own end values y = (u(b), u̇(b)) through the step's Hermite polynomial:
// it is iterated to the fixed point y = F(y). F is affine, with the same linear part every whole
// step; that part is measured once and each whole step's fixed point is solved directly.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "delay_history.h"
#include "rk4_kernel.h"
#include "step_forcing.h"

namespace tausynth::sim::internal {

template <int N, int M>
class FixedPointStep {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using UVec = Eigen::Matrix<double, M, 1>;
  using B2Mat = Eigen::Matrix<double, N, M>;
  using KMat = Eigen::Matrix<double, M, N>;
  static constexpr int M2 = M == Eigen::Dynamic ? Eigen::Dynamic : 2 * M;
  using YVec = Eigen::Matrix<double, M2, 1>;  // (u(b), u̇(b)) of a tentative step
  using YMat = Eigen::Matrix<double, M2, M2>;
  using Segment = typename DelayHistory<M>::Segment;

  /// The loop u = K x with input matrix B2, delay tau_s, grid step dt_s; at most max_passes
  /// passes per step, stopping at a relative change of tolerance.
  FixedPointStep(const KMat& K, const B2Mat& B2, double tau_s, double dt_s, int max_passes, double tolerance)
      : K_(K), B2_(B2), m_(static_cast<int>(K.rows())), tau_(tau_s), dt_(dt_s), max_passes_(max_passes),
        tol_(tolerance) {
    const int m = m_;
    ua_ = UVec::Zero(m);
    dua_ = UVec::Zero(m);
    ub_ = UVec::Zero(m);
    dub_ = UVec::Zero(m);
    udh_ = UVec::Zero(m);
    udb_ = UVec::Zero(m);
    prev_u_ = UVec::Zero(m);
    prev_du_ = UVec::Zero(m);
    gh_ = Vec::Zero(K.cols());
    gb_ = Vec::Zero(K.cols());
  }

  /// RK4 over [a, b]; rk.x, rk.f hold the state and ẋ at a on entry and at b on return. The
  /// delayed input comes from `history` (and from the step's own polynomial when the delayed
  /// point lies inside [a, b]). Adds the fixed-point passes taken to *passes.
  void Run(double a, double b, const DelayHistory<M>& history, StepForcing<N>& forcing, Rk4Kernel<N>& rk,
           long* passes) {
    history_ = &history;
    rk_ = &rk;
    a_ = a;
    b_ = b;
    h_ = b - a;
    const double h = h_;
    ua_.noalias() = K_ * rk.x;
    dua_.noalias() = K_ * rk.f;
    iterate_ = (b - tau_ > a);
    tent_ = Segment{a, b, ua_, dua_, ua_ + h * dua_, dua_};
    if (iterate_ && have_prev_) {
      // Start from the previous interval's Hermite polynomial extrapolated to b (O(h⁴) guess,
      // so that the fixed point is reached in two or three passes).
      const double hp = a - prev_t_;
      const double sx = (b - prev_t_) / hp;
      double w[4];
      HermiteWeights(sx, hp, w);
      tent_.ub = w[0] * prev_u_ + w[1] * prev_du_ + w[2] * ua_ + w[3] * dua_;
      const double d00 = (6 * sx * sx - 6 * sx) / hp, d10 = 3 * sx * sx - 4 * sx + 1;
      const double d01 = -d00, d11 = 3 * sx * sx - 2 * sx;
      tent_.dub = d00 * prev_u_ + d10 * prev_du_ + d01 * ua_ + d11 * dua_;
    }
    prev_t_ = a;
    prev_u_ = ua_;
    prev_du_ = dua_;
    have_prev_ = true;
    forcing.At(a + 0.5 * h, gh_);  // B1 w(a + h/2); the delayed part is added by each pass
    forcing.At(b, gb_);
    // A whole step with the delayed point inside it: F is affine (RK4 and the Hermite
    // interpolation are linear in y) with the same linear part J every whole step, measured
    // once. After the first pass one solve of (I − J) gives the fixed point; the next pass
    // confirms it, and the plain iteration goes on only if that fails.
    const bool whole = iterate_ && std::abs(h - dt_) <= 1e-9 * dt_;
    const YVec y0 = whole ? Stack(tent_.ub, tent_.dub) : YVec();
    for (int it = 0; it < max_passes_; ++it) {
      Pass();
      if (!iterate_ || Settled(passes)) break;
      if (whole && it == 0 && max_passes_ > 1) {  // a pass left to confirm
        const YVec f0 = Stack(tent_.ub, tent_.dub);  // F(y0): Settled() moved y there
        if (!affine_ready_) MeasureAffinePart(y0, f0);
        YVec y = y0 + affine_lu_.solve(f0 - y0);
        if (!y.allFinite()) y = f0;
        tent_.ub = y.head(m_);
        tent_.dub = y.tail(m_);
      }
    }
    rk.Advance();
  }

  const UVec& ub() const { return ub_; }    ///< K x(b) of the last Run
  const UVec& dub() const { return dub_; }  ///< K ẋ(b) of the last Run
  const UVec& ud() const { return udb_; }   ///< u(b − τ) of the last Run

 private:
  // One pass: the step from the tentative end values y = (u(b), u̇(b)) to F(y) = (K x(b), K ẋ(b)).
  // Always inlined into the iteration (the hot loop of τ < dt).
  EIGEN_ALWAYS_INLINE void Pass() {
    const Segment* tent = iterate_ ? &tent_ : nullptr;
    history_->Lookup(a_ + 0.5 * h_ - tau_, tent, udh_);
    history_->Lookup(b_ - tau_, tent, udb_);
    Rk4Kernel<N>& rk = *rk_;
    rk.ch = gh_;
    rk.ch.noalias() += B2_ * udh_;
    rk.cb = gb_;
    rk.cb.noalias() += B2_ * udb_;
    rk.Stages(h_);
    ub_.noalias() = K_ * rk.xb;
    dub_.noalias() = K_ * rk.fb;
  }

  // Whether F(y) = y to the tolerance (counted in *passes); y takes the value F(y) either way.
  bool Settled(long* passes) {
    ++*passes;
    const double h = h_;
    const double change = std::max((ub_ - tent_.ub).cwiseAbs().maxCoeff(), h * (dub_ - tent_.dub).cwiseAbs().maxCoeff());
    const double scale = std::max(ub_.cwiseAbs().maxCoeff(), h * dub_.cwiseAbs().maxCoeff());
    tent_.ub = ub_;
    tent_.dub = dub_;
    return change <= tol_ * scale || !(scale < std::numeric_limits<double>::max());
  }

  YVec Stack(const UVec& u, const UVec& du) const {
    YVec y(2 * m_);
    y << u, du;
    return y;
  }

  // The linear part J of the whole-step map y ↦ F(y), column by column from 2m passes at
  // y0 + δ eᵢ (exact up to rounding: F is affine), and the LU factors of I − J.
  void MeasureAffinePart(const YVec& y0, const YVec& f0) {
    const int d = 2 * m_;
    YMat J(d, d);
    const double delta = std::max({y0.cwiseAbs().maxCoeff(), f0.cwiseAbs().maxCoeff(), 1e-300});
    for (int i = 0; i < d; ++i) {
      YVec y = y0;
      y(i) += delta;
      tent_.ub = y.head(m_);
      tent_.dub = y.tail(m_);
      Pass();
      J.col(i) = (Stack(ub_, dub_) - f0) / delta;
    }
    affine_lu_.compute(YMat::Identity(d, d) - J);
    affine_ready_ = true;
  }

  KMat K_;
  B2Mat B2_;
  int m_ = 0;
  double tau_ = 0.0, dt_ = 0.0;
  int max_passes_ = 1;
  double tol_ = 0.0;
  // The step in progress: its interval, the history and kernel it works on, B1 w at its half
  // step and end, and the tentative polynomial (known start, tentative end y).
  double a_ = 0.0, b_ = 0.0, h_ = 0.0;
  bool iterate_ = false;
  const DelayHistory<M>* history_ = nullptr;
  Rk4Kernel<N>* rk_ = nullptr;
  Vec gh_, gb_;
  Segment tent_;
  UVec ua_, dua_, ub_, dub_, udh_, udb_;
  // The previous interval's start node: its polynomial extrapolated gives the first guess.
  UVec prev_u_, prev_du_;
  double prev_t_ = 0.0;
  bool have_prev_ = false;
  // The LU factors of I − J, J the linear part of a whole step's fixed-point map.
  Eigen::PartialPivLU<YMat> affine_lu_;
  bool affine_ready_ = false;
};

}  // namespace tausynth::sim::internal

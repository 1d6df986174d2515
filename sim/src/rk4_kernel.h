#pragma once
// One classical RK4 step of ẋ = A x + c(t), where c (B1 w plus the delayed input B2 u(t − τ)) is
// supplied at the half step and the end of the step: the stage arithmetic of every path of the
// simulator. The vectors it reads and writes are its members, so that the hot loops work on one
// object with fixed-size Eigen types and no allocation.

#include <Eigen/Dense>

namespace tausynth::sim::internal {

template <int N>
struct Rk4Kernel {
  using Vec = Eigen::Matrix<double, N, 1>;
  using AMat = Eigen::Matrix<double, N, N>;

  AMat A;     ///< the state matrix of the step (A, or A + B2 K without delay)
  Vec x, f;   ///< state and ẋ at the start of the step
  Vec ch, cb; ///< c at the half step and at the end
  Vec xb, fb; ///< state and ẋ = A xb + cb at the end (set by Stages)

  /// n states, all vectors zero.
  void Reset(const AMat& a, int n) {
    A = a;
    x = Vec::Zero(n);
    f = Vec::Zero(n);
    ch = Vec::Zero(n);
    cb = Vec::Zero(n);
    xb = Vec::Zero(n);
    fb = Vec::Zero(n);
    k2_ = Vec::Zero(n);
    k3_ = Vec::Zero(n);
    k4_ = Vec::Zero(n);
    tmp_ = Vec::Zero(n);
  }

  /// Classical RK4 from (x, f) over h with the constant parts ch (half step) and cb (end).
  /// Sets xb and fb.
  void Stages(double h) {
    tmp_ = x + (0.5 * h) * f;
    k2_.noalias() = A * tmp_;
    k2_ += ch;
    tmp_ = x + (0.5 * h) * k2_;
    k3_.noalias() = A * tmp_;
    k3_ += ch;
    tmp_ = x + h * k3_;
    k4_.noalias() = A * tmp_;
    k4_ += cb;
    xb = x + (h / 6.0) * (f + 2.0 * (k2_ + k3_) + k4_);
    fb.noalias() = A * xb;
    fb += cb;
  }

  /// The end of the step becomes the start of the next.
  void Advance() {
    x = xb;
    f = fb;
  }

 private:
  Vec k2_, k3_, k4_, tmp_;
};

}  // namespace tausynth::sim::internal

#pragma once
// The exact discretisation of the delay-free loop ẋ = M x + g(t), g = B1 w (simulator.h, "Stiff
// loops"): over a step h, with g interpolated by the quadratic through g(0), g(h/2), g(h),
//   x(h) = e^{Mh} x(0) + Γ0 g(0) + Γ½ g(h/2) + Γ1 g(h).
// With G_j = ∫_0^h e^{M(h−s)} s^j / j! ds (j = 0, 1, 2), the top row of the exponential of
// Van Loan's block matrix [[M, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]] h, and the
// quadratic g(s) = c0 + c1 s + c2 s²/2 through the three samples,
//   Γ0 = G0 − 3 G1/h + 4 G2/h²,  Γ½ = 4 G1/h − 8 G2/h²,  Γ1 = −G1/h + 4 G2/h².
// (M = 0 gives Simpson's weights h/6, 4h/6, h/6.) Exact for the linear part whatever dt |λ| is.

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace tausynth::sim::internal {

template <int N>
struct ExponentialStep {
  using Vec = Eigen::Matrix<double, N, 1>;
  using AMat = Eigen::Matrix<double, N, N>;

  AMat Phi, G0, Gh, G1;  ///< e^{Mh}, Γ0, Γ½, Γ1

  /// The matrices of M (n x n) over the step h > 0.
  void Reset(const Eigen::MatrixXd& M, double h) {
    const int n = static_cast<int>(M.rows());
    Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(4 * n, 4 * n);
    Z.topLeftCorner(n, n) = M * h;
    for (int b = 0; b < 3; ++b) Z.block(b * n, (b + 1) * n, n, n) = h * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd E = Z.exp();
    const Eigen::MatrixXd g0 = E.block(0, n, n, n), g1 = E.block(0, 2 * n, n, n), g2 = E.block(0, 3 * n, n, n);
    Phi = E.topLeftCorner(n, n);
    G0 = g0 - (3.0 / h) * g1 + (4.0 / (h * h)) * g2;
    Gh = (4.0 / h) * g1 - (8.0 / (h * h)) * g2;
    G1 = -(1.0 / h) * g1 + (4.0 / (h * h)) * g2;
    tmp_ = Vec::Zero(n);
  }

  /// x ← e^{Mh} x + Γ0 ga + Γ½ gh + Γ1 gb.
  void Step(Vec& x, const Vec& ga, const Vec& gh, const Vec& gb) {
    tmp_.noalias() = Phi * x;
    tmp_.noalias() += G0 * ga;
    tmp_.noalias() += Gh * gh;
    tmp_.noalias() += G1 * gb;
    x = tmp_;
  }

 private:
  Vec tmp_;
};

}  // namespace tausynth::sim::internal

#pragma once
// An independent reference for the delay-free state-feedback H∞ optimum (not through the NLP):
// bisection on γ of the Hamiltonian / Riccati test of the full-information problem.
//
// With R = D12ᵀD12 > 0 the cross term C1ᵀD12 is removed by u = −R⁻¹D12ᵀC1 x + v, which gives
// Ã = A − B2 R⁻¹ D12ᵀ C1 and C̃ᵀC̃ = C1ᵀ(I − D12 R⁻¹ D12ᵀ)C1. γ is achievable iff the Hamiltonian
// H = [Ã, B1B1ᵀ/γ² − B2R⁻¹B2ᵀ; −C̃ᵀC̃, −Ãᵀ] has no imaginary-axis eigenvalue and the stabilising
// solution X = U2 U1⁻¹ of its stable invariant subspace is symmetric positive semidefinite.
// D12ᵀD12 singular is regularised: D12 is extended by √ε I rows (ε = 1e-8 relative).

#include <cmath>
#include <complex>

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth::testing {

inline bool RiccatiGammaFeasible(const Plant& p, double gamma) {
  const int n = p.n(), m = p.m();
  Eigen::MatrixXd C1 = p.C1, D12 = p.D12;
  Eigen::MatrixXd R = D12.transpose() * D12;
  if (Eigen::FullPivLU<Eigen::MatrixXd>(R).rank() < m) {
    const double eps = 1e-8 * std::max(1.0, R.norm());
    Eigen::MatrixXd C1e(C1.rows() + m, n), D12e(C1.rows() + m, m);
    C1e << C1, Eigen::MatrixXd::Zero(m, n);
    D12e << D12, std::sqrt(eps) * Eigen::MatrixXd::Identity(m, m);
    C1 = C1e;
    D12 = D12e;
    R = D12.transpose() * D12;
  }
  const Eigen::MatrixXd Ri = R.inverse();
  const Eigen::MatrixXd At = p.A - p.B2 * Ri * D12.transpose() * C1;
  const Eigen::MatrixXd Ct2 =
      C1.transpose() * (Eigen::MatrixXd::Identity(C1.rows(), C1.rows()) - D12 * Ri * D12.transpose()) * C1;
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << At, p.B1 * p.B1.transpose() / (gamma * gamma) - p.B2 * Ri * p.B2.transpose(), -Ct2,
      -At.transpose();
  Eigen::ComplexEigenSolver<Eigen::MatrixXd> es(H);
  const double scale = std::max(1.0, H.norm());
  Eigen::MatrixXcd U(2 * n, n);
  int k = 0;
  for (int i = 0; i < 2 * n; ++i) {
    const auto l = es.eigenvalues()[i];
    if (std::abs(l.real()) < 1e-9 * scale) return false;  // on the imaginary axis
    if (l.real() < 0.0 && k < n) U.col(k++) = es.eigenvectors().col(i);
  }
  if (k != n) return false;
  const Eigen::MatrixXcd U1 = U.topRows(n), U2 = U.bottomRows(n);
  Eigen::FullPivLU<Eigen::MatrixXcd> lu(U1);
  if (!lu.isInvertible()) return false;
  const Eigen::MatrixXcd Xc = U2 * lu.inverse();
  const Eigen::MatrixXd X = Xc.real();
  if (Xc.imag().norm() > 1e-6 * std::max(1.0, X.norm())) return false;
  if ((X - X.transpose()).norm() > 1e-6 * std::max(1.0, X.norm())) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ex(0.5 * (X + X.transpose()));
  return ex.eigenvalues().minCoeff() > -1e-9 * std::max(1.0, X.norm());
}

/// The optimal γ by bisection to relative accuracy rel_tol (γ_hi found by doubling from 1).
inline double RiccatiOptimalGamma(const Plant& p, double rel_tol = 1e-6) {
  double hi = 1.0;
  int guard = 0;
  while (!RiccatiGammaFeasible(p, hi) && guard++ < 60) hi *= 2.0;
  double lo = hi / 2.0;
  guard = 0;
  while (RiccatiGammaFeasible(p, lo) && guard++ < 60) {
    hi = lo;
    lo /= 2.0;
  }
  while (hi - lo > rel_tol * hi) {
    const double mid = 0.5 * (lo + hi);
    (RiccatiGammaFeasible(p, mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace tausynth::synth::testing

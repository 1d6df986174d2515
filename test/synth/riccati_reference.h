#pragma once
// An independent reference for the delay-free state-feedback H∞ optimum (not through the NLP):
// bisection on γ of the Hamiltonian / Riccati test of the full-information problem.
//
// With R = D12ᵀD12 > 0 the cross term C1ᵀD12 is removed by u = −R⁻¹D12ᵀC1 x + v, which gives
// Ã = A − B2 R⁻¹ D12ᵀ C1 and C̃ᵀC̃ = C1ᵀ(I − D12 R⁻¹ D12ᵀ)C1. γ is achievable iff the Hamiltonian
// H = [Ã, B1B1ᵀ/γ² − B2R⁻¹B2ᵀ; −C̃ᵀC̃, −Ãᵀ] has no imaginary-axis eigenvalue and the stabilising
// solution X = U2 U1⁻¹ of its stable invariant subspace is positive semidefinite (two tests,
// below).
// D12ᵀD12 singular is regularised: D12 is extended by √ε I rows (ε = 1e-8 relative).

#include <cmath>
#include <complex>

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth::testing {

// The same plant in balanced state coordinates, x = T x̃ with T diagonal, powers of two (exact):
// row i of [A B1 B2] and column i of [A; C1] of equal norms (off-diagonal parts, Osborne). The
// optimal γ does not change; the Hamiltonian's eigenvectors are better conditioned.
inline Plant BalancedForRiccati(const Plant& p) {
  Plant b = p;
  const int n = p.n();
  for (int sweep = 0; sweep < 30; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      double r = b.B1.row(i).squaredNorm() + b.B2.row(i).squaredNorm(), c = b.C1.col(i).squaredNorm();
      for (int j = 0; j < n; ++j)
        if (j != i) r += b.A(i, j) * b.A(i, j), c += b.A(j, i) * b.A(j, i);
      if (!(r > 0.0 && c > 0.0)) continue;
      const double f = std::exp2(std::round(std::log2(std::sqrt(std::sqrt(r / c)))));
      if (f == 1.0) continue;
      // x_i = f x̃_i: row i of A, B divided by f, column i of A, C multiplied by f.
      b.A.row(i) /= f;
      b.A.col(i) *= f;
      b.B1.row(i) /= f;
      b.B2.row(i) /= f;
      b.C1.col(i) *= f;
      changed = true;
    }
    if (!changed) break;
  }
  return b;
}

// The stable invariant subspace [U1; U2] of the Hamiltonian at γ (false: an eigenvalue on the
// imaginary axis, or no n-dimensional stable subspace).
inline bool StableHamiltonianSubspace(const Plant& p, double gamma, Eigen::MatrixXcd* U) {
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
  U->resize(2 * n, n);
  int k = 0;
  for (int i = 0; i < 2 * n; ++i) {
    const auto l = es.eigenvalues()[i];
    if (std::abs(l.real()) < 1e-9 * scale) return false;  // on the imaginary axis
    if (l.real() < 0.0 && k < n) U->col(k++) = es.eigenvectors().col(i);
  }
  return k == n;
}

// X = U2 U1⁻¹ formed explicitly: real, symmetric and positive semidefinite.
inline bool StabilisingSolutionIsPsd(const Eigen::MatrixXcd& U) {
  const int n = static_cast<int>(U.cols());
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

// The same without U1⁻¹: X ⪰ 0 iff Q1ᴴ Q2 = Q1ᴴ X Q1 ⪰ 0 on an orthonormal basis [Q1; Q2] of the
// subspace (a congruence, Q1 invertible). Near the optimum of a weakly controllable plant X
// grows without bound along one direction (10¹⁰ and more), U1 becomes nearly singular and the
// sign of that eigenvalue of X is lost to rounding, so the explicit test flips between feasible
// and not from one γ to the next; Q1ᴴ Q2 stays of order one there. The subspace is Lagrangian,
// so Q1ᴴ Q2 is Hermitian up to the eigenvectors' error, which also sets the sign test's
// resolution.
inline bool StabilisingSolutionIsPsdOnOrthonormalBasis(const Eigen::MatrixXcd& U) {
  const int n = static_cast<int>(U.cols());
  const Eigen::MatrixXcd Q =
      Eigen::HouseholderQR<Eigen::MatrixXcd>(U).householderQ() * Eigen::MatrixXcd::Identity(2 * n, n);
  const Eigen::MatrixXcd Q1 = Q.topRows(n), Q2 = Q.bottomRows(n);
  Eigen::JacobiSVD<Eigen::MatrixXcd> sv(Q1);
  if (!(sv.singularValues().minCoeff() > 1e-13)) return false;  // no X (γ at the optimum)
  const Eigen::MatrixXcd M = Q1.adjoint() * Q2;
  const double herm = (M - M.adjoint()).norm();
  if (herm > 1e-6) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> ex(0.5 * (M + M.adjoint()));
  return ex.eigenvalues().minCoeff() > -10.0 * std::max(herm, 1e-12);
}

// Feasible when either construction shows a positive-semidefinite stabilising solution: the
// explicit X in the given coordinates, or the orthonormal-basis test in balanced ones. Each
// has its numerical false negatives (the first near the optimum of weakly controllable plants,
// the second on cheap-control regularisations), so the reference errs towards feasibility: an
// optimum it reports is never above the true one by more than their resolution, which keeps a
// "within 1 % of the optimum" check strict.
inline bool RiccatiGammaFeasible(const Plant& p, double gamma) {
  Eigen::MatrixXcd U;
  if (StableHamiltonianSubspace(p, gamma, &U) && StabilisingSolutionIsPsd(U)) return true;
  return StableHamiltonianSubspace(BalancedForRiccati(p), gamma, &U) && StabilisingSolutionIsPsdOnOrthonormalBasis(U);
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

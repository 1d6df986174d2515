#pragma once
// A linear mechanical plant assembled from its energies (Lagrange's equations), the second,
// independent way in which the vehicle example tests build the plants of data/examples/ (the
// files are written by scripts/make_vehicle_plants.py from Newton's equations, row by row).
//
// Generalised velocities v = q' with kinetic energy ½ vᵀ M v. The position states s (deflections)
// move as s' = J v + R w, w the road velocities. Springs and dampers act on elongations e = E s
// with potential ½ eᵀ diag(k) e and dissipation ½ e'ᵀ diag(c) e'. Actuator j pushes along
// elongation act[j] (virtual work f_j δe_act[j]); with lag_s > 0 its force f_j is a state,
// lag_s f' = −f + u, otherwise f = u. Lagrange: M v' = −(EJ)ᵀ(diag(k) E s + diag(c) E s') + Gᵀ f,
// G = rows act of EJ. State order x = [s; v; f].

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::test_support {

struct LagrangePlant {
  Eigen::MatrixXd mass;                 ///< M, nq x nq
  Eigen::MatrixXd J, R;                 ///< ns x nq, ns x p
  Eigen::MatrixXd E;                    ///< ne x ns
  Eigen::VectorXd stiffness, damping;   ///< ne
  std::vector<int> act;                 ///< elongation of each actuator
  double lag_s = 0.0;                   ///< actuator time constant, s (0: no lag)

  int ns() const { return static_cast<int>(J.rows()); }
  int nq() const { return static_cast<int>(J.cols()); }
  int m() const { return static_cast<int>(act.size()); }
  int nf() const { return lag_s > 0.0 ? m() : 0; }
  int n() const { return ns() + nq() + nf(); }

  /// Rows of (x, w) -> e' for each elongation: e' = E J v + E R w.
  Eigen::MatrixXd ElongationRateX() const {
    Eigen::MatrixXd r = Eigen::MatrixXd::Zero(E.rows(), n());
    r.middleCols(ns(), nq()) = E * J;
    return r;
  }

  /// x' = A x + B1 w + B2 u, assembled from the energies.
  void Assemble(Eigen::MatrixXd* A, Eigen::MatrixXd* B1, Eigen::MatrixXd* B2) const {
    const int s0 = 0, v0 = ns(), f0 = ns() + nq(), p = static_cast<int>(R.cols());
    const Eigen::MatrixXd EJ = E * J;
    const Eigen::MatrixXd Minv = mass.inverse();
    const Eigen::MatrixXd K = stiffness.asDiagonal(), C = damping.asDiagonal();
    Eigen::MatrixXd G(m(), nq());
    for (int j = 0; j < m(); ++j) G.row(j) = EJ.row(act[j]);
    A->setZero(n(), n());
    B1->setZero(n(), p);
    B2->setZero(n(), m());
    A->block(s0, v0, ns(), nq()) = J;
    B1->middleRows(s0, ns()) = R;
    A->block(v0, s0, nq(), ns()) = -Minv * EJ.transpose() * K * E;
    A->block(v0, v0, nq(), nq()) = -Minv * EJ.transpose() * C * EJ;
    B1->middleRows(v0, nq()) = -Minv * EJ.transpose() * C * E * R;
    if (lag_s > 0.0) {
      A->block(v0, f0, nq(), m()) = Minv * G.transpose();
      A->block(f0, f0, m(), m()) = -Eigen::MatrixXd::Identity(m(), m()) / lag_s;
      B2->middleRows(f0, m()) = Eigen::MatrixXd::Identity(m(), m()) / lag_s;
    } else {
      B2->middleRows(v0, nq()) = Minv * G.transpose();
    }
  }

  /// The energy matrix: ½ xᵀ P x = potential + kinetic energy + ½ mu_lag |f|².
  Eigen::MatrixXd Energy(double mu_lag = 0.0) const {
    Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n(), n());
    P.block(0, 0, ns(), ns()) = E.transpose() * stiffness.asDiagonal() * E;
    P.block(ns(), ns(), nq(), nq()) = mass;
    if (nf() > 0) P.bottomRightCorner(nf(), nf()) = mu_lag * Eigen::MatrixXd::Identity(nf(), nf());
    return P;
  }
};

/// The eigenvalues of the first-order form of M q'' + C q' + K q = 0.
inline Eigen::VectorXcd SecondOrderEigenvalues(const Eigen::MatrixXd& M, const Eigen::MatrixXd& C,
                                              const Eigen::MatrixXd& K) {
  const int k = static_cast<int>(M.rows());
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2 * k, 2 * k);
  F.topRightCorner(k, k).setIdentity();
  F.bottomLeftCorner(k, k) = -M.inverse() * K;
  F.bottomRightCorner(k, k) = -M.inverse() * C;
  return F.eigenvalues();
}

/// The largest distance from an eigenvalue of `a` to its partner in `b` (each of `b` used once,
/// matched greedily, nearest first), relative to max(1, |λ|); infinity if the sizes differ.
inline double EigenvalueSetDistance(const Eigen::VectorXcd& a, const Eigen::VectorXcd& b) {
  if (a.size() != b.size()) return INFINITY;
  std::vector<bool> used(b.size(), false);
  double worst = 0.0;
  for (int i = 0; i < a.size(); ++i) {
    int best = -1;
    double d = INFINITY;
    for (int j = 0; j < b.size(); ++j)
      if (!used[j] && std::abs(a[i] - b[j]) < d) d = std::abs(a[i] - b[j]), best = j;
    used[best] = true;
    worst = std::max(worst, d / std::max(1.0, std::abs(a[i])));
  }
  return worst;
}

/// The largest eigenvalue of the symmetric part of P^{1/2} A P^{-1/2} (A + Aᵀ in the energy inner
/// product, halved), over the norm of that matrix. P must be positive definite.
inline double EnergyDissipationMax(const Eigen::MatrixXd& A, const Eigen::MatrixXd& P) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(P);
  const Eigen::MatrixXd half = es.operatorSqrt(), inv_half = es.operatorInverseSqrt();
  const Eigen::MatrixXd At = half * A * inv_half;
  const Eigen::MatrixXd S = 0.5 * (At + At.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().maxCoeff() / At.norm();
}

/// The largest difference of a and b row by row, each row over the largest |entry| of that row
/// of b (a row of b that is zero: the absolute difference); infinity if the shapes differ.
inline double RowRelDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  double worst = 0.0;
  for (int i = 0; i < b.rows(); ++i) {
    if (b.cols() == 0) break;
    const double scale = b.row(i).cwiseAbs().maxCoeff();
    const double d = (a.row(i) - b.row(i)).cwiseAbs().maxCoeff();
    worst = std::max(worst, scale > 0.0 ? d / scale : d);
  }
  return worst;
}

/// Permute the states: y = x(perm), i.e. row/column i of the result is perm[i] of the input.
inline Eigen::MatrixXd PermuteRows(const Eigen::MatrixXd& M, const std::vector<int>& perm) {
  Eigen::MatrixXd out(M.rows(), M.cols());
  for (int i = 0; i < static_cast<int>(perm.size()); ++i) out.row(i) = M.row(perm[i]);
  return out;
}
inline Eigen::MatrixXd PermuteCols(const Eigen::MatrixXd& M, const std::vector<int>& perm) {
  Eigen::MatrixXd out(M.rows(), M.cols());
  for (int i = 0; i < static_cast<int>(perm.size()); ++i) out.col(i) = M.col(perm[i]);
  return out;
}

}  // namespace tausynth::test_support

#include "modelling/lyapunov.h"

#include <stdexcept>

namespace tausynth::synth {

using Eigen::MatrixXd;

MatrixXd SolveLyapunov(const MatrixXd& A, const MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) throw std::invalid_argument("SolveLyapunov: sizes");
  // vec(Aᵀ P + P A) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P).
  MatrixXd M = MatrixXd::Zero(n * n, n * n);
  const MatrixXd At = A.transpose();
  for (int c = 0; c < n; ++c)      // column of P
    for (int r = 0; r < n; ++r) {  // row of P
      const int row = c * n + r;
      for (int k = 0; k < n; ++k) {
        M(row, c * n + k) += At(r, k);  // (Aᵀ P)(r, c) = Σ_k Aᵀ(r,k) P(k,c)
        M(row, k * n + r) += A(k, c);   // (P A)(r, c) = Σ_k P(r,k) A(k,c)
      }
    }
  Eigen::VectorXd q = -Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  Eigen::FullPivLU<MatrixXd> lu(M);
  if (!lu.isInvertible()) return MatrixXd();
  Eigen::VectorXd p = lu.solve(q);
  MatrixXd P = Eigen::Map<MatrixXd>(p.data(), n, n);
  return 0.5 * (P + P.transpose());
}

}  // namespace tausynth::synth

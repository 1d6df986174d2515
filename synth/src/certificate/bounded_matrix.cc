#include "certificate/bounded_matrix.h"

#include <algorithm>

namespace tausynth::synth {

using Eigen::MatrixXd;

BoundedMatrix SpdInverseEnclosure(const BoundedMatrix& S) {
  const Eigen::Index n = S.rows();
  const MatrixXd Sv = 0.5 * (S.value() + S.value().transpose());
  Eigen::LDLT<MatrixXd> ldlt(Sv);
  MatrixXd X = ldlt.info() == Eigen::Success ? MatrixXd(ldlt.solve(MatrixXd::Identity(n, n)))
                                             : MatrixXd(Sv.fullPivLu().inverse());
  X = 0.5 * (X + X.transpose());
  const BoundedMatrix E = BoundedMatrix::Identity(static_cast<int>(n)) - S * BoundedMatrix(X);
  const MatrixXd Eabs = E.value().cwiseAbs() + E.radius();                 // |E_exact| ≤ Eabs
  const double e = Eabs.norm() * (1.0 + 1e-10);                             // ≥ ‖E‖_F ≥ ‖E‖₂
  if (!X.allFinite() || !(e < 1.0))
    return BoundedMatrix(std::move(X), MatrixXd::Constant(n, n, std::numeric_limits<double>::infinity()));
  // S⁻¹ − X̃ = X̃ E (I − E)⁻¹ = X̃ E + X̃ E² (I − E)⁻¹: the first term entrywise,
  // |X̃ E| ≤ (1 + γ_n) |X̃| |E|, the second by its norm ‖X̃‖₂ e² / (1 − e).
  const double g = BoundedMatrix::Gamma(static_cast<int>(n));
  MatrixXd r = (1.0 + 2.0 * g) * (X.cwiseAbs() * Eabs);
  r.array() += X.norm() * e * e / (1.0 - e) * (1.0 + 1e-10);
  return BoundedMatrix(std::move(X), std::move(r));
}

bool ProveNegativeDefinite(const BoundedMatrix& G, double* bound) {
  *bound = std::numeric_limits<double>::infinity();
  const Eigen::Index n = G.rows();
  if (n == 0 || G.cols() != n || !G.value().allFinite() || !G.radius().allFinite()) return false;
  const BoundedMatrix Gs = Sym(G);
  // D = diag(2^{−⌊e_i/2⌋}) with |G_ii| = m 2^{e_i}: a power of two, so D G D is computed exactly.
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double g = std::abs(Gs.value()(i, i));
    d[i] = g > 0.0 ? std::ldexp(1.0, -static_cast<int>(std::floor(std::ilogb(g) / 2.0))) : 1.0;
  }
  const MatrixXd T = -(d.asDiagonal() * Gs.value() * d.asDiagonal());
  const double delta = (d.asDiagonal() * Gs.radius() * d.asDiagonal()).norm() * (1.0 + 1e-10);
  double max_diag = 0.0, trace_pos = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    max_diag = std::max(max_diag, std::abs(T(i, i)));
    trace_pos += std::max(T(i, i), 0.0);
  }
  const double u = BoundedMatrix::kU, g1 = BoundedMatrix::Gamma(static_cast<int>(n) + 1);
  // ‖R̂‖_F² = tr(R̂ᵀR̂) ≤ tr(T − cI)/(1 − γ_{n+1}) ≤ tr⁺(T)/(1 − γ_{n+1}): the shift below is
  // twice what the proof will need, so that it succeeds whenever λ_min(−D G D) exceeds it.
  const double c = 2.0 * (delta + g1 * trace_pos / (1.0 - g1) + u * max_diag) + static_cast<double>(n) * 1e-290;
  MatrixXd Tc = T;
  Tc.diagonal().array() -= c;
  Eigen::LLT<MatrixXd> llt(Tc);
  *bound = c;
  if (llt.info() != Eigen::Success) return false;
  const MatrixXd Rh = llt.matrixL();
  if (!Rh.allFinite() || !(Rh.diagonal().minCoeff() > 0.0)) return false;
  // λ_min(−D G_exact D) ≥ c − γ_{n+1} ‖R̂‖_F² − (rounding of T_ii − c) − ‖D r D‖_F.
  const double slack = 1.0 + 1e-8;
  const double lower = c - slack * (g1 * Rh.squaredNorm() + u / (1.0 - u) * (max_diag + c) + delta);
  return lower > 0.0;
}

}  // namespace tausynth::synth

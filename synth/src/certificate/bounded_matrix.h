#pragma once
// A matrix computed in floating point together with a rigorous entrywise bound on its rounding
// error: the exact result of the same expression on the same (exactly representable) inputs lies
// in [v − r, v + r]. The certificate assembles every LMI of a condition with it, so that the
// definiteness test can account for the assembly's round-off instead of a blanket floor.
//
// The bounds are the standard ones (Higham, Accuracy and Stability of Numerical Algorithms, 2nd
// ed., §2.2, §3.5), with u = 2⁻⁵³ the unit round-off and γ_k = k u / (1 − k u):
//  - fl(a ± b) = (a ± b)(1 + δ), |δ| ≤ u: the error is at most u |fl(a ± b)| / (1 − u);
//  - fl(s a) for a scalar s: at most u |fl(s a)| / (1 − u);
//  - fl(A B) with inner dimension k, in any summation order (FMA included):
//    |fl(A B) − A B| ≤ γ_k |A| |B|.
// Inputs that carry a radius propagate it: for the product,
// |Â B̂ − A B| ≤ |Â| r_B + r_A |B̂| + r_A r_B. The radius arithmetic is itself rounded; the
// consumer inflates the final radius (CheckNegativeDefiniteBounded doubles it), which covers
// those O(u) relative errors of a sum of non-negative terms many times over.
// Underflow is not modelled: certificates whose entries reach the subnormal range (1e−308) are
// not the use case.

#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "tausynth/synth/certificate.h"

namespace tausynth::synth {

class BoundedMatrix {
 public:
  static constexpr double kU = std::numeric_limits<double>::epsilon() / 2.0;  // 2⁻⁵³
  static double Gamma(int k) { return k * kU / (1.0 - k * kU); }

  BoundedMatrix() = default;
  /// An exact input (radius 0).
  BoundedMatrix(const Eigen::MatrixXd& v) : v_(v), r_(Eigen::MatrixXd::Zero(v.rows(), v.cols())) {}  // NOLINT
  BoundedMatrix(Eigen::MatrixXd v, Eigen::MatrixXd r) : v_(std::move(v)), r_(std::move(r)) {}
  static BoundedMatrix Zero(int rows, int cols) { return BoundedMatrix(Eigen::MatrixXd::Zero(rows, cols)); }
  static BoundedMatrix Identity(int n) { return BoundedMatrix(Eigen::MatrixXd::Identity(n, n)); }

  const Eigen::MatrixXd& value() const { return v_; }
  const Eigen::MatrixXd& radius() const { return r_; }
  Eigen::Index rows() const { return v_.rows(); }
  Eigen::Index cols() const { return v_.cols(); }

  BoundedMatrix transpose() const { return BoundedMatrix(v_.transpose(), r_.transpose()); }

  friend BoundedMatrix operator+(const BoundedMatrix& a, const BoundedMatrix& b) {
    Eigen::MatrixXd v = a.v_ + b.v_;
    Eigen::MatrixXd r = a.r_ + b.r_ + (kU / (1.0 - kU)) * v.cwiseAbs();
    return BoundedMatrix(std::move(v), std::move(r));
  }
  friend BoundedMatrix operator-(const BoundedMatrix& a, const BoundedMatrix& b) {
    Eigen::MatrixXd v = a.v_ - b.v_;
    Eigen::MatrixXd r = a.r_ + b.r_ + (kU / (1.0 - kU)) * v.cwiseAbs();
    return BoundedMatrix(std::move(v), std::move(r));
  }
  friend BoundedMatrix operator-(const BoundedMatrix& a) { return BoundedMatrix(-a.v_, a.r_); }  // exact
  BoundedMatrix& operator+=(const BoundedMatrix& b) { return *this = *this + b; }
  BoundedMatrix& operator-=(const BoundedMatrix& b) { return *this = *this - b; }

  /// s · a for a scalar s given exactly (a double).
  friend BoundedMatrix operator*(double s, const BoundedMatrix& a) {
    Eigen::MatrixXd v = s * a.v_;
    Eigen::MatrixXd r = std::abs(s) * a.r_ + (kU / (1.0 - kU)) * v.cwiseAbs();
    return BoundedMatrix(std::move(v), std::move(r));
  }
  friend BoundedMatrix operator*(const BoundedMatrix& a, const BoundedMatrix& b) {
    const Eigen::MatrixXd av = a.v_.cwiseAbs(), bv = b.v_.cwiseAbs();
    Eigen::MatrixXd v = a.v_ * b.v_;
    Eigen::MatrixXd r = Gamma(static_cast<int>(a.cols())) * (av * bv);
    if (!b.r_.isZero(0.0)) r += av * b.r_;
    if (!a.r_.isZero(0.0)) r += a.r_ * (bv + b.r_);
    return BoundedMatrix(std::move(v), std::move(r));
  }

  /// (a + aᵀ) / 2.
  friend BoundedMatrix Sym(const BoundedMatrix& a) { return 0.5 * (a + a.transpose()); }

  /// Rows [row, row + b.rows()) and columns [col, col + b.cols()) set to b (exact copy).
  void SetBlock(Eigen::Index row, Eigen::Index col, const BoundedMatrix& b) {
    v_.block(row, col, b.rows(), b.cols()) = b.v_;
    r_.block(row, col, b.rows(), b.cols()) = b.r_;
  }
  BoundedMatrix Block(Eigen::Index row, Eigen::Index col, Eigen::Index rows, Eigen::Index cols) const {
    return BoundedMatrix(v_.block(row, col, rows, cols), r_.block(row, col, rows, cols));
  }

 private:
  Eigen::MatrixXd v_, r_;
};

/// An enclosure of S⁻¹ for a symmetric positive-definite S (value and radius): X̃ from a
/// Cholesky solve, then with E = I − S X̃ (assembled with its bound) and e ≥ ‖E‖₂,
/// S⁻¹ = X̃ (I − E)⁻¹, so ‖S⁻¹ − X̃‖₂ ≤ ‖X̃‖₂ e / (1 − e) when e < 1 (Neumann series). Every entry
/// of the error is bounded by that norm. When e ≥ 1 (S not safely invertible) the radius is +∞,
/// and any check that uses it fails.
BoundedMatrix SpdInverseEnclosure(const BoundedMatrix& S);

/// Proof in floating point that the exact matrix of a bounded symmetric G is negative
/// definite: with D a diagonal of powers of two (≈ |G_ii|^{−1/2}, so D G D is exact), a
/// Cholesky factorisation of T = −D G D − c I that runs to completion gives R̂ᵀR̂ = T + ΔT with
/// |ΔT| ≤ γ_{n+1} |R̂ᵀ| |R̂| (Higham, Thm 10.3), hence λ_min(T) ≥ −γ_{n+1} ‖R̂‖_F², and
/// λ_min(−D G_exact D) ≥ c − γ_{n+1} ‖R̂‖_F² − (rounding of the shift) − ‖D r D‖_F. The shift c is
/// chosen twice that total; *bound receives it (the proof's resolution, in the units of the
/// Jacobi-scaled matrix). Returns whether the proof succeeded.
bool ProveNegativeDefinite(const BoundedMatrix& G, double* bound);

/// CheckNegativeDefinite (certificate.h) of a matrix assembled with its rounding bound: the
/// eigenvalue figures of its value, and the proof above. Passes when λ_max(D G D) < −eps_scaled
/// (the margin asked for) and the proof succeeds (G_exact ≺ 0 despite the round-off).
/// congruence (may be null or empty; ignored unless options.lyapunov_coordinates): a square S
/// of G's size; Sᵀ G S (with its bound) is tested the same way, and the check passes if either
/// test does (certificate.h, "Lyapunov coordinates").
CertificateCheck CheckNegativeDefiniteBounded(const std::string& name, const BoundedMatrix& G,
                                              const CertificateOptions& options,
                                              const Eigen::MatrixXd* congruence = nullptr);

}  // namespace tausynth::synth

#pragma once
/// \file plant.h
/// The generalised plant of Eq. (4) of the paper, with the delayed input u(t − τ):
///
///   ẋ(t) = A x(t) + B1 w(t) + B2 u(t − τ),
///   z(t) = C1 x(t) + D12 u(t − τ).
///
/// synth works on these matrices only; the physical model (e.g. the quarter car) lives elsewhere
/// and is turned into a Plant by the caller. Units are whatever the caller's model uses (SI for
/// the quarter car: states in m and m/s, u in N, w = ż_r in m/s).

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::synth {

/// ẋ = A x + B1 w + B2 u(t − τ), z = C1 x + D12 u(t − τ)   (Eq. 4).
///
/// Sizes: A n×n, B1 n×p (p disturbances, may be 0 columns), B2 n×m (m inputs, m ≥ 1),
/// C1 q×n (q performance outputs, may be 0 rows), D12 q×m. A plant with B1 = 0 and C1 = D12 = 0
/// (or p = q = 0) is a pure stability problem; the conditions then normalise the Lyapunov
/// variables (see design.h).
struct Plant {
  Eigen::MatrixXd A;    ///< n×n state matrix
  Eigen::MatrixXd B1;   ///< n×p disturbance input matrix
  Eigen::MatrixXd B2;   ///< n×m (delayed) control input matrix
  Eigen::MatrixXd C1;   ///< q×n performance output matrix
  Eigen::MatrixXd D12;  ///< q×m feedthrough of the (delayed) control to z
  /// py×n measured output y = C2 x of output-feedback controllers (controller.h); empty: every
  /// state is measured (C2 = I, the paper's state feedback).
  Eigen::MatrixXd C2;

  int n() const { return static_cast<int>(A.rows()); }   ///< number of states
  int m() const { return static_cast<int>(B2.cols()); }  ///< number of control inputs
  int p() const { return static_cast<int>(B1.cols()); }  ///< number of disturbances
  int q() const { return static_cast<int>(C1.rows()); }  ///< number of performance outputs
  /// Number of measured outputs (n when C2 is empty).
  int py() const { return C2.size() ? static_cast<int>(C2.rows()) : n(); }
  /// C2, or I when every state is measured.
  Eigen::MatrixXd MeasuredOutput() const { return C2.size() ? C2 : Eigen::MatrixXd::Identity(n(), n()); }

  /// True when the sizes are consistent (A square with n ≥ 1, m ≥ 1) and every entry is finite.
  /// On false, *why (if not null) names the offending matrix.
  bool IsValid(std::string* why) const;
  /// True when B1 = 0 and C1 = D12 = 0 (or absent): no H∞ performance, only stability.
  bool IsPureStability() const;
};

/// Throws std::invalid_argument naming the offending field if !plant.IsValid().
void ThrowIfInvalid(const Plant& plant);

/// A mode of A that no feedback moves (PBH test: rank [A − λI, B2] < n).
struct FixedMode {
  std::complex<double> eigenvalue;
  /// σ_min([A − λI, B2]) / ‖[A, B2]‖: how far from controllable (≤ the test's tolerance).
  double controllability = 0.0;
  /// Re λ ≥ 0: no gain stabilises the loop.
  bool unstable = false;
  /// Controllable from u but unseen by the feedback (FixedModes: rank [A − λI; S] < n, e.g. K v = 0
  /// for a given gain K): that feedback leaves it in the loop for every delay.
  bool unseen = false;
  /// On the imaginary axis, excited by w (rank [A − λI, B1] = n) and seen by z (rank [A − λI; C1]
  /// = n): no gain gives a finite H∞ norm.
  bool infinite_norm = false;
};

/// What the plant allows any design before a solve: the modes that no gain u = K x(t − τ) moves
/// and that make every design fail (unstable, or an infinite norm), by the PBH test with a
/// relative tolerance tol on the smallest singular value. Empty when the plant is stabilisable.
std::vector<FixedMode> UnstabilisableModes(const Plant& plant, double tol = 1e-9);
/// The modes with Re λ ≥ 0 that a feedback acting through S x never moves, for any delay τ: those of
/// UnstabilisableModes, and those unseen by S (rank [A − λI; S] < n, σ_min relative to
/// max(1, ‖A‖, ‖S‖) ≤ tol): S = K for a given gain K (K v = 0 keeps A v = λ v in
/// A + B2 K e^{−λτ}), S = C2 for any output feedback. S with no rows: UnstabilisableModes.
std::vector<FixedMode> FixedModes(const Plant& plant, const Eigen::MatrixXd& seen, double tol = 1e-9);
/// "mode λ = 0.5 (Re ≥ 0) is uncontrollable from u (σ_min[A − λI, B2] = 0 relative): no gain
/// stabilises it; …": one sentence per mode, or "" for none. seen_name names FixedModes' S for
/// the unseen modes ("the given gain K").
std::string DescribeUnstabilisable(const std::vector<FixedMode>& modes, const std::string& seen_name = "the feedback");

}  // namespace tausynth::synth

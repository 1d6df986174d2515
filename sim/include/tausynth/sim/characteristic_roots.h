#pragma once
/// \file characteristic_roots.h
/// Rightmost roots of the characteristic equation of ẋ(t) = A x(t) + B2 K x(t − τ):
///   Δ(s) = det(sI − A − B2 K e^{−sτ}) = 0,
/// by a method independent of the crossing analysis of delay_margin.h: the infinitesimal
/// generator of the delay equation, acting on functions on [−τ, 0], is discretised by Chebyshev
/// collocation; its eigenvalues approximate the rightmost roots, and each is then polished by
/// Newton's method on Δ itself (Δ'/Δ = tr(M⁻¹ M'), M(s) = sI − A − B2K e^{−sτ}).
/// At τ = 0 the roots are the eigenvalues of A + B2K.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/sim/delayed_plant.h"

namespace tausynth::sim {

/// How a root computation ended.
enum class CharacteristicRootsTermination {
  kNotRun,       ///< not computed yet
  kSuccess,      ///< every candidate among the rightmost was polished, or was a discretisation artefact
  kNotPolished,  ///< the rightmost candidate did not converge under Newton: the abscissa is uncertain
};
std::string ToString(CharacteristicRootsTermination t);
/// Throws std::invalid_argument for an unknown name.
CharacteristicRootsTermination CharacteristicRootsTerminationFromString(const std::string& s);

/// Options of RightmostRoots.
struct CharacteristicRootsOptions {
  /// Degree N of the Chebyshev collocation on [−τ, 0] (N + 1 nodes, a matrix of size n(N + 1)).
  /// 0 = automatic: enough nodes to resolve e^{sθ} on [−τ, 0] for |s| up to 1.5 times the largest
  /// spectral radius of A + z B2K over |z| = 1 (where the near-axis roots live), clamped to
  /// [16, 200]. Otherwise >= 4.
  int collocation_degree = 0;
  /// Number of rightmost roots returned (conjugates counted separately). >= 1.
  int max_roots = 12;
  /// Newton iterations allowed per root. >= 1.
  int newton_max_iterations = 40;
  /// Newton stops when |Δs| <= newton_tolerance · (|s| + R), R the spectral scale above. In (0, 1e-4].
  double newton_tolerance = 1e-13;
  /// A polished root is accepted if σ_min(M(s)) <= residual_tolerance · (|s| + ‖A‖ + ‖B2K‖). In (0, 1).
  double residual_tolerance = 1e-9;

  /// True if every field is in range; otherwise false with the field named in *why.
  bool IsValid(std::string* why) const;
};

/// One root.
struct CharacteristicRoot {
  std::complex<double> s;   ///< root, 1/s (rad/s in the imaginary part)
  double residual = 0.0;    ///< σ_min(M(s)) / (|s| + ‖A‖ + ‖B2K‖)
  int newton_iterations = 0;
};

/// Diagnostics of RightmostRoots.
struct CharacteristicRootsSummary {
  CharacteristicRootsTermination termination = CharacteristicRootsTermination::kNotRun;
  std::string message;
  int collocation_degree = 0;     ///< N used (0 at τ = 0)
  int candidates = 0;             ///< discretised eigenvalues polished
  int unpolished = 0;             ///< candidates whose Newton iteration failed (dropped)
  int newton_iterations = 0;      ///< total
  double wall_s = 0.0;

  std::string BriefReport() const;
  std::string FullReport() const;
  bool IsUsable() const;  ///< kSuccess
};

/// The rightmost roots, sorted by real part, largest first.
struct CharacteristicRootsResult {
  std::vector<CharacteristicRoot> roots;
  /// max Re s over the roots found (−infinity if none), 1/s. < 0: asymptotically stable.
  double spectral_abscissa = 0.0;
  CharacteristicRootsSummary summary;
};

/// Rightmost roots of det(sI − A − B2K e^{−sτ}) = 0. Preconditions: plant.IsValid (B1 unused),
/// K m x n finite, tau_s >= 0 finite, options.IsValid; else std::invalid_argument naming the field.
CharacteristicRootsResult RightmostRoots(const DelayedPlant& plant, const Eigen::MatrixXd& K, double tau_s,
                                         const CharacteristicRootsOptions& options = CharacteristicRootsOptions());

/// Newton polishing of one root guess s0 on Δ(s) = det(sI − A − B e^{−sτ}) (B = B2K, n x n).
/// Returns the root; *converged tells whether the step tolerance was met within max_iterations.
std::complex<double> PolishCharacteristicRoot(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tau_s,
                                              std::complex<double> s0, int max_iterations, double step_tolerance,
                                              bool* converged, int* iterations = nullptr);

}  // namespace tausynth::sim

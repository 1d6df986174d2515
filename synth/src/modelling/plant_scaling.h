#pragma once
/// \file plant_scaling.h
/// Diagonal state and input scaling x = T x̃, u = S ũ (T, S diagonal, powers of two so that the
/// transformation is exact in floating point). The quarter car has gains around 10⁴ and B2
/// around 10⁻³; in balanced coordinates A, B2 and the gain have comparable entries, which is what
/// makes the NLP solvable. w and z are not scaled (γ is the gain from w to z).
///
/// In scaled coordinates: Ã = T⁻¹ A T, B̃1 = T⁻¹ B1, B̃2 = T⁻¹ B2 S, C̃1 = C1 T, D̃12 = D12 S,
/// K̃ = S⁻¹ K T. A quadratic-form matrix (P, X, Y, Z, Q of Eq. 27) maps as P̃ = T P T; an
/// inverse one (L, R, W, M, N of Eq. 7) as L̃ = T⁻¹ L T⁻¹; V = K L as Ṽ = S⁻¹ V T⁻¹.
///
/// A dense T (Lyapunov coordinates, below) maps the same way with Tᵀ and T⁻ᵀ in place of the
/// second T and T⁻¹: P̃ = Tᵀ P T, L̃ = T⁻¹ L T⁻ᵀ, Ṽ = S⁻¹ V T⁻ᵀ. It is not exact in floating
/// point; nothing depends on that, since every certificate is rebuilt in the original
/// coordinates from the matrices mapped back.

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth {

struct PlantScaling {
  Eigen::VectorXd state;  ///< diag(T), n entries > 0
  Eigen::VectorXd input;  ///< diag(S), m entries > 0
  /// A dense state transformation T in place of diag(state) (empty: diagonal), and its inverse.
  Eigen::MatrixXd transform, transform_inverse;

  bool IsDiagonal() const { return transform.size() == 0; }

  /// T = I, S = I.
  static PlantScaling Identity(int n, int m);
  /// Balances the states (Osborne-style: equal norms of row i of [A B1 B2] and column i of
  /// [A; C1], off-diagonal parts) and then sets each input scale so that column j of
  /// [B̃2; D̃12] has the size of a typical entry of Ã. Scales are rounded to powers of two.
  static PlantScaling Balance(const Plant& plant, int iterations = 30);
  /// The coordinates in which a Lyapunov matrix becomes the identity: x = T x̃ with T = C, the
  /// Cholesky factor of L = C Cᵀ, so that L̃ = T⁻¹ L T⁻ᵀ = I and P̃ = Tᵀ L⁻¹ T = I (pass P⁻¹
  /// for a form P). Inputs keep the scales of `inputs`. A plant with a mode that B2 barely reaches
  /// has L with a spread of 10¹⁰ along a direction no diagonal scaling aligns; there, the LMIs
  /// of the balanced coordinates have margins of 10⁻⁹ and those of these coordinates 10⁻⁴.
  /// When L is not numerically positive definite, T is its eigenvectors scaled by |λ|^{1/2}.
  /// Returns false (and leaves *out) for an empty, non-finite or zero L.
  static bool LyapunovCoordinates(const Eigen::MatrixXd& L, const Eigen::VectorXd& inputs, PlantScaling* out);

  Plant ToScaled(const Plant& plant) const;
  Eigen::MatrixXd GainToScaled(const Eigen::MatrixXd& K) const;      ///< S⁻¹ K T
  Eigen::MatrixXd GainToOriginal(const Eigen::MatrixXd& Kt) const;   ///< S K̃ T⁻¹
  Eigen::MatrixXd FormToScaled(const Eigen::MatrixXd& P) const;      ///< T P T
  Eigen::MatrixXd FormToOriginal(const Eigen::MatrixXd& Pt) const;   ///< T⁻¹ P̃ T⁻¹
  Eigen::MatrixXd InverseFormToScaled(const Eigen::MatrixXd& L) const;    ///< T⁻¹ L T⁻¹
  Eigen::MatrixXd InverseFormToOriginal(const Eigen::MatrixXd& Lt) const; ///< T L̃ T
  Eigen::MatrixXd VToScaled(const Eigen::MatrixXd& V) const;         ///< S⁻¹ V T⁻¹
  Eigen::MatrixXd VToOriginal(const Eigen::MatrixXd& Vt) const;      ///< S Ṽ T
};

}  // namespace tausynth::synth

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

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth {

struct PlantScaling {
  Eigen::VectorXd state;  ///< diag(T), n entries > 0
  Eigen::VectorXd input;  ///< diag(S), m entries > 0

  /// T = I, S = I.
  static PlantScaling Identity(int n, int m);
  /// Balances the states (Osborne-style: equal norms of row i of [A B1 B2] and column i of
  /// [A; C1], off-diagonal parts) and then sets each input scale so that column j of
  /// [B̃2; D̃12] has the size of a typical entry of Ã. Scales are rounded to powers of two.
  static PlantScaling Balance(const Plant& plant, int iterations = 30);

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

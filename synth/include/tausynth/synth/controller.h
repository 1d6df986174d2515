#pragma once
/// \file controller.h
/// The controllers tausynth designs and certifies, all with the actuator delay on u:
///
///  - state feedback (the paper's):     u(t) = K x(t − τ);
///  - static output feedback:           u(t) = F y(t − τ),  y = C2 x;
///  - dynamic output feedback of order k ≥ 1:
///        ẋ_c(t) = A_c x_c(t) + B_c y(t),   u(t) = [C_c x_c + D_c y](t − τ).
///
/// With the controller fixed, each closed loop is a state-delay system, and it is state feedback
/// on an augmented plant (ClosedLoop): x̄ = (x, x_c),
///
///   ẋ̄ = Ā x̄ + B̄1 w + B̄2 u(t − τ),   z = C̄1 x̄ + D12 u(t − τ),   u = K̄ x̄,
///   Ā = [A 0; B_c C2 A_c],  B̄1 = [B1; 0],  B̄2 = [B2; 0],  C̄1 = [C1 0],  K̄ = [D_c C2, C_c]
///
/// (static: Ā = A, K̄ = F C2; state: K̄ = K). So every certificate for a given gain proves a given
/// controller exactly as it proves a given K. A structure mask (0/1, the shape of a matrix) says
/// which entries a design may move; the others are held at zero, exactly.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/synth/plant.h"

namespace tausynth::synth {

/// The kind of a controller.
enum class ControllerType {
  kState,          ///< "state": u = K x(t − τ)
  kStaticOutput,   ///< "static_output": u = F y(t − τ)
  kDynamicOutput,  ///< "dynamic_output": of order k ≥ 1, the delay on u
};
std::string ToString(ControllerType t);
/// Throws std::invalid_argument for an unknown name.
ControllerType ControllerTypeFromString(const std::string& s);

/// The shape a design searches over.
struct ControllerSpec {
  ControllerType type = ControllerType::kState;
  /// Dynamic output feedback: the order k ≥ 1 (0 for the other types).
  int order = 0;
  /// 0/1 masks of the free entries (empty: all free): of K (m×n) for state feedback, of F (m×p)
  /// for static output feedback, of D_c (m×p) for dynamic output feedback; and of A_c (k×k), B_c
  /// (k×p), C_c (m×k).
  Eigen::MatrixXd mask, mask_Ac, mask_Bc, mask_Cc;

  /// Sizes against the plant (p = rows of C2), 0/1 entries, order ≥ 1 exactly for dynamic.
  bool IsValid(const Plant& plant, std::string* why) const;
};

/// A controller (its matrices in the plant's units).
struct Controller {
  ControllerType type = ControllerType::kState;
  Eigen::MatrixXd K;                  ///< state feedback (m×n)
  Eigen::MatrixXd F;                  ///< static output feedback (m×p)
  Eigen::MatrixXd Ac, Bc, Cc, Dc;     ///< dynamic output feedback (k×k, k×p, m×k, m×p)

  int order() const { return type == ControllerType::kDynamicOutput ? static_cast<int>(Ac.rows()) : 0; }
  /// The controller as a state-feedback gain: K; F C2; for dynamic output feedback the gain K̄ of
  /// the augmented loop (ClosedLoop).
  Eigen::MatrixXd StateGain(const Plant& plant) const;
  /// Sizes against the plant, finite entries; and, with a spec, its type, order and mask (the
  /// entries outside the mask exactly zero).
  bool IsValid(const Plant& plant, std::string* why, const ControllerSpec* spec = nullptr) const;

  static Controller State(const Eigen::MatrixXd& K);
  static Controller StaticOutput(const Eigen::MatrixXd& F);
  static Controller DynamicOutput(const Eigen::MatrixXd& Ac, const Eigen::MatrixXd& Bc, const Eigen::MatrixXd& Cc,
                                  const Eigen::MatrixXd& Dc);
};

/// The closed loop of a controller as state feedback on an augmented plant (file comment). For
/// state and static output feedback the plant is the plant itself. Throws std::invalid_argument
/// for a controller that does not fit the plant.
struct ClosedLoop {
  Plant plant;        ///< Ā, B̄1, B̄2, C̄1, D12 (C2 of the augmented plant: empty)
  Eigen::MatrixXd K;  ///< K̄
};
ClosedLoop CloseLoop(const Plant& plant, const Controller& controller);
/// The closed loops of one controller at several plants (the vertices of a set).
std::vector<ClosedLoop> CloseLoops(const std::vector<Plant>& plants, const Controller& controller);

/// The controller's free parameters θ (the entries its spec's masks allow, column-major, in the
/// order K | F | D_c, A_c, B_c, C_c) and back. The parameterisation of the true-norm gain
/// search.
class ControllerParameters {
 public:
  /// Throws std::invalid_argument for an invalid spec.
  ControllerParameters(const Plant& plant, const ControllerSpec& spec);
  int size() const { return static_cast<int>(entries_.size()); }
  const ControllerSpec& spec() const { return spec_; }
  /// θ of a controller of this spec (entries outside the masks are ignored).
  Eigen::VectorXd Theta(const Controller& c) const;
  /// The controller of θ (entries outside the masks zero).
  Controller FromTheta(const Eigen::VectorXd& theta) const;
  /// dJ/dθ from the gradients of J in the augmented loop's matrices: dJ/dK̄ (m×N) and dJ/dĀ
  /// (N×N, N = n + k; used for A_c and B_c).
  Eigen::VectorXd Chain(const Eigen::MatrixXd& dK, const Eigen::MatrixXd& dA) const;
  /// Parameter e is entry (row, col) of matrix 0 (K, F or D_c), 1 (A_c), 2 (B_c) or 3 (C_c).
  int matrix(int e) const { return entries_.at(e).matrix; }
  int row(int e) const { return entries_.at(e).row; }
  int col(int e) const { return entries_.at(e).col; }

 private:
  struct Entry {
    int matrix;  // 0: K/F/Dc, 1: Ac, 2: Bc, 3: Cc
    int row, col;
  };
  Plant plant_;
  ControllerSpec spec_;
  Eigen::MatrixXd C2_;  // the plant's measured output (I for state feedback)
  std::vector<Entry> entries_;
};

}  // namespace tausynth::synth

#pragma once
/// \file delayed_plant.h
/// The plant that the simulator and the frequency-domain validator work on (Eq. 4 of the paper):
///   ẋ(t) = A x(t) + B1 w(t) + B2 u(t − τ),   u(t) = K x(t),
/// with outputs y(t) = C x(t) + D u(t − τ) + E w(t).
/// sim owns this type; it never sees synth's matrices (DESIGN.md: sim never depends on synth).

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::sim {

/// Dynamics of a linear plant with an input delay. n states, p disturbances, m inputs.
struct DelayedPlant {
  Eigen::MatrixXd A;   ///< n x n
  Eigen::MatrixXd B1;  ///< n x p, disturbance input (road velocity for the quarter car, ../shared/paper/NOTES.md item 7)
  Eigen::MatrixXd B2;  ///< n x m, delayed control input

  int n() const { return static_cast<int>(A.rows()); }
  int p() const { return static_cast<int>(B1.cols()); }
  int m() const { return static_cast<int>(B2.cols()); }
  /// Sizes consistent, n >= 1, p >= 1, m >= 1, every entry finite.
  bool IsValid(std::string* why) const;
};

/// Linear outputs y = C x + D u(t − τ) + E w. Used both for physical outputs (sprung-mass
/// acceleration, deflections, force) and for the H∞ performance output z = C1 x + D12 u(t − τ).
struct PlantOutputs {
  Eigen::MatrixXd C;               ///< q x n
  Eigen::MatrixXd D;               ///< q x m (acts on the delayed input)
  Eigen::MatrixXd E;               ///< q x p (direct feedthrough of w; zero for Eq. 5)
  std::vector<std::string> names;  ///< q names, used as CSV column headers
  std::vector<std::string> units;  ///< q SI units

  int q() const { return static_cast<int>(C.rows()); }
  bool IsValid(const DelayedPlant& plant, std::string* why) const;
  /// Row subset, by index.
  PlantOutputs Select(const std::vector<int>& rows) const;
};

}  // namespace tausynth::sim

#pragma once
/// \file lyapunov.h
/// The continuous Lyapunov equation, for starting points.

#include <Eigen/Dense>

namespace tausynth::synth {

/// Solves Aᵀ P + P A + Q = 0 (dense Kronecker solve; n ≤ ~30). Returns an empty matrix if the
/// equation is singular. Throws std::invalid_argument for mismatched sizes.
Eigen::MatrixXd SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace tausynth::synth

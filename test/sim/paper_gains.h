#pragma once
// The paper's published gains (Section 5), shared by the sim tests.
#include <Eigen/Dense>

namespace tausynth::sim::test {

/// Controller I (Theorem 1): K = 1e4 x [-0.3292 -0.6361 -1.0125 -0.0020], N/m, N/m, N s/m, N s/m.
inline Eigen::MatrixXd ControllerI() {
  Eigen::MatrixXd K(1, 4);
  K << -3292, -6361, -10125, -20;
  return K;
}

/// Controller II (bounded real lemma, delay ignored): K = 1e4 x [-8.9220 -0.1447 -3.6650 0.1491].
inline Eigen::MatrixXd ControllerII() {
  Eigen::MatrixXd K(1, 4);
  K << -89220, -1447, -36650, 1491;
  return K;
}

}  // namespace tausynth::sim::test

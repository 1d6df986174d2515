#pragma once
// The paper's published gains (Section 5), shared by the sim tests.
#include <Eigen/Dense>

#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim::test {

/// Controller I (Theorem 1): K = 1e4 x [-0.3292 -0.6361 -1.0125 -0.0020], N/m, N/m, N s/m, N s/m.
inline Eigen::MatrixXd ControllerI() { return PaperControllerI(); }

/// Controller II (bounded real lemma, delay ignored): K = 1e4 x [-8.9220 -0.1447 -3.6650 0.1491].
inline Eigen::MatrixXd ControllerII() { return PaperControllerII(); }

}  // namespace tausynth::sim::test

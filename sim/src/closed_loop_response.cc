#include "tausynth/sim/closed_loop_response.h"

#include <stdexcept>

namespace tausynth::sim {

Eigen::MatrixXcd ClosedLoopResponse(const DelayedPlant& g, const PlantOutputs& out,
                                    const Eigen::MatrixXd& K, double tau_s, double omega) {
  if (K.rows() != g.m() || K.cols() != g.n())
    throw std::invalid_argument("ClosedLoopResponse: K must be m x n");
  using C = std::complex<double>;
  const C jw(0.0, omega);
  const C delay = std::exp(C(0.0, -omega * tau_s));  // e^{−jωτ}
  const Eigen::MatrixXcd Kd = K.cast<C>() * delay;
  const Eigen::MatrixXcd M =
      jw * Eigen::MatrixXcd::Identity(g.n(), g.n()) - g.A.cast<C>() - g.B2.cast<C>() * Kd;
  const Eigen::MatrixXcd X = M.partialPivLu().solve(g.B1.cast<C>());
  return (out.C.cast<C>() + out.D.cast<C>() * Kd) * X + out.E.cast<C>();
}

Eigen::MatrixXcd OpenLoopResponse(const DelayedPlant& g, const PlantOutputs& out, double omega) {
  using C = std::complex<double>;
  const Eigen::MatrixXcd M =
      C(0.0, omega) * Eigen::MatrixXcd::Identity(g.n(), g.n()) - g.A.cast<C>();
  return out.C.cast<C>() * M.partialPivLu().solve(g.B1.cast<C>()) + out.E.cast<C>();
}

}  // namespace tausynth::sim

#pragma once
// sim's exact H∞ norm of the delayed loop of a synth Plant and gain (the independent method the
// synth tests check certificates against): ẋ = A x + B1 w + B2 K x(t − τ), z = C1 x + D12 K x(t − τ).
#include <string>

#include "tausynth/sim/hinf_norm.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth::testing {

// The plant and its output z = C1 x + D12 u as sim sees them.
inline sim::DelayedPlant SimPlant(const Plant& p) {
  sim::DelayedPlant g;
  g.A = p.A;
  g.B1 = p.B1;
  g.B2 = p.B2;
  return g;
}
inline sim::PlantOutputs SimOutputs(const Plant& p) {
  sim::PlantOutputs z;
  z.C = p.C1;
  z.D = p.D12;
  z.E = Eigen::MatrixXd::Zero(p.C1.rows(), p.B1.cols());
  for (int i = 0; i < p.C1.rows(); ++i) z.names.push_back("z" + std::to_string(i)), z.units.push_back("1");
  return z;
}

inline sim::HinfNormResult SimHinfNorm(const Plant& p, const Eigen::MatrixXd& K, double tau_s) {
  return sim::DelayedHinfNorm(SimPlant(p), SimOutputs(p), K, tau_s);
}

}  // namespace tausynth::synth::testing

#pragma once
// sim's exact H∞ norm of the delayed loop of a synth Plant and gain (the independent method the
// synth tests check certificates against): ẋ = A x + B1 w + B2 K x(t − τ), z = C1 x + D12 K x(t − τ).
#include <string>

#include "tausynth/sim/hinf_norm.h"
#include "methods/true_norm/sim_plant.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth::testing {

// The plant and its output z = C1 x + D12 u as sim sees them: synth's one conversion.
inline sim::DelayedPlant SimPlant(const Plant& p) { return ToSim(p).g; }
inline sim::PlantOutputs SimOutputs(const Plant& p) { return ToSim(p).z; }

inline sim::HinfNormResult SimHinfNorm(const Plant& p, const Eigen::MatrixXd& K, double tau_s) {
  return sim::DelayedHinfNorm(SimPlant(p), SimOutputs(p), K, tau_s);
}

}  // namespace tausynth::synth::testing

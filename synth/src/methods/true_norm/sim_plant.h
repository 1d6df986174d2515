#pragma once
// synth's generalised plant as sim sees it: ẋ = A x + B1 w + B2 u(t − τ), z = C1 x + D12 u(t − τ)
// (sim::DelayedPlant and sim::PlantOutputs, with no direct feedthrough from w). The one
// conversion from synth to sim (synth calls sim for the true-norm gain search and the true
// figures only; the white-box tests compare certificates with sim's exact norm through it).

#include <string>

#include "tausynth/sim/delayed_plant.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

struct SimPlant {
  sim::DelayedPlant g;
  sim::PlantOutputs z;
};

inline SimPlant ToSim(const Plant& p) {
  SimPlant s;
  s.g.A = p.A;
  s.g.B1 = p.B1;
  s.g.B2 = p.B2;
  s.z.C = p.C1;
  s.z.D = p.D12;
  s.z.E = Eigen::MatrixXd::Zero(p.C1.rows(), p.B1.cols());
  for (int i = 0; i < p.C1.rows(); ++i) {
    s.z.names.push_back("z" + std::to_string(i));
    s.z.units.push_back("1");
  }
  return s;
}

}  // namespace tausynth::synth

#pragma once
// The quarter-car generalised plant of Eqs. (3) and (5), built in the tests (synth does not
// depend on sim): row 4 of A over m_u (the paper's first display), α, β the weights of Eq. (5).

#include "tausynth/sim/quarter_car.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth::testing {

inline Plant QuarterCarPlant(double alpha = 21.0, double beta = 42.0) {
  const double ms = 972.2, mu = 113.6, ks = 42719.6, cs = 1095.0, kt = 101115.0, ct = 14.6;
  Plant p;
  p.A.resize(4, 4);
  p.A << 0, 0, 1, -1,                                   //
      0, 0, 0, 1,                                       //
      -ks / ms, 0, -cs / ms, cs / ms,                   //
      ks / mu, -kt / mu, cs / mu, -(cs + ct) / mu;      // Eq. (3), row 4 over m_u
  p.B1.resize(4, 1);
  p.B1 << 0, -1, 0, ct / mu;
  p.B2.resize(4, 1);
  p.B2 << 0, 0, 1 / ms, -1 / mu;
  p.C1.resize(3, 4);
  p.C1 << -ks / ms, 0, -cs / ms, cs / ms,  //
      alpha, 0, 0, 0,                      //
      0, beta, 0, 0;                       // Eq. (5)
  p.D12.resize(3, 1);
  p.D12 << 1 / ms, 0, 0;
  return p;
}

/// The published Controller I gain (N/m, N·s/m).
inline Eigen::MatrixXd ControllerI() { return sim::PaperControllerI(); }

}  // namespace tausynth::synth::testing

// Links the three installed libraries and checks one fact from each side.
#include <cmath>
#include <cstdio>

#include "tausynth/roads/two_slope_psd.h"
#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/synth/bracket_search.h"

int main() {
  const auto plant = tausynth::sim::QuarterCarPlant({});
  const auto z = tausynth::sim::QuarterCarPerformance({}, 21.0, 42.0);
  const Eigen::MatrixXd K = tausynth::sim::PaperControllerI();
  const auto H = tausynth::sim::ClosedLoopResponse(plant, z, K, 0.0, 10.0);
  tausynth::roads::TwoSlopePsd psd;
  tausynth::synth::BracketSearchOptions opt;
  const bool ok = H.allFinite() && std::abs(psd(psd.Omega0_rad_per_m) - psd.Sg0_m3) < 1e-18 &&
                  opt.IsValid(nullptr);
  std::printf("consumer: %s\n", ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}

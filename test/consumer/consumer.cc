// A downstream project that uses an installed tausynth through find_package: one fact from each
// library, and an outer search run through the installed synth API.
#include <cmath>
#include <cstdio>

#include "tausynth/roads/two_slope_psd.h"
#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/synth/search.h"

int main() {
  const auto plant = tausynth::sim::QuarterCarPlant({});
  const auto z = tausynth::sim::QuarterCarPerformance({}, 21.0, 42.0);
  const Eigen::MatrixXd K = tausynth::sim::PaperControllerI();
  const auto H = tausynth::sim::ClosedLoopResponse(plant, z, K, 0.0, 10.0);
  tausynth::roads::TwoSlopePsd psd;
  bool ok = H.allFinite() && std::abs(psd(psd.Omega0_rad_per_m) - psd.Sg0_m3) < 1e-18;

  // ẋ = x + u(t − h), u = −2x: exactly stable for h < acos(1/2)/√3 ≈ 0.6046 s. The largest τ̄
  // that Theorem 1 with K fixed certifies (pure stability) lies below that and is positive.
  tausynth::synth::Plant p;
  p.A = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.B1 = Eigen::MatrixXd::Zero(1, 1);
  p.B2 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.C1 = Eigen::MatrixXd::Zero(1, 1);
  p.D12 = Eigen::MatrixXd::Zero(1, 1);
  tausynth::synth::SearchOptions so;
  so.fixed_gain = Eigen::MatrixXd::Constant(1, 1, -2.0);
  so.tau_tolerance_s = 1e-3;
  const tausynth::synth::SearchSummary s = tausynth::synth::SearchMaxTauBar(p, 1.0, so);
  const double exact = std::acos(0.5) / std::sqrt(3.0);
  ok = ok && s.has_certified && s.best_certified > 0.1 && s.best_certified < exact && s.design &&
       s.design->certified && s.probe_count() > 2;
  std::printf("consumer: %s (%s; exact delay margin %.4f s)\n", ok ? "ok" : "FAILED", s.BriefReport().c_str(), exact);
  return ok ? 0 : 1;
}

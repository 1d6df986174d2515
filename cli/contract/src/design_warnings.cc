#include "tausynth/contract/design_warnings.h"
#include "tausynth/sim/spectra.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Dense>

namespace tausynth::contract {

nlohmann::json DesignWarnings(const PlantConfig& plant, const synth::DesignResult& r, bool min_gamma,
                              const nlohmann::json& validation) {
  nlohmann::json w = nlohmann::json::array();
  const Eigen::MatrixXd& A = plant.dynamics.A;
  const Eigen::MatrixXd& D12 = plant.performance.D;
  const int m = static_cast<int>(plant.dynamics.B2.cols());
  if (min_gamma && D12.rows() > 0) {
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(D12);
    if (lu.rank() < m)
      w.push_back({{"code", "unbounded_gain_infimum"},
                   {"message", "D12 has rank " + std::to_string(lu.rank()) + " < " + std::to_string(m) +
                                   " inputs: the control effort is not weighted in z, so the infimum of gamma is "
                                   "approached only by unbounded gains; this gain is one point of that sequence"}});
  }
  if (validation.is_object() && validation.contains("delay_margin_s") && validation["delay_margin_s"].is_number()) {
    const double margin = validation["delay_margin_s"].get<double>();
    double omega = sim::SpectralRadius(A);
    if (!(omega > 0.0)) omega = A.size() ? A.norm() : 0.0;
    if (r.certified && std::isfinite(margin) && omega > 0.0 && margin * omega < 0.01) {
      char b[320];
      std::snprintf(b, sizeof b,
                    "the gain tolerates only %.3g ms of input delay (exact delay margin; the open loop's fastest "
                    "time scale 1/rho(A) is %.3g ms)%s",
                    1e3 * margin, omega > 0.0 ? 1e3 / omega : INFINITY,
                    r.tau_bar_s > 0.0 ? "" : ": a delay-free (brl) guarantee; design with theorem1 at a tau_bar to "
                                             "keep a delay margin");
      w.push_back({{"code", "low_delay_margin"}, {"message", b}});
    }
  }
  return w;
}

void PrintWarnings(const nlohmann::json& warnings, bool quiet) {
  if (quiet) return;
  for (const auto& x : warnings) std::fprintf(stderr, "tausynth: warning: %s\n", x["message"].get<std::string>().c_str());
}

}  // namespace tausynth::contract

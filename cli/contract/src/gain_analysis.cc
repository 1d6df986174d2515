// What a given gain does under delay (gain_analysis.h).

#include "tausynth/contract/gain_analysis.h"

#include <algorithm>
#include <cmath>

#include "tausynth/contract/common.h"
#include "tausynth/contract/output.h"
#include "tausynth/sim/characteristic_roots.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/hinf_norm.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::contract {
namespace {

nlohmann::json Complex(std::complex<double> z) { return {{"re", z.real()}, {"im", z.imag()}}; }

}  // namespace

nlohmann::json AnalyzeGainJson(const Config& config, const Eigen::MatrixXd& K, const GainAnalysisRequest& req) {
  const sim::DelayedPlant& g = req.plant ? *req.plant : config.plant.dynamics;
  const sim::PlantOutputs& performance = req.performance ? *req.performance : config.plant.performance;

  // The delay margin does not depend on the range; the range sets where intervals are listed.
  sim::DelayMarginOptions mo;
  mo.tau_max_s = 1.0;
  sim::DelayMarginResult margin = sim::ComputeDelayMargin(g, K, mo);
  double tau_max = req.tau_max_s;
  if (!(tau_max > 0)) {
    tau_max = 1.0;
    if (std::isfinite(margin.delay_margin_s) && margin.delay_margin_s > 0) tau_max = std::max(tau_max, 2.0 * margin.delay_margin_s);
    for (double t : req.tau_s) tau_max = std::max(tau_max, t);
  }
  if (tau_max != mo.tau_max_s) {
    mo.tau_max_s = tau_max;
    margin = sim::ComputeDelayMargin(g, K, mo);
  }

  std::vector<double> taus = req.tau_s;
  if (taus.empty()) {
    const double hi = std::isfinite(margin.delay_margin_s) && margin.delay_margin_s > 0 ? margin.delay_margin_s : tau_max;
    taus = Linspace(0.0, hi, req.points);
    if (taus.size() > 1) taus.back() = hi * 0.999;  // stay inside the stable interval
  }

  nlohmann::json j;
  j["K"] = MatrixToJson(K);
  j["tau_max_s"] = tau_max;
  j["delay_margin_s"] = std::isfinite(margin.delay_margin_s) ? nlohmann::json(margin.delay_margin_s) : nlohmann::json(nullptr);
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& iv : margin.stable_intervals_s) intervals.push_back({iv[0], iv[1]});
  j["stable_intervals_s"] = intervals;
  j["stable_at_zero"] = margin.stable_at_zero;
  j["unstable_roots_at_zero"] = margin.unstable_roots_at_zero;
  j["zero_frequency_root"] = margin.zero_frequency_root;
  nlohmann::json crossings = nlohmann::json::array();
  for (const auto& c : margin.crossings)
    crossings.push_back({{"tau_s", c.tau_s}, {"omega_rad_s", c.omega_rad_s}, {"k", c.k}, {"direction", c.direction}});
  j["crossings"] = crossings;
  j["margin_summary"] = {{"termination", sim::ToString(margin.summary.termination)},
                         {"message", margin.summary.message}};

  // Cross-check: the rightmost characteristic roots just below and above the margin.
  nlohmann::json poles = nlohmann::json::array();
  Eigen::MatrixXd Acl = g.A + g.B2 * K;
  Eigen::VectorXcd eig = sim::Eigenvalues(Acl);
  for (int i = 0; i < eig.size(); ++i) poles.push_back(Complex(eig[i]));
  j["closed_loop_poles_at_zero"] = poles;
  nlohmann::json ol = nlohmann::json::array();
  Eigen::VectorXcd eigA = sim::Eigenvalues(g.A);
  for (int i = 0; i < eigA.size(); ++i) ol.push_back(Complex(eigA[i]));
  j["open_loop_poles"] = ol;
  if (std::isfinite(margin.delay_margin_s) && margin.delay_margin_s > 0) {
    const double lo = 0.99 * margin.delay_margin_s, hi = 1.01 * margin.delay_margin_s;
    const auto rlo = sim::RightmostRoots(g, K, lo), rhi = sim::RightmostRoots(g, K, hi);
    j["roots_check"] = {{"tau_below_s", lo}, {"abscissa_below", rlo.spectral_abscissa},
                        {"tau_above_s", hi}, {"abscissa_above", rhi.spectral_abscissa},
                        {"agrees", rlo.spectral_abscissa < 0 && rhi.spectral_abscissa > 0}};
  }

  nlohmann::json hinf = nlohmann::json::array();
  const bool has_z = performance.q() > 0;
  for (double tau : taus) {
    nlohmann::json row = {{"tau_s", tau}};
    const bool stable = margin.IsStableAt(tau) || (tau == 0 && margin.stable_at_zero);
    row["stable"] = stable;
    if (stable && has_z) {
      // The one norm routine of every report (hinf_norm.h), with the crossing frequencies as hints.
      const sim::HinfNormResult h = sim::DelayedHinfNormAssumingStable(g, performance, K, tau, {},
                                                                        margin.crossing_frequencies_rad_s);
      row["norm"] = NumberOrNull(h.norm);
      row["peak_omega_rad_s"] = NumberOrNull(h.peak_omega_rad_s);
    } else {
      row["norm"] = nullptr;
    }
    hinf.push_back(row);
  }
  j["hinf"] = hinf;

  return j;
}

}  // namespace tausynth::contract

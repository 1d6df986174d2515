#include "reproduce_figures.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "command_support.h"
#include "tausynth/contract/common.h"
#include "tausynth/contract/output.h"
#include "tausynth/sim/monte_carlo.h"

namespace tausynth::cli {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The Monte Carlo's seed stream: level l of Figs. 10-12 draws from DrawSeed(DrawSeed(seed, 10), l).
constexpr uint64_t kFigureSeedStream = 10;
const char* const kQuantities[3] = {"accel", "susp_defl", "tyre_defl"};

// The largest grid delay up to which holds(k) is true for every grid point (NaN if not at 0).
template <class Holds>
double GridEnd(const std::vector<double>& tau, const Holds& holds) {
  double end = kNaN;
  for (size_t k = 0; k < tau.size(); ++k) {
    if (!holds(k)) break;
    end = tau[k];
  }
  return end;
}

}  // namespace

std::vector<FigureFile> ReproduceFigureFiles(bool with_frontier) {
  std::vector<FigureFile> f = {
      {2, "fig02_bump_acceleration_tau0.png", "bump response of the sprung-mass acceleration, tau = 0"},
      {3, "fig03_bump_suspension_deflection_tau0.png", "bump response of the suspension deflection, tau = 0"},
      {4, "fig04_bump_tyre_deflection_tau0.png", "bump response of the tyre deflection, tau = 0"},
      {5, "fig05_bump_acceleration_tau24.png", "bump response of the sprung-mass acceleration, tau = 24 ms"},
      {6, "fig06_bump_suspension_deflection_tau24.png", "bump response of the suspension deflection, tau = 24 ms"},
      {7, "fig07_bump_tyre_deflection_tau24.png", "bump response of the tyre deflection, tau = 24 ms"},
      {8, "fig08_rms_ratio_to_tau0.png", "J_i(tau)/J_i(0), i = 1, 2, 3, S_g(Omega0) = 256e-6 m^3"},
      {9, "fig09_rms_ratio_to_open_loop.png", "J_i(tau)/J_i0, i = 1, 2, 3, S_g(Omega0) = 256e-6 m^3"},
      {10, "fig10_rms_ratio_acceleration_roughness.png", "J_1(tau)/J_1(0) for the four roughness levels"},
      {11, "fig11_rms_ratio_suspension_deflection_roughness.png", "J_2(tau)/J_2(0) for the four roughness levels"},
      {12, "fig12_rms_ratio_tyre_deflection_roughness.png", "J_3(tau)/J_3(0) for the four roughness levels"},
  };
  if (with_frontier) f.push_back({0, "frontier_gamma_tau_bar.png", "smallest certified gamma against tau_bar (beyond the paper)"});
  return f;
}

RatioFigureFacts WriteRatioFigureData(const Config& config, const Eigen::MatrixXd& K, int runs, const std::string& dir,
                                      bool quiet) {
  const auto& g = config.plant.dynamics;
  const sim::PlantOutputs out = config.plant.physical.Select({0, 1, 2});
  const roads::HarmonicRoadParams road = HarmonicRoadFromConfig(config.road);
  RatioFigureFacts facts;
  facts.exact = sim::ComputeRatioObservations(g, out, K, road);

  // The exact curve on a 1 ms grid to 200 ms (NaN where the loop is unstable).
  std::vector<double> fine;
  for (int i = 0; i <= 200; ++i) fine.push_back(1e-3 * i);
  const sim::ExactRatioCurve exact = sim::ComputeExactRatioCurve(g, out, K, road, fine);
  {
    std::ostringstream csv;
    csv.precision(8);
    csv << "# Figs. 8-12, exact: RMS ratios of the steady state (independent of S_g(Omega0)); NaN: the loop is unstable\n"
        << "tau_s,accel_ratio0,susp_defl_ratio0,tyre_defl_ratio0,accel_ratio_open,susp_defl_ratio_open,tyre_defl_ratio_open\n";
    for (size_t k = 0; k < fine.size(); ++k) {
      csv << fine[k];
      for (int i = 0; i < 3; ++i) csv << "," << exact.ratio_to_zero(i, k);
      for (int i = 0; i < 3; ++i) csv << "," << exact.ratio_to_open(i, k);
      csv << "\n";
    }
    WriteFileAtomic(dir + "/rms_ratio_vs_tau.csv", csv.str());
  }

  // The Monte Carlo of Figs. 10-12: every 10 ms below the delay margin, from 0 to 140 ms.
  sim::MonteCarloRatioOptions mo;
  for (int i = 0; i <= 14; ++i)
    if (1e-2 * i < exact.delay_margin_s) mo.tau_s.push_back(1e-2 * i);
  mo.road = road;
  mo.monte_carlo.runs = runs;
  mo.monte_carlo.duration_s = config.road.duration_s;
  mo.monte_carlo.simulator.dt_s = config.simulation.dt_s;
  mo.monte_carlo.threads = config.simulation.threads;
  mo.monte_carlo.base_seed = sim::DrawSeed(config.simulation.seed, kFigureSeedStream);
  mo.progress = ProgressPrinter("Figs. 10-12 Monte Carlo", quiet);
  const sim::MonteCarloRatioCurves mc = sim::ComputeMonteCarloRatioCurves(g, out, K, mo);
  facts.mc_tau_s = mo.tau_s;
  facts.runs = runs;
  facts.duration_s = mo.monte_carlo.duration_s;
  facts.base_seed = mo.monte_carlo.base_seed;
  facts.mc_wall_s = mc.wall_s;
  const sim::ExactRatioCurve at_mc = sim::ComputeExactRatioCurve(g, out, K, road, mo.tau_s);
  std::ostringstream csv;
  csv.precision(8);
  csv << "# Figs. 10-12, Monte Carlo: " << runs << " draws of the road of Eq. (32) per level, T = " << facts.duration_s
      << " s from rest, dt = " << config.simulation.dt_s << " s; level l draws from DrawSeed(" << facts.base_seed
      << ", l), shared by its delays and its open loop. _se: standard error (delta method).\n"
      << "Sg0_m3,tau_s";
  for (const char* kind : {"ratio0", "ratio_open"})
    for (const char* q : kQuantities) csv << "," << q << "_" << kind << "," << q << "_" << kind << "_se";
  csv << "\n";
  for (const auto& lv : mc.levels) {
    for (size_t k = 0; k < mo.tau_s.size(); ++k) {
      csv << lv.Sg0_m3 << "," << mo.tau_s[k];
      for (int i = 0; i < 3; ++i) csv << "," << lv.ratio_to_zero(i, k) << "," << lv.ratio_to_zero_se(i, k);
      for (int i = 0; i < 3; ++i) csv << "," << lv.ratio_to_open(i, k) << "," << lv.ratio_to_open_se(i, k);
      csv << "\n";
      for (int i = 0; i < 3 && k > 0; ++i) {
        const double d = std::abs(lv.ratio_to_zero(i, k) - at_mc.ratio_to_zero(i, k));
        if (!std::isfinite(d) || d / at_mc.ratio_to_zero(i, k) <= facts.largest_mc_relative_difference) continue;
        facts.largest_mc_relative_difference = d / at_mc.ratio_to_zero(i, k);
        facts.largest_mc_difference_tau_s = mo.tau_s[k];
        const double se = lv.ratio_to_zero_se(i, k);
        facts.largest_mc_difference_in_se = se > 0 ? d / se : kNaN;
      }
    }
    if (std::abs(lv.Sg0_m3 - 256e-6) < 1e-12) {
      facts.mc_no_degradation_until_s = GridEnd(mo.tau_s, [&](size_t k) { return (lv.ratio_to_zero.col(k).array() <= 1.1).all(); });
      facts.mc_better_than_open_loop_until_s = GridEnd(mo.tau_s, [&](size_t k) { return (lv.ratio_to_open.col(k).array() < 1.0).all(); });
    }
  }
  WriteFileAtomic(dir + "/rms_ratio_monte_carlo.csv", csv.str());
  return facts;
}

}  // namespace tausynth::cli

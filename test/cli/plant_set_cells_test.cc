// A state-feedback gain over the sprung-mass interval ms in [0.8, 1.2] x 972.2 kg at tau_bar =
// 26 ms, certified cell by cell (problem_results.h: each cell with its own common functional at
// its corners, which proves the whole cell: problem_config.h, BuildPlantSet), against the true
// norm of sim at 50 masses inside. The gain is the one `design --min-gamma` finds for the
// interval (README, "Which controller for what").
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {
namespace {

Config Load(const std::string& toml) {
  const test_support::TestTempDir dir;
  const std::string path = dir.File("c.toml");
  std::ofstream(path) << toml;
  return LoadConfig(path);
}

TEST(PlantSetCells, MassIntervalGainCertifiedCellByCellAboveItsTrueNormEverywhere) {
  const Config c = Load(
      "[plant]\ntype = \"quarter_car\"\n[robust]\nms = { min = 777.76, max = 1166.64 }\ngrid = 3\ncells = 4\n"
      "[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.026\n");
  Eigen::MatrixXd K(1, 4);
  K << -98380.30341310133, -51928.19721716866, -35890.037357295645, -1429.5182064179228;
  synth::DesignResult design;
  design.controller = synth::Controller::State(K);
  design.K = K;
  // The target: certified over the whole interval at gamma within 3 % of the gain's true
  // worst case over it (at its corners and grid: ms = 1166.64 kg, 26 ms).
  const synth::WorstCase whole = synth::EvaluateWorstCase(BuildPlantSet(c), design.controller, 0.026);
  ASSERT_TRUE(std::isfinite(whole.norm));
  const double gamma = 1.03 * whole.norm;
  synth::DesignOptions o;
  nlohmann::json cells;
  const synth::DesignResult r = CertifyCells(c, "bessel_legendre", design, false, gamma, 0.026, o, &cells);
  ASSERT_EQ(cells.size(), 4u);
  for (const auto& cell : cells)
    std::printf("cell %s: certified %s, order %s\n", cell["index"].dump().c_str(), cell["certified"].dump().c_str(),
                cell["order"].dump().c_str());
  std::printf("gamma %.6g, true worst %.6g at %s\n", gamma, whole.norm, whole.label.c_str());
  ASSERT_TRUE(r.certified) << r.certificate_message;
  EXPECT_EQ(r.set_claim, "hull");
  EXPECT_DOUBLE_EQ(r.gamma, gamma);
  // The true norm below the certified gamma at 50 masses inside the interval.
  for (int i = 0; i < 50; ++i) {
    const double ms = 777.76 + (1166.64 - 777.76) * (i + 0.5) / 50.0;
    PlantConfig p = c.plant;
    p.quarter_car.ms_kg = ms;
    p.dynamics = sim::QuarterCarPlant(p.quarter_car);
    p.performance = sim::QuarterCarPerformance(p.quarter_car, p.alpha, p.beta);
    const synth::TrueNormFigures t = synth::EvaluateTrueNorm(ToSynthPlant(p), K, gamma, 0.026, 11);
    EXPECT_LT(t.max_norm, gamma) << "ms " << ms;
  }
}

}  // namespace
}  // namespace tausynth::contract

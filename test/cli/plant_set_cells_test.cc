// A plant set certified cell by cell (problem_results.h): the published Controller I over the
// sprung-mass interval ms in [0.8, 1.2] x 972.2 kg at tau_bar = 26 ms and gamma = 11, the box
// split into 2 cells, each with its own common functional at its corners (which proves the whole
// cell: problem_config.h, BuildPlantSet). Checked against the true norm of sim at 50 masses
// inside, and cell by cell from the stored matrices as `check` does. And the min-gamma design
// over an interval (DesignMinGammaOverCells): the gains designed at tau_bar and beyond, the
// smallest certified gamma kept, checked the same way.
#include <cmath>
#include <limits>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_report.h"
#include "../common/cli_run.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/contract/problem_results.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/synth/stored_design.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {
namespace {

Config Load(const std::string& toml) {
  const test_support::TestTempDir dir;
  const std::string path = dir.File("c.toml");
  std::ofstream(path) << toml;
  return LoadConfig(path);
}

TEST(PlantSetCells, ControllerIOverTheMassIntervalCertifiedCellByCellAboveItsTrueNorm) {
  const Config c = Load(
      "[plant]\ntype = \"quarter_car\"\n[robust]\nms = { min = 777.76, max = 1166.64 }\ngrid = 3\ncells = 2\n"
      "[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.026\n");
  const Eigen::MatrixXd K = sim::PaperControllerI();
  synth::DesignResult design;
  design.controller = synth::Controller::State(K);
  design.K = K;
  synth::DesignOptions o;
  o.order = 2;
  o.true_norm.max_order = 2;
  const double gamma = 11.0;
  nlohmann::json cells;
  const synth::DesignResult r = CertifyCells(c, "bessel_legendre", design, false, gamma, 0.026, o, &cells);
  ASSERT_EQ(cells.size(), 2u);
  ASSERT_TRUE(r.certified) << r.certificate_message;
  EXPECT_EQ(r.set_claim, "hull");
  EXPECT_DOUBLE_EQ(r.gamma, gamma);
  // Each cell's vertices are its two ends; the cells meet at the middle mass.
  EXPECT_EQ(cells[0]["robust"]["vertices"][1]["label"], "ms=972.2");
  EXPECT_EQ(cells[1]["robust"]["vertices"][0]["label"], "ms=972.2");
  // Each cell re-verified from its stored matrices alone.
  for (const auto& cell : cells) {
    synth::StoredDesign s;
    s.method = "bessel_legendre";
    s.plant = ToSynthPlant(c.plant);
    s.K = K;
    s.gamma = cell["gamma"].get<double>();
    s.tau_bar_s = 0.026;
    s.order = cell["order"].get<int>();
    s.breakpoints_s = cell["breakpoints_s"].get<std::vector<double>>();
    for (auto it = cell["certificate"].begin(); it != cell["certificate"].end(); ++it)
      s.matrices[it.key()] = MatrixFromJson(it.value(), it.key());
    s.vertices = VerticesFromJson(cell["robust"]["vertices"], "cells");
    s.set_claim = "hull";
    EXPECT_TRUE(synth::CheckStoredDesign(s, synth::CertificateOptions()).certified);
  }
  // `check` re-verifies the design file cell by cell and finds that the cells tile the box; a
  // file with a cell left out claims a box its certificates do not cover, and fails.
  {
    synth::DesignResult full = r;
    full.method = "bessel_legendre";
    full.tau_bar_s = 0.026;
    full.order = cells[0]["order"].get<int>();
    full.breakpoints_s = cells[0]["breakpoints_s"].get<std::vector<double>>();
    DesignReportOptions ro;
    ro.validate = false;
    ro.cells = cells;
    nlohmann::json file = MakeDesignReport(c, full, ro).file;
    const test_support::TestTempDir dir;
    std::ofstream(dir.File("d.json")) << file.dump();
    const test_support::CliResult ok = test_support::RunCli(dir, "check " + dir.File("d.json") + " -q");
    EXPECT_EQ(ok.code, 0) << ok.err;
    file["cells"].erase(file["cells"].begin());
    std::ofstream(dir.File("gap.json")) << file.dump();
    const test_support::CliResult gap = test_support::RunCli(dir, "check " + dir.File("gap.json") + " -q");
    EXPECT_EQ(gap.code, 1);
    EXPECT_NE(gap.out.find("do not cover the box"), std::string::npos) << gap.out;
  }
  // The true norm below the certified gamma at 50 masses inside the interval.
  double worst = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double ms = 777.76 + (1166.64 - 777.76) * (i + 0.5) / 50.0;
    PlantConfig p = c.plant;
    p.quarter_car.ms_kg = ms;
    p.dynamics = sim::QuarterCarPlant(p.quarter_car);
    p.performance = sim::QuarterCarPerformance(p.quarter_car, p.alpha, p.beta);
    const synth::TrueNormFigures t = synth::EvaluateTrueNorm(ToSynthPlant(p), K, gamma, 0.026, 11);
    EXPECT_LT(t.max_norm, gamma) << "ms " << ms;
    worst = std::max(worst, t.max_norm);
  }
  std::printf("gamma %.6g certified on 2 cells; true worst at 50 masses %.6g\n", gamma, worst);
}

// The true norm of the controller at 50 masses inside [lo, hi] at tau_bar: the largest.
double WorstAt50Masses(const Config& c, const synth::Controller& k, double lo, double hi, double gamma,
                       double tau_bar) {
  double worst = 0.0;
  for (int i = 0; i < 50; ++i) {
    const double ms = lo + (hi - lo) * (i + 0.5) / 50.0;
    PlantConfig p = c.plant;
    p.quarter_car.ms_kg = ms;
    p.dynamics = sim::QuarterCarPlant(p.quarter_car);
    p.performance = sim::QuarterCarPerformance(p.quarter_car, p.alpha, p.beta);
    const synth::TrueNormFigures t = synth::EvaluateTrueNorm(ToSynthPlant(p), k, NAN, tau_bar, 3);
    EXPECT_LT(t.max_norm, gamma) << "ms " << ms;
    worst = std::max(worst, t.max_norm);
  }
  return worst;
}

// Min gamma over a mass interval at tau_bar = 15 ms (order 1 and a short interval, for time):
// the gains designed at tau_bar x 1.0, 1.1, 1.2, each certified by cells at tau_bar; the result
// is the smallest certified gamma, says where its gain was designed, and holds at 50 masses.
TEST(PlantSetCells, MinGammaKeepsTheSmallestCertifiedGammaOfGainsDesignedAtAndBeyondTauBar) {
  const double lo = 950.0, hi = 1000.0, tau_bar = 0.015;
  const Config c = Load("[plant]\ntype = \"quarter_car\"\n[robust]\nms = { min = 950, max = 1000 }\ngrid = 2\n"
                        "max_cells = 2\n[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.015\n");
  synth::DesignOptions o;
  o.order = 1;
  o.true_norm.max_order = 1;
  o.true_norm.theorem1_start = false;
  o.true_norm.max_evaluations = 20;
  o.true_norm.max_refinements = 1;
  o.true_norm.tau_points = 3;
  o.true_norm.omega_grid_points = 50;
  o.random_starts = 0;
  nlohmann::json cells, gain_design;
  const synth::DesignResult r = DesignMinGammaOverCells(c, "bessel_legendre", tau_bar, o, &cells, &gain_design);
  ASSERT_TRUE(r.certified) << r.certificate_message;
  EXPECT_EQ(r.set_claim, "hull");
  EXPECT_DOUBLE_EQ(r.tau_bar_s, tau_bar);
  const nlohmann::json& cand = gain_design["candidates"];
  ASSERT_GE(cand.size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(cand[i]["design_tau_bar_s"].get<double>(), tau_bar * (1.0 + 0.1 * static_cast<double>(i)), 1e-12);
  // The kept gain: the smallest certified gamma of the candidates, designed where it says; no
  // candidate's certificate is below its own true worst case at tau_bar.
  double smallest = std::numeric_limits<double>::infinity(), at = NAN;
  for (const auto& k : cand) {
    if (!k["certified"].get<bool>()) continue;
    EXPECT_GE(k["gamma"].get<double>(), k["true_worst_case_norm"].get<double>());
    if (k["gamma"].get<double>() < smallest) {
      smallest = k["gamma"].get<double>();
      at = k["design_tau_bar_s"].get<double>();
    }
  }
  EXPECT_DOUBLE_EQ(r.gamma, smallest);
  EXPECT_DOUBLE_EQ(gain_design["design_tau_bar_s"].get<double>(), at);
  // Its worst case is at tau_bar's range and below gamma; gamma within 10 % of it at order 1.
  ASSERT_TRUE(r.worst_case.has_value());
  EXPECT_LE(r.worst_case->tau_s, tau_bar + 1e-12);
  EXPECT_LT(r.worst_case->norm, r.gamma);
  EXPECT_LT(r.gamma, 1.10 * r.worst_case->norm);
  // `check` re-verifies the file cell by cell.
  {
    DesignReportOptions ro;
    ro.validate = false;
    ro.cells = cells;
    ro.gain_design = gain_design;
    const nlohmann::json file = MakeDesignReport(c, r, ro).file;
    EXPECT_DOUBLE_EQ(file["robust"]["gain_design"]["design_tau_bar_s"].get<double>(), at);
    const test_support::TestTempDir dir;
    std::ofstream(dir.File("d.json")) << file.dump();
    const test_support::CliResult ok = test_support::RunCli(dir, "check " + dir.File("d.json") + " -q");
    EXPECT_EQ(ok.code, 0) << ok.err << ok.out;
  }
  const double worst = WorstAt50Masses(c, r.controller, lo, hi, r.gamma, tau_bar);
  std::printf("gamma %.6g certified on %zu cells, gain designed at %.4g s; true worst at 50 masses %.6g\n", r.gamma,
              cells.size(), at, worst);
}

}  // namespace
}  // namespace tausynth::contract

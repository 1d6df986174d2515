// A plant set certified cell by cell (problem_results.h): the published Controller I over the
// sprung-mass interval ms in [0.8, 1.2] x 972.2 kg at tau_bar = 26 ms and gamma = 11, the box
// split into 2 cells, each with its own common functional at its corners (which proves the whole
// cell: problem_config.h, BuildPlantSet). Checked against the true norm of sim at 50 masses
// inside, and cell by cell from the stored matrices as `check` does.
#include <cmath>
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

}  // namespace
}  // namespace tausynth::contract

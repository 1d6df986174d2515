// Tables 1–3 of the paper with the published Controller I gain: the exact expectation against
// the printed values, the full Monte Carlo (2400 runs of 100 s) against the exact expectation,
// and the step-size check of the default dt.

#include "paper_gains.h"
#include "tausynth/sim/paper_tables.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "../common/test_temp_dir.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using test::ControllerI;

std::string PrintedPath() { return std::string(TAUSYNTH_SOURCE_DIR) + "/data/paper/tables.csv"; }

class PaperTablesTest : public ::testing::Test {
 protected:
  QuarterCarParams qp;
  DelayedPlant g = QuarterCarPlant(qp);
  PlantOutputs o = QuarterCarOutputs(qp);
};

TEST_F(PaperTablesTest, LoadsPrintedTables) {
  const std::vector<TableCell> p = LoadPrintedTables(PrintedPath());
  ASSERT_EQ(p.size(), 36u);
  EXPECT_EQ(p[0].table, 1);
  EXPECT_EQ(p[0].quantity, "accel");
  EXPECT_DOUBLE_EQ(p[0].Sg0, 16e-6);
  EXPECT_DOUBLE_EQ(p[0].tau_s, 0.0);
  EXPECT_DOUBLE_EQ(p[0].open_loop, 0.17);
  EXPECT_DOUBLE_EQ(p[0].closed_loop, 0.09);
  EXPECT_NEAR(p[35].tau_s, 0.040, 1e-15);
  EXPECT_EQ(p[35].quantity, "tyre_defl");
  EXPECT_THROW(LoadPrintedTables(PrintedPath() + ".missing"), std::runtime_error);
  const test_support::TestTempDir dir;
  const std::string bad = dir.File("bad_tables.csv");
  {
    std::ofstream f(bad);
    f << "# comment\ntable,quantity,Sg0,tau_ms,open_loop,closed_loop\n1,accel,x,0,1,1\n";
  }
  EXPECT_THROW(LoadPrintedTables(bad), std::invalid_argument);
  std::remove(bad.c_str());
}

TEST_F(PaperTablesTest, ExactClosedLoopMatchesPrintAndOpenLoopWithinScatter) {
  PaperTablesOptions opt;  // kExact, the paper's grid
  const PaperTables t = ComputePaperTables(g, o, ControllerI(), opt);
  ASSERT_EQ(t.cells.size(), 36u);
  const std::vector<TableCell> printed = LoadPrintedTables(PrintedPath());
  std::vector<std::string> beyond;  // closed-loop cells more than 0.011 from print
  for (const TableCell& p : printed) {
    const TableCell* c = t.Find(p.table, p.Sg0, p.tau_s);
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->quantity, p.quantity);
    SCOPED_TRACE(p.quantity + " Sg0 = " + std::to_string(p.Sg0) + " tau = " + std::to_string(p.tau_s));
    // Printed to two decimals (±0.005), and the print runs 0.3–0.8% below the steady state
    // (its Monte Carlo includes the start-up transient; see the note below).
    EXPECT_NEAR(c->closed_loop, p.closed_loop, 0.005 + 0.008 * p.closed_loop);
    if (std::abs(c->closed_loop - p.closed_loop) > 0.011)
      beyond.push_back(p.quantity + "@" + std::to_string(static_cast<int>(std::lround(p.Sg0 * 1e6))) + "e-6," +
                       std::to_string(static_cast<int>(std::lround(p.tau_s * 1e3))) + "ms");
    // The printed open loop is the paper's Monte Carlo scatter around one passive value
    // (../shared/paper/NOTES.md item 3).
    EXPECT_NEAR(c->open_loop, p.open_loop, 0.07 * p.open_loop);
  }
  // 33 of the 36 closed-loop cells are within ±0.011 of print. The three exceptions are the
  // suspension deflections of the roughest road, 1.97 / 1.85 / 1.77 cm against 1.96 / 1.83 / 1.76
  // printed (+0.013, +0.015, +0.014): the 1024e-6 row is exactly twice the 256e-6 row, whose
  // values round to print, so the difference is the print's own 0.7% low bias doubled in absolute
  // terms. (A Monte Carlo over T = l/v0 = 5 s from rest, the T defined under Eq. 35, lands
  // within ±0.011 of these three.)
  const std::vector<std::string> known = {"susp_defl@1024e-6,0ms", "susp_defl@1024e-6,20ms", "susp_defl@1024e-6,40ms"};
  EXPECT_EQ(beyond, known);
  // The exact open loop does not depend on τ.
  EXPECT_DOUBLE_EQ(t.Find(1, 256e-6, 0.0)->open_loop, t.Find(1, 256e-6, 0.04)->open_loop);
  EXPECT_EQ(t.runs_total, 0);
}

TEST_F(PaperTablesTest, FullMonteCarloWithinOnePercentOfExact) {
  // The paper's experiment: 4 roughness x 3 delays x open/closed x 100 runs x 100 s = 2400 runs.
  PaperTablesOptions opt;
  const PaperTables exact = ComputePaperTables(g, o, ControllerI(), opt);
  opt.method = TableMethod::kMonteCarlo;
  int last = 0, total_seen = 0;
  opt.progress = [&](int done, int total) {
    EXPECT_GT(done, last);
    last = done;
    total_seen = total;
  };
  const PaperTables mc = ComputePaperTables(g, o, ControllerI(), opt);
  EXPECT_EQ(mc.runs_total, 2400);
  EXPECT_EQ(mc.runs_diverged, 0);
  EXPECT_EQ(last, 2400);
  EXPECT_EQ(total_seen, 2400);
  ASSERT_EQ(mc.cells.size(), exact.cells.size());
  for (size_t i = 0; i < mc.cells.size(); ++i) {
    const TableCell& m = mc.cells[i];
    const TableCell& e = exact.cells[i];
    SCOPED_TRACE(m.quantity + " Sg0 = " + std::to_string(m.Sg0) + " tau = " + std::to_string(m.tau_s));
    EXPECT_NEAR(m.closed_loop, e.closed_loop, 0.01 * e.closed_loop);
    EXPECT_NEAR(m.open_loop, e.open_loop, 0.01 * e.open_loop);
  }
  // Each combination draws its own roads: the Monte Carlo open loop scatters (slightly) with τ.
  EXPECT_NE(mc.Find(1, 256e-6, 0.0)->open_loop, mc.Find(1, 256e-6, 0.02)->open_loop);
}

TEST_F(PaperTablesTest, HalvingDefaultStepChangesRmsBelowOnePerMille) {
  PaperTablesOptions opt;
  opt.method = TableMethod::kMonteCarlo;
  opt.Sg0_m3 = {256e-6};
  opt.monte_carlo.runs = 4;
  const PaperTables a = ComputePaperTables(g, o, ControllerI(), opt);
  opt.monte_carlo.simulator.dt_s /= 2;
  const PaperTables b = ComputePaperTables(g, o, ControllerI(), opt);
  ASSERT_EQ(a.cells.size(), 9u);  // 3 quantities x 3 delays at one roughness
  ASSERT_EQ(b.cells.size(), a.cells.size());
  for (size_t i = 0; i < a.cells.size(); ++i) {
    EXPECT_NEAR(a.cells[i].closed_loop, b.cells[i].closed_loop, 1e-3 * b.cells[i].closed_loop);
    EXPECT_NEAR(a.cells[i].open_loop, b.cells[i].open_loop, 1e-3 * b.cells[i].open_loop);
  }
}

TEST_F(PaperTablesTest, InvalidArgumentsThrow) {
  PaperTablesOptions opt;
  opt.tau_s = {-0.01};
  EXPECT_THROW(ComputePaperTables(g, o, ControllerI(), opt), std::invalid_argument);
  opt = PaperTablesOptions{};
  EXPECT_THROW(ComputePaperTables(g, o.Select({0, 1}), ControllerI(), opt), std::invalid_argument);  // no tyre_defl
  EXPECT_EQ(TableMethodFromString(ToString(TableMethod::kMonteCarlo)), TableMethod::kMonteCarlo);
  EXPECT_THROW(TableMethodFromString("mc"), std::invalid_argument);
}

}  // namespace
}  // namespace tausynth::sim

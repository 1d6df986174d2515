// The exact finite-horizon expectation of Eqs. (33)–(35): against a closed form (first-order
// lag), against the steady state for long T, against the seeded Monte Carlo at the same T, and
// with T = l/v0 = 5 s against the printed Tables 1–3.

#include "paper_gains.h"
#include "tausynth/sim/finite_horizon_rms.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tausynth/sim/monte_carlo.h"
#include "tausynth/sim/paper_tables.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::sim {
namespace {

using test::ControllerI;

std::string PrintedPath() { return std::string(TAUSYNTH_SOURCE_DIR) + "/data/paper/tables.csv"; }

class FiniteHorizonRmsTest : public ::testing::Test {
 protected:
  QuarterCarParams qp;
  DelayedPlant g = QuarterCarPlant(qp);
  PlantOutputs o = QuarterCarOutputs(qp).Select({0, 1, 2});  // accel, susp_defl, tyre_defl
};

// ẋ = −x + w, y = x from rest, w = a cos(ωt + φ). The response to e^{jωt} is
// (e^{jωt} − e^{−t}) / (1 + jω), and E_φ[y²] = (a²/2) |that|², so
//   J(T) = a² / (2 (1 + ω²) T) · [T − 2 Re((1 − e^{(−1 + jω) T}) / (1 − jω)) + (1 − e^{−2T}) / 2].
TEST(FiniteHorizonRmsClosedForm, FirstOrderLagMatchesAnalyticExpectation) {
  DelayedPlant g;
  g.A = Eigen::MatrixXd::Constant(1, 1, -1.0);
  g.B1 = Eigen::MatrixXd::Constant(1, 1, 1.0);
  g.B2 = Eigen::MatrixXd::Zero(1, 1);
  PlantOutputs o;
  o.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  o.D = Eigen::MatrixXd::Zero(1, 1);
  o.E = Eigen::MatrixXd::Zero(1, 1);
  o.names = {"x"};
  o.units = {"1"};
  Eigen::VectorXd a(3), w(3);
  a << 1.0, 0.5, 2.0;
  w << 0.7, 3.0, 11.0;  // not harmonics of one period: the general (non-wrapped) path
  FiniteHorizonRmsOptions opt;
  opt.horizon_s = 3.0;
  opt.threads = 2;
  const FiniteHorizonRmsResult r = FiniteHorizonRms(g, o, Eigen::MatrixXd::Zero(1, 1), 0.0, a, w, opt);
  ASSERT_TRUE(r.IsUsable()) << r.BriefReport();
  const double T = opt.horizon_s;
  double expected = 0.0, steady = 0.0;
  for (int n = 0; n < 3; ++n) {
    const std::complex<double> jw(0.0, w(n));
    const double cross = std::real((1.0 - std::exp((-1.0 + jw) * T)) / (1.0 - jw));
    expected += a(n) * a(n) / (2.0 * (1.0 + w(n) * w(n)) * T) * (T - 2.0 * cross + 0.5 * (1.0 - std::exp(-2.0 * T)));
    steady += a(n) * a(n) / (2.0 * (1.0 + w(n) * w(n)));
  }
  // Integrator O(dt⁴); the trapezoidal rule on the transient O(dt²) ~ 1e-7 relative.
  EXPECT_NEAR(r.mean_square(0), expected, 1e-6 * expected);
  EXPECT_NEAR(r.steady_state.mean_square(0), steady, 1e-12 * steady);
  EXPECT_EQ(r.harmonics, 3);
  EXPECT_EQ(r.simulations, 6);
  EXPECT_EQ(r.diverged, 0);
  EXPECT_NEAR(r.horizon_s, T, 1e-12);
  // unit_mean_square rescales to the amplitudes.
  EXPECT_NEAR((r.unit_mean_square * a.cwiseAbs2())(0), r.mean_square(0), 1e-14 * r.mean_square(0));
}

TEST_F(FiniteHorizonRmsTest, LongHorizonConvergesToSteadyState) {
  // T = 100 s = 20 periods: the start-up transient is spread over 20 times more time than at 5 s.
  const double tau = 0.020;
  const FiniteHorizonRmsResult r100 = FiniteHorizonRms(g, o, ControllerI(), tau, roads::HarmonicRoadParams{}, 100.0);
  ASSERT_TRUE(r100.IsUsable()) << r100.BriefReport();
  const FiniteHorizonRmsResult r5 = FiniteHorizonRms(g, o, ControllerI(), tau, roads::HarmonicRoadParams{}, 5.0);
  ASSERT_TRUE(r5.IsUsable()) << r5.BriefReport();
  for (int i = 0; i < o.q(); ++i) {
    SCOPED_TRACE(o.names[i]);
    const double ss = r100.steady_state.rms(i);
    EXPECT_NEAR(r100.rms(i), ss, 2e-3 * ss);
    // The deficit is the transient's: 20 times smaller relative to the steady state at 100 s.
    EXPECT_LT(std::abs(r100.rms(i) - ss), std::abs(r5.rms(i) - ss));
    std::printf("%s: steady %.6g, T=100 s %.6g (%+.3f%%), T=5 s %.6g (%+.3f%%)\n", o.names[i].c_str(), ss,
                r100.rms(i), 100 * (r100.rms(i) / ss - 1), r5.rms(i), 100 * (r5.rms(i) / ss - 1));
  }
}

TEST_F(FiniteHorizonRmsTest, AgreesWithMonteCarloAtSameHorizon) {
  // 400 draws of T = 5 s from rest, closed loop at τ = 23.4 ms (not a whole number of steps) and
  // open loop (where the lightly damped passive mode puts the 5 s value ~3 % ABOVE steady state).
  const roads::HarmonicRoadParams road;
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(1, 4);
  for (int loop = 0; loop < 2; ++loop) {
    const Eigen::MatrixXd& K = loop == 0 ? K0 : ControllerI();
    const double tau = loop == 0 ? 0.0 : 0.0234;
    SCOPED_TRACE(loop == 0 ? "open loop" : "closed loop");
    FiniteHorizonRmsOptions fo;
    fo.horizon_s = 5.0;
    const FiniteHorizonRmsResult f = FiniteHorizonRms(g, o, K, tau, road, fo);
    ASSERT_TRUE(f.IsUsable()) << f.BriefReport();
    MonteCarloOptions mo;
    mo.runs = 400;
    mo.duration_s = 5.0;
    mo.base_seed = 777 + loop;
    const MonteCarloSummary mc = RunMonteCarlo(g, o, K, tau, road, mo);
    ASSERT_TRUE(mc.IsUsable()) << mc.BriefReport();
    for (int i = 0; i < o.q(); ++i) {
      SCOPED_TRACE(o.names[i]);
      const double se = mc.mean_square_std(i) / std::sqrt(static_cast<double>(mc.completed));
      ASSERT_GT(se, 0.0);
      EXPECT_NEAR(mc.mean_square(i), f.mean_square(i), 3.0 * se);
      // The Monte Carlo resolves the transient: in closed loop the steady state lies 7–14 σ off.
      if (loop == 1) EXPECT_GT(std::abs(f.steady_state.mean_square(i) - mc.mean_square(i)), 3.0 * se);
      std::printf("%s %s: exact %.6g (steady %.6g), monte carlo %.6g, (mc - exact)/se = %+.2f, "
                  "(steady - exact)/se = %+.2f\n",
                  loop == 0 ? "open" : "closed", o.names[i].c_str(), f.mean_square(i),
                  f.steady_state.mean_square(i), mc.mean_square(i), (mc.mean_square(i) - f.mean_square(i)) / se,
                  (f.steady_state.mean_square(i) - f.mean_square(i)) / se);
    }
  }
}

TEST_F(FiniteHorizonRmsTest, ResultIndependentOfThreadCountAndOfWrapping) {
  roads::HarmonicRoadParams road;
  road.harmonics = 20;
  FiniteHorizonRmsOptions fo;
  fo.horizon_s = 2.0;
  fo.threads = 1;
  const FiniteHorizonRmsResult one = FiniteHorizonRms(g, o, ControllerI(), 0.013, road, fo);
  fo.threads = 2;
  const FiniteHorizonRmsResult two = FiniteHorizonRms(g, o, ControllerI(), 0.013, road, fo);
  fo.threads = 5;
  const FiniteHorizonRmsResult five = FiniteHorizonRms(g, o, ControllerI(), 0.013, road, fo);
  ASSERT_TRUE(one.IsUsable());
  EXPECT_EQ(one.threads_used, 1);
  EXPECT_EQ(two.threads_used, 2);
  for (int i = 0; i < o.q(); ++i) {
    EXPECT_EQ(one.mean_square(i), two.mean_square(i));
    EXPECT_EQ(one.mean_square(i), five.mean_square(i));
  }
  // The road form wraps one period of samples; the general form samples [0, T] directly.
  const Eigen::VectorXd w = roads::HarmonicFrequencies(road);
  const Eigen::VectorXd a = roads::HarmonicAmplitudes(road).cwiseProduct(w);
  const FiniteHorizonRmsResult gen = FiniteHorizonRms(g, o, ControllerI(), 0.013, a, w, fo);
  ASSERT_TRUE(gen.IsUsable());
  for (int i = 0; i < o.q(); ++i) {
    EXPECT_NEAR(gen.mean_square(i), one.mean_square(i), 1e-9 * one.mean_square(i));
    EXPECT_NEAR(gen.steady_state.mean_square(i), one.steady_state.mean_square(i),
                1e-12 * one.steady_state.mean_square(i));
  }
}

TEST_F(FiniteHorizonRmsTest, PeriodHorizonReproducesPrintedTables) {
  // T = l/v0 = 5 s: "the temporal measurement period" defined under Eq. (35).
  PaperTablesOptions opt;
  opt.method = TableMethod::kExactFiniteHorizon;
  opt.horizon_s = 5.0;
  const PaperTables t = ComputePaperTables(g, QuarterCarOutputs(qp), ControllerI(), opt);
  ASSERT_EQ(t.cells.size(), 36u);
  EXPECT_EQ(t.method, TableMethod::kExactFiniteHorizon);
  EXPECT_EQ(t.runs_total, 4 * 2 * 200);  // open loop once, closed loop once per τ
  EXPECT_EQ(t.runs_diverged, 0);
  const std::vector<TableCell> printed = LoadPrintedTables(PrintedPath());
  ASSERT_EQ(printed.size(), 36u);
  double max_closed = 0.0, max_open_rel = 0.0;
  for (const TableCell& p : printed) {
    const TableCell* c = t.Find(p.table, p.Sg0, p.tau_s);
    ASSERT_NE(c, nullptr);
    SCOPED_TRACE(p.quantity + " Sg0 = " + std::to_string(p.Sg0) + " tau = " + std::to_string(p.tau_s));
    EXPECT_EQ(c->quantity, p.quantity);
    EXPECT_NEAR(c->closed_loop, p.closed_loop, 0.011);
    // The printed open loop scatters around one passive value (../shared/paper/NOTES.md item 3).
    EXPECT_NEAR(c->open_loop, p.open_loop, 0.07 * p.open_loop);
    max_closed = std::max(max_closed, std::abs(c->closed_loop - p.closed_loop));
    max_open_rel = std::max(max_open_rel, std::abs(c->open_loop / p.open_loop - 1.0));
    std::printf("%-9s %6.0fe-6 %2.0f ms  open %.4f (print %.2f, %+5.1f%%)  closed %.4f (print %.2f, %+.4f)\n",
                p.quantity.c_str(), p.Sg0 * 1e6, p.tau_s * 1e3, c->open_loop, p.open_loop,
                100 * (c->open_loop / p.open_loop - 1), c->closed_loop, p.closed_loop, c->closed_loop - p.closed_loop);
  }
  std::printf("max |closed - print| = %.4f, max |open/print - 1| = %.2f%%\n", max_closed, 100 * max_open_rel);
  EXPECT_EQ(TableMethodFromString(ToString(TableMethod::kExactFiniteHorizon)), TableMethod::kExactFiniteHorizon);
  EXPECT_EQ(ToString(TableMethod::kExactFiniteHorizon), "exact_finite");
}

TEST_F(FiniteHorizonRmsTest, LongHorizonTablesApproachSteadyStateTables) {
  // T = 100 s (Section 5.2's stated T; horizon_s = 0 takes monte_carlo.duration_s = 100 s): the
  // tables approach the steady-state ones, whose three roughest-road suspension-deflection cells
  // lie 0.013–0.015 above print.
  PaperTablesOptions opt;
  const PaperTables ss = ComputePaperTables(g, QuarterCarOutputs(qp), ControllerI(), opt);
  opt.method = TableMethod::kExactFiniteHorizon;
  const PaperTables t = ComputePaperTables(g, QuarterCarOutputs(qp), ControllerI(), opt);
  ASSERT_EQ(t.cells.size(), ss.cells.size());
  const std::vector<TableCell> printed = LoadPrintedTables(PrintedPath());
  double max_closed = 0.0;
  for (size_t i = 0; i < t.cells.size(); ++i) {
    const TableCell& c = t.cells[i];
    const TableCell& e = ss.cells[i];
    SCOPED_TRACE(c.quantity + " Sg0 = " + std::to_string(c.Sg0) + " tau = " + std::to_string(c.tau_s));
    EXPECT_NEAR(c.closed_loop, e.closed_loop, 2e-3 * e.closed_loop);
    // The passive loop's lightly damped sprung-mass mode (ζ ≈ 0.09) rings after the start: its
    // free response adds energy, +0.16 to +0.33 % at 100 s (measured), so a looser bound.
    EXPECT_NEAR(c.open_loop, e.open_loop, 5e-3 * e.open_loop);
    EXPECT_GT(c.open_loop, e.open_loop);
    EXPECT_LT(c.closed_loop, e.closed_loop);  // the transient only removes energy here
    if (c.tau_s == 0.0)
      std::printf("%-9s %6.0fe-6  open %.4f (%+.3f%%)  closed %.4f (%+.3f%%) (T = 100 s vs steady state)\n",
                  c.quantity.c_str(), c.Sg0 * 1e6, c.open_loop, 100 * (c.open_loop / e.open_loop - 1), c.closed_loop,
                  100 * (c.closed_loop / e.closed_loop - 1));
    const TableCell* p = nullptr;
    for (const TableCell& q : printed)
      if (q.table == c.table && std::abs(q.Sg0 - c.Sg0) < 1e-12 && std::abs(q.tau_s - c.tau_s) < 1e-9) p = &q;
    ASSERT_NE(p, nullptr);
    max_closed = std::max(max_closed, std::abs(c.closed_loop - p->closed_loop));
  }
  std::printf("T = 100 s: max |closed - print| = %.4f\n", max_closed);
  EXPECT_GT(max_closed, 0.011);  // at T = 100 s the print is NOT reproduced to ±0.011
}

TEST_F(FiniteHorizonRmsTest, InvalidArgumentsThrow) {
  const roads::HarmonicRoadParams road;
  FiniteHorizonRmsOptions fo;
  fo.horizon_s = 0.0;
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), 0.0, road, fo), std::invalid_argument);
  fo = FiniteHorizonRmsOptions{};
  fo.threads = -1;
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), 0.0, road, fo), std::invalid_argument);
  fo = FiniteHorizonRmsOptions{};
  fo.disturbance_index = 1;  // p = 1
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), 0.0, road, fo), std::invalid_argument);
  fo = FiniteHorizonRmsOptions{};
  fo.simulator.dt_s = -1.0;
  std::string why;
  EXPECT_FALSE(fo.IsValid(&why));
  EXPECT_NE(why.find("dt_s"), std::string::npos) << why;
  fo = FiniteHorizonRmsOptions{};
  EXPECT_TRUE(fo.IsValid(&why));
  EXPECT_THROW(FiniteHorizonRms(g, o, Eigen::MatrixXd::Zero(1, 3), 0.0, road, fo), std::invalid_argument);
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), -0.01, road, fo), std::invalid_argument);
  Eigen::VectorXd a(2), w(1);
  a << 1, 2;
  w << 1;
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), 0.0, a, w, fo), std::invalid_argument);
  Eigen::VectorXd w2(2);
  w2 << 1, -1;
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), 0.0, a, w2, fo), std::invalid_argument);
  roads::HarmonicRoadParams bad = road;
  bad.harmonics = 0;
  EXPECT_THROW(FiniteHorizonRms(g, o, ControllerI(), 0.0, bad, fo), std::invalid_argument);
  PaperTablesOptions po;
  po.method = TableMethod::kExactFiniteHorizon;
  po.horizon_s = -1.0;
  EXPECT_FALSE(po.IsValid(&why));
  EXPECT_NE(why.find("horizon_s"), std::string::npos) << why;
  for (FiniteHorizonTermination t : {FiniteHorizonTermination::kNotRun, FiniteHorizonTermination::kCompleted,
                                     FiniteHorizonTermination::kDiverged})
    EXPECT_EQ(FiniteHorizonTerminationFromString(ToString(t)), t);
  EXPECT_THROW(FiniteHorizonTerminationFromString("done"), std::invalid_argument);
}

TEST_F(FiniteHorizonRmsTest, UnstableLoopDivergenceIsAStatus) {
  // A positive gain on the suspension velocity destabilises the loop; a tight bound trips quickly.
  roads::HarmonicRoadParams road;
  road.harmonics = 4;
  FiniteHorizonRmsOptions fo;
  fo.horizon_s = 5.0;
  fo.simulator.divergence_bound = 1.0;
  Eigen::MatrixXd K(1, 4);
  K << 0, 0, 1e6, -1e6;
  const FiniteHorizonRmsResult r = FiniteHorizonRms(g, o, K, 0.02, road, fo);
  EXPECT_EQ(r.termination, FiniteHorizonTermination::kDiverged);
  EXPECT_FALSE(r.IsUsable());
  EXPECT_GT(r.diverged, 0);
  EXPECT_TRUE(std::isnan(r.mean_square(0)));
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace tausynth::sim

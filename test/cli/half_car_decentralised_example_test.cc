// data/examples/half_car_decentralised.toml: decentralised static output feedback on the half car
// (u_f from the front suspension deflection, u_r from the rear one: a diagonal F, the structure
// mask's zeros held exactly), designed by bessel_legendre and certified. The example's own design
// takes minutes (README, "Which controller for what"); here the same config at a cheaper point
// (order 2, no Theorem 1 start, a shorter tau_bar), written as `design` writes it, re-verified by
// `tausynth check`, and its controller's true worst-case norm on [0, tau_bar] from sim's exact
// norm (true_norm.h) below the certified gamma.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_report.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {
namespace {

constexpr double kTauBar = 0.010;  // s
constexpr double kGamma = 11.0;

TEST(HalfCarDecentralisedExample, DiagonalStaticOutputFeedbackCertifiedZerosExactAndAboveItsTrueNorm) {
  const std::string path = std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/half_car_decentralised.toml";
  const Config c = LoadConfig(path);
  // The file: y = [d_sf, d_sr] (states 1 and 2 of x), F 2 x 2 with a diagonal mask.
  ASSERT_EQ(c.controller.spec.type, synth::ControllerType::kStaticOutput);
  const Eigen::MatrixXd C2 = ToSynthPlant(c.plant).C2;
  ASSERT_EQ(C2.rows(), 2);
  ASSERT_EQ(C2.cols(), 8);
  EXPECT_EQ(C2(0, 0), 1.0);
  EXPECT_EQ(C2(1, 1), 1.0);
  EXPECT_DOUBLE_EQ(C2.cwiseAbs().sum(), 2.0);
  ASSERT_EQ(c.controller.spec.mask.rows(), 2);
  EXPECT_EQ(c.controller.spec.mask(0, 1), 0.0);
  EXPECT_EQ(c.controller.spec.mask(1, 0), 0.0);

  synth::DesignOptions o;
  o.order = 2;
  o.true_norm.max_order = 2;
  o.true_norm.theorem1_start = false;
  o.random_starts = 0;
  o.pieces = 2;
  o.true_norm.max_evaluations = 60;
  o.true_norm.max_refinements = 2;
  o.true_norm.omega_grid_points = 100;
  const synth::Problem problem = ProblemOf(c);
  const synth::DesignResult r = synth::Design(problem, "bessel_legendre", kGamma, kTauBar, o);
  ASSERT_TRUE(r.certified) << r.certificate_message << "; " << r.summary.message;
  ASSERT_EQ(r.controller.type, synth::ControllerType::kStaticOutput);
  // The true-norm optimum cancels the suspension springs (F11 -> ks: a closed-loop pole -> 0),
  // where no certificate holds; the design keeps a point towards its start and says so.
  EXPECT_NE(r.summary.message.find("did not certify: kept the point"), std::string::npos) << r.summary.message;

  DesignReportOptions ro;
  ro.validate = false;
  const nlohmann::json file = MakeDesignReport(c, r, ro).file;
  const test_support::TestTempDir dir;
  std::ofstream(dir.File("d.json")) << file.dump();
  // The stored F: the off-diagonal entries exactly 0, the diagonal ones acting.
  const nlohmann::json& F = file["controller"]["matrices"]["F"];
  ASSERT_EQ(F.size(), 2u);
  EXPECT_EQ(F[0][1].get<double>(), 0.0);
  EXPECT_EQ(F[1][0].get<double>(), 0.0);
  EXPECT_NE(F[0][0].get<double>(), 0.0);
  EXPECT_NE(F[1][1].get<double>(), 0.0);
  EXPECT_TRUE(file["certified"].get<bool>());
  const test_support::CliResult check = test_support::RunCli(dir, "check " + dir.File("d.json") + " -q");
  EXPECT_EQ(check.code, 0) << check.err << check.out;

  // sim's exact worst-case norm of the closed loop over [0, tau_bar] (41 delays, refined).
  const synth::TrueNormFigures t = synth::EvaluateTrueNorm(ToSynthPlant(c.plant), r.controller, kGamma, kTauBar, 41);
  EXPECT_LE(t.max_norm, r.gamma);
  // A decentralised pair of deflection feedbacks does better than the open loop (15.18).
  EXPECT_LT(t.max_norm, 15.0);
  std::printf("F diag [%.6g, %.6g], certified gamma %.6g at %.3g s, true worst-case norm %.6g at tau %.4g s\n",
              F[0][0].get<double>(), F[1][1].get<double>(), r.gamma, kTauBar, t.max_norm, t.tau_at_max_s);
}

}  // namespace
}  // namespace tausynth::contract

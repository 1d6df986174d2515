// The reports of a gain agree with one another and with what the simulator can resolve:
//  - design and analyze report the same H-inf norm for the same gain at tau = 0, and a design
//    reports one max norm (validation and true figures alike);
//  - the half car's BRL min-gamma design (K ~ 1e10, a closed-loop pole near 1.6e7 rad/s) is
//    validated, not called a bug; its bump run at tau = 0 completes (exact steps), and at a
//    delay where the loop is unstable simulate still says so.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::RunCli;
using tausynth::test_support::Slurp;
using tausynth::test_support::TestTempDir;

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

TEST(ReportedNormCli, DesignAndAnalyzeReportTheSameNormAtZeroDelay) {
  const TestTempDir dir;
  const std::string cfg = kSrc + "/data/quarter_car.toml", out = dir.File("brl.json");
  const CliResult d = RunCli(dir, "design -c " + cfg + " --method brl --gamma 11 -q --json -o " + out);
  ASSERT_EQ(d.code, 0) << d.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  ASSERT_EQ(j["validation"]["hinf"].size(), 1u);
  const double design_norm = j["validation"]["hinf"][0]["norm"].get<double>();
  // One max norm in the design: the validation's and the true figures' are the same number.
  EXPECT_EQ(j["validation"]["max_hinf_norm"].get<double>(), design_norm);
  ASSERT_TRUE(j["conservatism"].is_object()) << j["conservatism"].dump();
  EXPECT_NEAR(j["conservatism"]["true_max_hinf_norm"].get<double>(), design_norm, 1e-12 * design_norm);

  const CliResult a = RunCli(dir, "analyze -c " + cfg + " --gain-file " + out + " --tau 0 --json -q");
  ASSERT_EQ(a.code, 0) << a.err;
  const nlohmann::json aj = nlohmann::json::parse(a.out);
  ASSERT_EQ(aj["hinf"].size(), 1u);
  const double analyze_norm = aj["hinf"][0]["norm"].get<double>();
  std::printf("design %.12g at %.9g rad/s, analyze %.12g at %.9g rad/s\n", design_norm,
              j["validation"]["hinf"][0]["peak_omega_rad_s"].get<double>(), analyze_norm,
              aj["hinf"][0]["peak_omega_rad_s"].get<double>());
  EXPECT_NEAR(analyze_norm, design_norm, 1e-12 * design_norm);
}

TEST(ReportedNormCli, HalfCarBrlMinGammaDesignIsValidatedNotABug) {
  const TestTempDir dir;
  const std::string cfg = kSrc + "/data/examples/half_car.toml", out = dir.File("brl.json");
  const CliResult d = RunCli(dir, "design -c " + cfg + " --method brl --min-gamma -q --json -o " + out);
  EXPECT_EQ(d.err.find("BUG"), std::string::npos) << d.err;
  ASSERT_EQ(d.code, 0) << d.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  ASSERT_TRUE(j["certified"].get<bool>());
  const nlohmann::json& v = j["validation"];
  EXPECT_TRUE(v["agrees_with_certificate"].get<bool>()) << v.dump(1);
  // The loop is far faster than the 1 ms step, and the bump run steps it exactly.
  EXPECT_GT(v["bump"]["fastest_rate_per_s"].get<double>() * v["bump"]["dt_s"].get<double>(), 1.0) << v["bump"].dump();
  EXPECT_EQ(v["bump"]["integrator"], "exponential");
  EXPECT_EQ(v["bump"]["termination"], "completed");
  EXPECT_TRUE(v["bump"]["resolved"].get<bool>());
  EXPECT_TRUE(v["passed"].get<bool>()) << v.dump(1);

  // simulate at tau = 0: a stable loop completes (exit 0), with the integrator named.
  const CliResult s0 =
      RunCli(dir, "simulate -c " + cfg + " --gain-file " + out + " --road bump --tau 0 --json -o " + dir.File("b0.csv"));
  ASSERT_EQ(s0.code, 0) << s0.err << s0.out;
  const nlohmann::json sj = nlohmann::json::parse(s0.out);
  EXPECT_EQ(sj["termination"], "completed");
  EXPECT_EQ(sj["integrator"], "exponential");
  EXPECT_TRUE(sj["stable"].get<bool>());
  // At tau = 1 ms the same gain is unstable (its delay margin is far below): exit 1, not 4.
  const CliResult s1 = RunCli(dir, "simulate -c " + cfg + " --gain-file " + out +
                                       " --road bump --tau 0.001 --json -o " + dir.File("b1.csv"));
  EXPECT_EQ(s1.code, 1) << s1.err << s1.out;
  const nlohmann::json s1j = nlohmann::json::parse(s1.out);
  EXPECT_FALSE(s1j["stable"].get<bool>());
  EXPECT_NE(s1j["termination"], "completed");
  EXPECT_NE(s1j["termination"], "unresolved");
}

TEST(ReportedNormCli, SimulateSaysUnresolvedWithItsOwnExitCode) {
  // A stable loop with a delay that the step cannot resolve: x' = -1e5 x - 1e3 x(t - tau) + w,
  // stable for every delay, at dt = 1 ms (dt times its fastest rate 1e5).
  const TestTempDir dir;
  const std::string cfg = dir.File("stiff.toml");
  tausynth::test_support::WriteText(cfg,
                                    "[plant]\n"
                                    "type = \"matrices\"\n"
                                    "A = [[-100000.0]]\n"
                                    "B1 = [[1.0]]\n"
                                    "B2 = [[1.0]]\n"
                                    "C1 = [[1.0]]\n"
                                    "D12 = [[0.0]]\n"
                                    "[gain]\n"
                                    "K = [[-1000.0]]\n");
  const CliResult r = RunCli(dir, "simulate -c " + cfg + " --road bump --tau 0.002 --json -o " + dir.File("s.csv"));
  ASSERT_EQ(r.code, 4) << r.err << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["termination"], "unresolved");
  EXPECT_EQ(j["integrator"], "rk4");
  EXPECT_NEAR(j["rk4_step_limit_s"].get<double>(), 1.0 / 1.01e5, 1e-12);  // 1 / max |eig(A + B2 K)|
  // A step that resolves it completes.
  const CliResult fine = RunCli(dir, "simulate -c " + cfg + " --road bump --tau 0.002 --dt 5e-6 --t-end 0.2 --json -o " +
                                         dir.File("f.csv"));
  EXPECT_EQ(fine.code, 0) << fine.err << fine.out;
}

}  // namespace

// Unstable loops through the command line: rms and tables give "unstable" (null values, exit 1)
// where the loop has no steady state, and simulate reports a diverging run in its termination
// and exit code. The gains are the paper's: Controller I (delay margin 149 ms) and Controller II
// (23.7 ms), on the quarter car.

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

const std::string kData = std::string(TAUSYNTH_SOURCE_DIR) + "/data/";

TEST(UnstableLoopCli, RmsBeyondTheMarginIsUnstableWithNullValuesAndExit1) {
  const TestTempDir dir;
  const std::string out = dir.File("rms.json");
  const CliResult r = RunCli(dir, "rms -c " + kData + "quarter_car.toml --tau 0.1,0.2 -q -o " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  ASSERT_EQ(j["results"].size(), 2u);
  const auto& ok = j["results"][0];
  EXPECT_TRUE(ok["stable"].get<bool>());
  EXPECT_TRUE(ok["finite"].get<bool>());
  EXPECT_GT(ok["closed_loop"]["accel"].get<double>(), 0.0);
  EXPECT_LT(ok["spectral_abscissa"].get<double>(), 0.0);
  const auto& bad = j["results"][1];
  EXPECT_FALSE(bad["stable"].get<bool>());
  EXPECT_FALSE(bad["finite"].get<bool>());
  for (const char* k : {"accel", "susp_defl", "tyre_defl", "force"}) EXPECT_TRUE(bad["closed_loop"][k].is_null()) << k;
  EXPECT_GT(bad["spectral_abscissa"].get<double>(), 0.5);
  EXPECT_NEAR(bad["delay_margin_s"].get<double>(), 0.149, 0.001);
  // The text says so too.
  const CliResult t = RunCli(dir, "rms -c " + kData + "quarter_car.toml --tau 0.2");
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.out.find("unstable"), std::string::npos) << t.out;
  // Within the margin: exit 0.
  EXPECT_EQ(RunCli(dir, "rms -c " + kData + "quarter_car.toml --tau 0,0.1 -q").code, 0);
}

// An unstable plant's open loop has no RMS: x' = x + u (data/examples/scalar_unstable.toml)
// gives null open-loop values and "open_loop_stable": false, and the text says "unstable"
// instead of printing nan; the stabilised closed loop (K = −2, margin 0.605 s) is reported and
// the exit code is its own (0).
TEST(UnstableLoopCli, RmsOfAnUnstablePlantHasNoOpenLoopValue) {
  const TestTempDir dir;
  const std::string out = dir.File("rms.json");
  const CliResult r = RunCli(dir, "rms -c " + kData + "examples/scalar_unstable.toml --method exact --tau 0.01 -q -o " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  EXPECT_FALSE(j["open_loop_stable"].get<bool>());
  for (const auto& [k, v] : j["open_loop"].items()) EXPECT_TRUE(v.is_null()) << k;
  EXPECT_TRUE(j["results"][0]["stable"].get<bool>());
  const CliResult t = RunCli(dir, "rms -c " + kData + "examples/scalar_unstable.toml --method exact --tau 0.01");
  EXPECT_NE(t.out.find("open loop  unstable (rightmost root +1 1/s)"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("nan"), std::string::npos) << t.out;
  // The quarter car's open loop is stable and has values.
  const std::string q = dir.File("q.json");
  ASSERT_EQ(RunCli(dir, "rms -c " + kData + "quarter_car.toml --tau 0 -q -o " + q).code, 0);
  const nlohmann::json jq = nlohmann::json::parse(Slurp(q));
  EXPECT_TRUE(jq["open_loop_stable"].get<bool>());
  EXPECT_GT(jq["open_loop"]["accel"].get<double>(), 0.0);
}

TEST(UnstableLoopCli, MonteCarloRmsBeyondTheMarginIsUnstableToo) {
  const TestTempDir dir;
  const std::string out = dir.File("mc.json");
  const CliResult r =
      RunCli(dir, "rms -c " + kData + "quarter_car.toml --tau 0.2 --method monte_carlo --runs 2 --threads 1 -q -o " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  EXPECT_FALSE(j["results"][0]["stable"].get<bool>());
  EXPECT_TRUE(j["results"][0]["closed_loop"]["accel"].is_null());
}

TEST(UnstableLoopCli, TablesWithControllerIIMarkThe40msCellsUnstable) {
  const TestTempDir dir;
  const std::string out = dir.File("tables.json");
  const CliResult r = RunCli(dir, "tables -c " + kData + "controller_II.toml -q -o " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  EXPECT_EQ(j["unstable_cells"].get<int>(), 12);  // 3 tables x 4 roughness values at 40 ms
  for (const auto& c : j["cells"]) {
    const bool beyond = c["tau_s"].get<double>() > 0.03;
    EXPECT_EQ(c["closed_loop_status"].get<std::string>(), beyond ? "unstable" : "stable");
    EXPECT_EQ(c["closed_loop"].is_null(), beyond);
    EXPECT_EQ(c["open_loop_status"].get<std::string>(), "stable");
  }
  EXPECT_TRUE(j["max_abs_closed_loop_difference"].is_number());
  const CliResult t = RunCli(dir, "tables -c " + kData + "controller_II.toml");
  EXPECT_NE(t.out.find("unstable"), std::string::npos);
  // Controller I is stable at every delay of the tables.
  EXPECT_EQ(RunCli(dir, "tables -c " + kData + "quarter_car.toml -q").code, 0);
}

TEST(UnstableLoopCli, SimulateReportsADivergingRun) {
  const TestTempDir dir;
  struct Case { const char* tau; const char* t_end; const char* termination; int code; };
  for (const Case c : {Case{"0.02", "3", "completed", 0}, Case{"0.024", "3", "diverging", 1},
                       Case{"0.1", "3", "diverging", 1}, Case{"0.1", "30", "diverging", 1}}) {
    const std::string csv = dir.File("bump.csv");
    const CliResult r = RunCli(dir, std::string("simulate -c ") + kData + "controller_II.toml --road bump --tau " + c.tau +
                                        " --t-end " + c.t_end + " --json -o " + csv);
    EXPECT_EQ(r.code, c.code) << c.tau << " " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    // A run that overflowed the simulator's bound is "diverged"; one that reached the end with a
    // root in the right half-plane is "diverging". Either is a negative answer.
    const std::string term = j["termination"].get<std::string>();
    if (std::string(c.termination) == "completed") {
      EXPECT_EQ(term, "completed");
      EXPECT_TRUE(j["stable"].get<bool>());
    } else {
      EXPECT_TRUE(term == "diverging" || term == "diverged") << term;
      EXPECT_FALSE(j["stable"].get<bool>());
      EXPECT_GT(j["spectral_abscissa"].get<double>(), 0.0);
    }
    if (std::string(c.tau) == "0.1" && std::string(c.t_end) == "30") {
      // e^{3.74·30}: the response itself shows the growth, at the root's rate.
      EXPECT_TRUE(j["response_growth"]["growing"].get<bool>());
      EXPECT_NEAR(j["response_growth"]["rate_per_s"].get<double>(), j["spectral_abscissa"].get<double>(), 0.1);
    }
  }
  // The README's example, in text: the summary on stderr says it diverges.
  const CliResult t = RunCli(dir, "simulate -c " + kData + "controller_II.toml --road bump --tau 0.024 -o " + dir.File("b.csv"));
  EXPECT_EQ(t.code, 1);
  EXPECT_NE(t.err.find("diverging"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("unstable at this delay"), std::string::npos) << t.err;
}

}  // namespace

// --method bessel_legendre end to end: analyze --certify, search --fixed-gain, design, sweep
// (fixed gain and designed), and check re-verifying a design file and a sweep from their stored
// piece matrices. Every file goes to this test's own temporary folder.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::ReadJson;
using tausynth::test_support::CompleteLines;
using tausynth::test_support::RunCli;
using tausynth::test_support::Slurp;
using tausynth::test_support::TestTempDir;
using tausynth::test_support::WriteText;

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

int Code(const TestTempDir& dir, const std::string& args) { return RunCli(dir, args).code; }

TEST(BesselLegendreCli, AnalyzeCertifiesTheStateDelayExampleBelowItsExactMargin) {
  const TestTempDir tmp;
  const std::string out = tmp.File("analyze.json");
  const std::string cfg = kSrc + "/data/examples/state_delay.toml";
  EXPECT_EQ(Code(tmp, "analyze -c " + cfg + " --certify --method bessel_legendre --order 1 --tau-bar 6.0 --gamma 1 -q -o " + out), 0);
  const nlohmann::json j = ReadJson(out);
  ASSERT_FALSE(j.is_null());
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["certify"]["method"], "bessel_legendre");
  EXPECT_EQ(j["certify"]["order"], 1);
  EXPECT_GE(j["certify"]["pieces"].get<int>(), 1);
  // Beyond the exact margin 6.17258 nothing certifies (exit 1).
  EXPECT_EQ(Code(tmp, "analyze -c " + cfg + " --certify --method bessel_legendre --order 3 --tau-bar 6.2 --gamma 1 -q -o " + out), 1);
}

TEST(BesselLegendreCli, FixedGainSearchMatchesTheWirtingerBound) {
  const TestTempDir tmp;
  const std::string out = tmp.File("search.json");
  EXPECT_EQ(Code(tmp, "search -c " + kSrc + "/data/examples/state_delay.toml --max-tau-bar --fixed-gain --method bessel_legendre "
                "--order 1 --tol 1e-3 -q -o " + out),
            0);
  const nlohmann::json j = ReadJson(out);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["condition"], "bessel_legendre");
  ASSERT_FALSE(j["best_certified"].is_null());
  EXPECT_NEAR(j["best_certified"].get<double>(), 6.059, 0.01);
  EXPECT_LT(j["best_certified"].get<double>(), 6.17258);
}

TEST(BesselLegendreCli, DesignFileIsReverifiedByCheck) {
  const TestTempDir tmp;
  const std::string cfg = kSrc + "/data/examples/two_input_matrices.toml";
  const std::string design = tmp.File("design.json");
  ASSERT_EQ(Code(tmp, "design -c " + cfg + " --method bessel_legendre --gamma 5 --tau-bar 0.1 --order 2 -q -o " + design), 0);
  nlohmann::json d = ReadJson(design);
  ASSERT_FALSE(d.is_null());
  EXPECT_TRUE(d["certified"].get<bool>());
  EXPECT_EQ(d["method"], "bessel_legendre");
  EXPECT_EQ(d["order"], 2);
  ASSERT_TRUE(d["certificate"].contains("piece0.P"));
  EXPECT_TRUE(d["conservatism"]["gamma_over_true_norm"].get<double>() >= 1.0);
  EXPECT_TRUE(d["validation"]["agrees_with_certificate"].get<bool>());
  EXPECT_EQ(Code(tmp, "check " + design + " -c " + cfg + " -q"), 0);
  // A tampered piece matrix fails the check.
  d["certificate"]["piece0.R"][0][0] = -1.0;
  const std::string bad = tmp.File("tampered.json");
  std::ofstream(bad) << d.dump();
  EXPECT_EQ(Code(tmp, "check " + bad + " -c " + cfg + " -q"), 1);
}

TEST(BesselLegendreCli, FixedGainSweepOfTheStateDelayExampleIsCheckedPointByPoint) {
  // [sweep] fixed_gain with the hierarchy: the largest certified delay per order-1 point is the
  // Wirtinger bound 6.059 (Seuret & Gouaisbaut 2015), below the exact margin 6.17258; check
  // re-verifies every line from its piece matrices and the grid.
  const TestTempDir tmp;
  const std::string cfg = tmp.File("sweep.toml");
  WriteText(cfg, Slurp(kSrc + "/data/examples/state_delay.toml") +
                     "[design]\nmethod = \"bessel_legendre\"\norder = 1\n"
                     "[sweep]\nmode = \"max_tau_bar\"\nfixed_gain = true\ntau_bar_tol = 0.001\n");
  const std::string out = tmp.File("sweep.jsonl");
  CliResult r = RunCli(tmp, "sweep -c " + cfg + " --jobs 1 -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = CompleteLines(Slurp(out));
  ASSERT_EQ(lines.size(), 1u);
  const nlohmann::json l = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(l["method"], "bessel_legendre");
  EXPECT_EQ(l["order"], 1);
  ASSERT_TRUE(l["certified"].get<bool>()) << lines[0];
  EXPECT_NEAR(l["tau_bar_s"].get<double>(), 6.059, 0.01);
  EXPECT_LT(l["tau_bar_s"].get<double>(), 6.17258);
  EXPECT_EQ(l["options"]["order"], 1);
  r = RunCli(tmp, "check -c " + cfg + " " + out + " -q");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // The same config at order 0 is another sweep: resuming it on this file is refused.
  r = RunCli(tmp, "sweep -c " + cfg + " --order 0 --resume -q -o " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("options_hash"), std::string::npos) << r.err;
  // brl cannot analyse a fixed gain.
  r = RunCli(tmp, "sweep -c " + cfg + " --method brl -q -o " + tmp.File("brl.jsonl"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--method brl"), std::string::npos) << r.err;
}

TEST(BesselLegendreCli, DesignSweepLinesCarryTheHierarchyAndTheTrueNorm) {
  // --method bessel_legendre on a designed sweep: every certified line is a bessel_legendre design
  // whose gamma is at least its gain's true worst-case norm on [0, tau_bar].
  const TestTempDir tmp;
  const std::string cfg = tmp.File("sweep.toml");
  WriteText(cfg, Slurp(kSrc + "/data/examples/two_input_matrices.toml") + "[sweep]\ngamma = [5.0]\ntau_bar = [0.05, 0.1]\n");
  const std::string out = tmp.File("sweep.jsonl");
  CliResult r = RunCli(tmp, "sweep -c " + cfg + " --method bessel_legendre --order 2 --jobs 2 -q -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = CompleteLines(Slurp(out));
  ASSERT_EQ(lines.size(), 2u);
  for (const std::string& s : lines) {
    const nlohmann::json l = nlohmann::json::parse(s);
    EXPECT_EQ(l["method"], "bessel_legendre");
    ASSERT_TRUE(l["certified"].get<bool>()) << s;
    ASSERT_TRUE(l["conservatism"].is_object()) << s;
    EXPECT_GE(l["conservatism"]["gamma_over_true_norm"].get<double>(), 1.0);
    EXPECT_TRUE(l["validation"]["agrees_with_certificate"].get<bool>());
  }
  r = RunCli(tmp, "check " + out + " -q");
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

}  // namespace

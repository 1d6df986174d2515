// The command line of output feedback and plant sets: Theorem 1, the BRL and the commands that do
// not take [controller] / [robust] refuse them with exit 2 naming file, line and key; analyze of a
// given static (--gain F) or dynamic controller, certified by the hierarchy. Every file goes to
// this test's own temporary folder.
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
using tausynth::test_support::RunCli;
using tausynth::test_support::TestTempDir;
using tausynth::test_support::WriteText;

const char kStatic[] =
    "[plant]\ntype = \"quarter_car\"\nC2 = [[1, 0, 0, 0], [0, 0, 1, 0]]\n"
    "[controller]\ntype = \"static_output\"\n"
    "[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.026\ngamma = 6\n";

TEST(OutputFeedbackCli, MethodsAndCommandsThatDoNotTakeThemRefuseWithExit2) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("static.toml");
  WriteText(cfg, kStatic);
  CliResult r = RunCli(tmp, "design -c " + cfg + " --method theorem1 -q -o " + tmp.File("d.json"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(cfg + ":5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("controller.type"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--method theorem1"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(tmp.File("d.json")).good());  // no partial output
  const std::string set = tmp.File("set.toml");
  WriteText(set, "[plant]\ntype = \"quarter_car\"\n[robust]\nms = { min = 800, max = 900 }\n[design]\nmethod = \"brl\"\n"
                 "tau_bar = 0\n");
  r = RunCli(tmp, "design -c " + set + " -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(set + ":3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("robust"), std::string::npos) << r.err;
  for (const char* command : {"search --frontier", "simulate --gain \"-1,-1\""}) {
    r = RunCli(tmp, std::string(command) + " -c " + cfg + " -q");
    EXPECT_EQ(r.code, 2) << command << ": " << r.err;
    EXPECT_NE(r.err.find("[controller]"), std::string::npos) << command << ": " << r.err;
  }
  const std::string d21 = tmp.File("d21.toml");
  WriteText(d21, "[plant]\ntype = \"quarter_car\"\nC2 = [[1, 0, 0, 0]]\nD22 = [[0]]\n");
  r = RunCli(tmp, "design -c " + d21 + " -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("plant.D22"), std::string::npos) << r.err;
  // A given controller is analysed, not designed.
  const std::string given = tmp.File("given.toml");
  std::string text = kStatic;
  text.replace(text.find("[design]"), 0, "F = [[-1, -1]]\n");
  WriteText(given, text);
  r = RunCli(tmp, "design -c " + given + " -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("a given controller is analysed by `analyze`"), std::string::npos) << r.err;
}

TEST(OutputFeedbackCli, AnalyzeStaticWithGainFlagAndDynamicCertified) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("static.toml");
  WriteText(cfg, kStatic);
  const std::string out = tmp.File("a.json");
  CliResult r = RunCli(tmp, "analyze -c " + cfg + " --gain \"-56800.8,-26153.2\" --tau 0.026 -q --json -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = ReadJson(out);
  // K = F C2: the unmeasured states' columns exactly zero.
  EXPECT_DOUBLE_EQ(j["K"][0][0].get<double>(), -56800.8);
  EXPECT_DOUBLE_EQ(j["K"][0][1].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["K"][0][2].get<double>(), -26153.2);
  EXPECT_EQ(j["controller"]["type"], "static_output");
  EXPECT_NEAR(j["hinf"][0]["norm"].get<double>(), 5.6192, 2e-3);
  EXPECT_NEAR(j["delay_margin_s"].get<double>(), 0.03278, 1e-4);
  // The same law as a first-order dynamic controller whose state does not act (Cc = 0): the
  // same loop plus a stable mode, the same norm, certified at gamma = 6 by the hierarchy.
  const std::string dyn = tmp.File("dyn.toml");
  WriteText(dyn,
            "[plant]\ntype = \"quarter_car\"\nC2 = [[1, 0, 0, 0], [0, 0, 1, 0]]\n"
            "[controller]\ntype = \"dynamic_output\"\norder = 1\nAc = [[-50]]\nBc = [[0, 1]]\nCc = [[0]]\n"
            "Dc = [[-56800.8, -26153.2]]\n[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.026\ngamma = 6\n");
  r = RunCli(tmp, "analyze -c " + dyn + " --tau 0,0.026 --certify -q --json -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  j = ReadJson(out);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["controller"]["type"], "dynamic_output");
  EXPECT_EQ(j["K"][0].size(), 5u);
  EXPECT_NEAR(j["hinf"][1]["norm"].get<double>(), 5.6192, 2e-3);
  EXPECT_NEAR(j["delay_margin_s"].get<double>(), 0.03278, 1e-4);
  // --gain is F: a dynamic controller refuses it.
  EXPECT_EQ(RunCli(tmp, "analyze -c " + dyn + " --gain \"-1,-1\" -q").code, 2);
}

}  // namespace

namespace {

// An inverted pendulum measured by its position alone: no static gain u = F y stabilises it (the
// loop s² − 9.81 − F has a root s >= 0 or a pair on the axis for every F), so no controller is
// designed. The file says so in the controller asked for, and `check` reads it: FAIL, exit 1.
TEST(OutputFeedbackCli, ADesignWithoutAControllerIsWrittenAsSuchAndCheckFailsIt) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("pend.toml");
  WriteText(cfg,
            "[plant]\ntype = \"matrices\"\nA = [[0, 1], [9.81, 0]]\nB1 = [[0], [1]]\nB2 = [[0], [1]]\n"
            "C1 = [[1, 0], [0, 0]]\nD12 = [[0], [0.1]]\nC2 = [[1, 0]]\n"
            "[controller]\ntype = \"static_output\"\n"
            "[design]\nmethod = \"bessel_legendre\"\ngamma = 5.0\ntau_bar = 0.05\n");
  const std::string out = tmp.File("d.json");
  CliResult r = RunCli(tmp, "design -c " + cfg + " -o " + out);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("controller: static_output, none designed"), std::string::npos) << r.out;
  const nlohmann::json d = ReadJson(out);
  ASSERT_TRUE(d.is_object());
  EXPECT_FALSE(d["certified"].get<bool>());
  EXPECT_EQ(d["controller"]["type"], "static_output");
  EXPECT_TRUE(d["controller"]["matrices"].is_null());
  EXPECT_TRUE(d["K"].is_null());
  r = RunCli(tmp, "check " + out);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("no controller was designed"), std::string::npos) << r.out;
}

}  // namespace

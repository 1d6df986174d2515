// End to end through the executable: exit codes, messages that name file, line and key, and no
// partial output file on bad input.
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/loop_gain_delay_margin.h"
#include "../common/test_temp_dir.h"
#include "../synth/quarter_car_plant.h"

namespace {

struct RunResult {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

bool Exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

// Every file a test writes (configs, outputs, captured stdout and stderr) is in its own folder.
class CliExitCodes : public ::testing::Test {
 protected:
  std::string Tmp(const std::string& name) const { return dir_.File(name); }

  RunResult Exec(const std::string& args) const {
    const std::string out = Tmp("stdout"), err = Tmp("stderr");
    const std::string cmd = std::string(TAUSYNTH_BINARY) + " " + args + " >" + out + " 2>" + err;
    const int st = std::system(cmd.c_str());
    RunResult r;
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    r.out = Slurp(out);
    r.err = Slurp(err);
    return r;
  }

  std::string Config(const std::string& name, const std::string& text) const {
    const std::string p = Tmp(name);
    std::ofstream(p) << text;
    return p;
  }

  // Bad input: exit 2, the message names file:line and the key, and -o is not written.
  void ExpectBadInput(const std::string& args, const std::string& fragment) const {
    const std::string out = Tmp("never_written.json");
    std::remove(out.c_str());
    const RunResult r = Exec(args + " -o " + out);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << "stderr: " << r.err;
    EXPECT_FALSE(Exists(out)) << "partial output left behind by: " << args;
  }

 private:
  const tausynth::test_support::TestTempDir dir_;
};

TEST_F(CliExitCodes, BadConfigsNameFileLineAndKey) {
  const std::string missing = Config("missing.toml", "[plant]\nms = 900.0\n");
  ExpectBadInput("analyze -c " + missing + " --gain 1,2,3,4", missing + ":1: key 'plant.type': missing required key");
  const std::string type = Config("type.toml", "[plant]\ntype = \"quarter_car\"\nms = \"heavy\"\n");
  ExpectBadInput("analyze -c " + type + " --gain 1,2,3,4", type + ":3: key 'plant.ms': expected a number");
  const std::string neg = Config("neg.toml", "[plant]\ntype = \"quarter_car\"\nmu = -1.0\n");
  ExpectBadInput("analyze -c " + neg + " --gain 1,2,3,4", neg + ":3: key 'plant.mu'");
  const std::string size = Config("size.toml", "[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [0.0, 0.0]]\nB2 = [[0.0], [1.0], [1.0]]\n");
  ExpectBadInput("analyze -c " + size + " --gain 1,2", size + ":4: key 'plant.B2'");
  const std::string road = Config("road.toml", "[plant]\ntype = \"quarter_car\"\n[road]\ntype = \"gravel\"\n");
  ExpectBadInput("rms -c " + road + " --gain 1,2,3,4", road + ":4: key 'road.type': unknown road type");
  const std::string nan = Config("nan.toml", "[plant]\ntype = \"quarter_car\"\nks = nan\n");
  ExpectBadInput("analyze -c " + nan + " --gain 1,2,3,4", nan + ":3: key 'plant.ks': expected a finite number");
}

TEST_F(CliExitCodes, MalformedGainAndUsage) {
  const std::string qc = kSrc + "/data/quarter_car.toml";
  ExpectBadInput("analyze -c " + qc + " --gain 1,2,x,4", "--gain: 'x' is not a number");
  ExpectBadInput("analyze -c " + qc + " --gain 1,2,3", "the gain must be m x n = 1x4");
  ExpectBadInput("simulate -c " + qc + " --road cobbles", "unknown road type 'cobbles'");
  const RunResult r = Exec("analyze --no-such-flag");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Exec("").code, 2);
  EXPECT_EQ(Exec("--help").code, 0);
  EXPECT_EQ(Exec("design --help").code, 0);
}

TEST_F(CliExitCodes, AnalyzeWritesTheContractFields) {
  const std::string out = Tmp("analyze.json");
  const RunResult r = Exec("analyze -c " + kSrc + "/data/quarter_car.toml --tau 0,0.02 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  for (const char* k : {"schema", "tausynth_version", "versions", "config_hash", "seeds", "delay_margin_s",
                        "stable_intervals_s", "hinf"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"ipopt", "nlopt", "ceres", "eigen"}) EXPECT_TRUE(j["versions"].contains(k)) << k;
  // The published Controller I keeps stability to about 149 ms (Section 5.2 says about 140 ms):
  // the loop-gain scan of the test on the quarter car of Eqs. (3), (5) (row 4 over m_u).
  const tausynth::synth::Plant qc = tausynth::synth::testing::QuarterCarPlant();
  const double ref =
      tausynth::test_support::SingleInputDelayMargin(qc.A, qc.B2, tausynth::synth::testing::ControllerI()).tau_s;
  EXPECT_NEAR(j["delay_margin_s"].get<double>(), ref, 1e-4 * ref);
  // Theorem 1 certifies gamma = 11 for this gain up to 26 ms (test/synth/theorem1_test.cc): the
  // true norm at 0 and 20 ms (6.30, 6.16) is below it, and above the state-feedback optimum
  // (about 5.16; a delayed memoryless gain is one state feedback among others).
  ASSERT_EQ(j["hinf"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(j["hinf"][i]["tau_s"].get<double>(), 0.02 * i, 1e-15);
    EXPECT_TRUE(j["hinf"][i]["stable"].get<bool>());
    EXPECT_GT(j["hinf"][i]["norm"].get<double>(), 5.0);
    EXPECT_LT(j["hinf"][i]["norm"].get<double>(), 11.0);
  }
  EXPECT_EQ(j["config_hash"].get<std::string>().substr(0, 7), "sha256:");
}

TEST_F(CliExitCodes, SimulateWritesCsvAtomically) {
  const std::string out = Tmp("bump.csv");
  const RunResult r = Exec("simulate -c " + kSrc + "/data/quarter_car.toml --road bump --tau 0.024 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(out);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t_s,zr_m,w_m_per_s,accel,susp_defl,tyre_defl,force");
  int lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  EXPECT_EQ(lines, 3001);  // 3 s at 1 ms, both ends
  EXPECT_FALSE(Exists(out + ".tmp"));
}

}  // namespace

// design -> design.json -> check, end to end; and trouble as a clean status.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <vector>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

int Exec(const std::string& args) {
  const std::string cmd = std::string(TAUSYNTH_BINARY) + " " + args + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

nlohmann::json Read(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j;
  in >> j;
  return j;
}

TEST(DesignCli, BrlDesignIsCertifiedValidatedAndRechecked) {
  const std::string out = ::testing::TempDir() + "tausynth_brl.json";
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/quarter_car.toml --method brl --gamma 11 -q -o " + out), 0);
  const nlohmann::json d = Read(out);
  for (const char* k : {"certified", "method", "gamma", "tau_bar_s", "K", "margin", "certificate", "validation"})
    EXPECT_TRUE(d.contains(k)) << k;
  EXPECT_TRUE(d["certified"].get<bool>());
  EXPECT_EQ(d["method"], "brl");
  EXPECT_GT(d["margin"]["raw"].get<double>(), 0.0);
  EXPECT_TRUE(d["certificate"].contains("L"));
  EXPECT_TRUE(d["validation"]["passed"].get<bool>()) << d["validation"].dump(1);
  // The delay-free H-inf norm of the loop is at most gamma.
  EXPECT_LE(d["validation"]["max_hinf_norm"].get<double>(), 11.0 * (1 + 1e-6));

  // check re-verifies from the stored matrices alone.
  EXPECT_EQ(Exec("check " + out + " -c " + kSrc + "/data/quarter_car.toml -q"), 0);
  // A tampered certificate fails the check.
  nlohmann::json bad = d;
  for (auto& row : bad["certificate"]["L"])
    for (auto& v : row) v = -v.get<double>();
  const std::string tampered = ::testing::TempDir() + "tausynth_brl_tampered.json";
  std::ofstream(tampered) << bad.dump();
  EXPECT_EQ(Exec("check " + tampered + " -c " + kSrc + "/data/quarter_car.toml -q"), 1);
  // An impossible margin requirement fails too.
  EXPECT_EQ(Exec("check " + out + " -c " + kSrc + "/data/quarter_car.toml --min-margin 10 -q"), 1);
}

TEST(DesignCli, UnstabilisablePlantIsACleanNotCertifiedStatus) {
  const std::string out = ::testing::TempDir() + "tausynth_unstab.json";
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/examples/unstabilisable.toml -q -o " + out), 1);
  const nlohmann::json d = Read(out);
  EXPECT_FALSE(d["certified"].get<bool>());
  // Backend-neutral: the barrier path names its backend and carries no Ipopt status.
  EXPECT_EQ(d["solver"]["backend"], "barrier");  // the config asks for the BRL, a convex problem
  EXPECT_EQ(d["solver"]["termination"], "converged");
  EXPECT_GT(d["solver"]["newton_steps"].get<int>(), 0);
  EXPECT_FALSE(d["solver"].contains("ipopt"));
}

TEST(DesignCli, InfeasibleGammaIsNotCertified) {
  // Below the delay-free optimum (about 5.16 for the quarter car) nothing can be certified.
  const std::string out = ::testing::TempDir() + "tausynth_lowgamma.json";
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/quarter_car.toml --method brl --gamma 4 -q -o " + out), 1);
  EXPECT_FALSE(Read(out)["certified"].get<bool>());
}

TEST(DesignCli, SweepShardsCoverTheGridAndPassTheCheck) {
  // Two shards of the 3 x 2 grid of data/examples/sweep.toml: together every point once.
  const std::string dir = ::testing::TempDir();
  const std::string a = dir + "tausynth_sweep_0.jsonl", b = dir + "tausynth_sweep_1.jsonl";
  const std::string cfg = kSrc + "/data/examples/sweep.toml";
  ASSERT_EQ(Exec("sweep -c " + cfg + " --shard 0/2 --no-validate -q -o " + a), 0);
  ASSERT_EQ(Exec("sweep -c " + cfg + " --shard 1/2 --no-validate -q -o " + b), 0);
  std::vector<int> seen;
  for (const std::string& f : {a, b}) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);) {
      const nlohmann::json j = nlohmann::json::parse(line);
      seen.push_back(j["index"].get<int>());
      EXPECT_TRUE(j.contains("certified") && j.contains("K") && j.contains("certificate"));
    }
    // Every certified point re-verifies from its stored matrices.
    EXPECT_EQ(Exec("check " + f + " -c " + cfg + " -q"), 0) << f;
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(Exec("sweep -c " + cfg + " --shard 2/2 -q"), 2);  // bad shard: usage error
}

}  // namespace

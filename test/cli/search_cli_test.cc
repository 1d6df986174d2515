// The outer searches end to end, on systems whose truth is known exactly: no false certificate.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

nlohmann::json RunJson(const std::string& args, int* code) {
  const std::string out = ::testing::TempDir() + "tausynth_search_out.json";
  std::remove(out.c_str());
  const std::string cmd = std::string(TAUSYNTH_BINARY) + " " + args + " -q -o " + out + " > /dev/null 2>&1";
  const int st = std::system(cmd.c_str());
  *code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream in(out);
  if (!in) return nullptr;
  nlohmann::json j;
  in >> j;
  return j;
}

TEST(SearchCli, ScalarUnstablePlantIsNeverCertifiedAtOrBeyondOneSecond) {
  // x' = x + u(t - h) is stabilisable by u = k x only for h < 1.
  int code = 0;
  const nlohmann::json j = RunJson("search -c " + kSrc + "/data/examples/scalar_unstable.toml --max-tau-bar --tol 1e-3", &code);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["quantity"], "tau_bar");
  if (!j["best_certified"].is_null()) {
    EXPECT_LT(j["best_certified"].get<double>(), 1.0);
    ASSERT_FALSE(j["design"].is_null());
    EXPECT_TRUE(j["design"]["certified"].get<bool>());
    // Its validation: the exact delay margin of the certified gain exceeds the certified tau_bar.
    EXPECT_GT(j["design"]["validation"]["delay_margin_s"].get<double>(), j["best_certified"].get<double>());
  }
}

TEST(SearchCli, FixedGainIsNeverCertifiedBeyondItsExactDelayMargin) {
  // x' = x - 2 x(t - tau): exact margin arccos(1/2)/sqrt(3).
  const double exact = std::acos(0.5) / std::sqrt(3.0);
  int code = 0;
  const nlohmann::json j =
      RunJson("search -c " + kSrc + "/data/examples/scalar_unstable.toml --max-tau-bar --fixed-gain --tol 1e-3", &code);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["condition"], "fixed_gain");
  ASSERT_FALSE(j["best_certified"].is_null()) << j.dump(1);
  EXPECT_LT(j["best_certified"].get<double>(), exact);
  EXPECT_LE(j["bracket_width"].get<double>(), 1e-3 + 1e-12);
  EXPECT_NEAR(j["design"]["validation"]["delay_margin_s"].get<double>(), exact, 1e-6);
}

TEST(SearchCli, SameSeedSameAnswer) {
  int c1 = 0, c2 = 0;
  const std::string args = "search -c " + kSrc + "/data/examples/scalar_unstable.toml --max-tau-bar --tol 1e-3 --seed 7";
  const nlohmann::json a = RunJson(args, &c1), b = RunJson(args, &c2);
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(b.is_null());
  EXPECT_EQ(c1, c2);
  EXPECT_EQ(a["best_certified"], b["best_certified"]);
  EXPECT_EQ(a["not_found_beyond"], b["not_found_beyond"]);
  EXPECT_EQ(a["solves"], b["solves"]);
}

}  // namespace

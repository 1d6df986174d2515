// The outer searches end to end, on systems whose truth is known exactly: no false certificate.
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/test_temp_dir.h"

namespace {

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

// Runs the search with -o into dir (the test's own folder) and reads the result back.
nlohmann::json RunJson(const tausynth::test_support::TestTempDir& dir, const std::string& args,
                       int* code) {
  const std::string out = dir.File("search.json");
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
  const tausynth::test_support::TestTempDir dir;
  int code = -1;
  const nlohmann::json j = RunJson(dir, "search -c " + kSrc + "/data/examples/scalar_unstable.toml --max-tau-bar --tol 1e-3", &code);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(code, 0) << "exit 0: a certified tau_bar was found";
  EXPECT_EQ(j["quantity"], "tau_bar");
  EXPECT_EQ(j["condition"], "theorem1");
  // tau_bar = 0.1 s (the config's) is far inside what a gain can do: something must be certified.
  ASSERT_FALSE(j["best_certified"].is_null()) << j.dump(1);
  const double best = j["best_certified"].get<double>();
  EXPECT_LT(best, 1.0);
  // Theorem 1's own limit for this plant, over every gain, found outside the toolchain by a
  // direct search over the scalar (27), (19) and k (p = 1; Nelder-Mead from 60 starts, all
  // ending at k = -1.618): 0.30028 s (feasible at 0.30027, not at 0.3004). The search must get
  // within its tolerance of it and cannot certify beyond it.
  EXPECT_LT(best, 0.3004);
  EXPECT_GT(best, 0.30028 - 1.5e-3);
  ASSERT_FALSE(j["not_found_beyond"].is_null());
  EXPECT_GT(j["not_found_beyond"].get<double>(), best);
  EXPECT_LE(j["bracket_width"].get<double>(), 1e-3 + 1e-12);
  ASSERT_TRUE(j["design"].is_object()) << j.dump(1);
  EXPECT_TRUE(j["design"]["certified"].get<bool>());
  EXPECT_DOUBLE_EQ(j["design"]["tau_bar_s"].get<double>(), best);
  // Its validation: the exact delay margin of the certified gain exceeds the certified tau_bar,
  // and is itself below the 1 s that no memoryless gain can reach.
  const double margin = j["design"]["validation"]["delay_margin_s"].get<double>();
  EXPECT_GT(margin, best);
  EXPECT_LT(margin, 1.0);
  // The gain is the scalar k of u = k x; it stabilises at h = 0 (k < -1) and is near the
  // condition's best gain.
  ASSERT_EQ(j["design"]["K"].size(), 1u);
  EXPECT_NEAR(j["design"]["K"][0][0].get<double>(), -1.618, 0.05);
}

TEST(SearchCli, FixedGainIsNeverCertifiedBeyondItsExactDelayMargin) {
  // x' = x - 2 x(t - tau): exact margin arccos(1/2)/sqrt(3).
  const double exact = std::acos(0.5) / std::sqrt(3.0);
  const tausynth::test_support::TestTempDir dir;
  int code = -1;
  const nlohmann::json j =
      RunJson(dir, "search -c " + kSrc + "/data/examples/scalar_unstable.toml --max-tau-bar --fixed-gain --tol 1e-3", &code);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(code, 0);
  EXPECT_EQ(j["condition"], "fixed_gain");
  ASSERT_FALSE(j["best_certified"].is_null()) << j.dump(1);
  const double best = j["best_certified"].get<double>();
  EXPECT_LT(best, exact);
  // The condition's own bound for this gain, found outside the toolchain by a direct search
  // over the scalar (27), (19) (p = 1; Nelder-Mead over q, z, y and the slack of (19);
  // bisection on tau): 0.2886751 = 1/(2 sqrt 3) to 7 digits. An LMI: the bracket must hold it.
  const double bound = 1.0 / (2.0 * std::sqrt(3.0));
  EXPECT_LE(best, bound);
  EXPECT_GT(best, bound - 1.5e-3);
  ASSERT_FALSE(j["not_found_beyond"].is_null());
  EXPECT_GT(j["not_found_beyond"].get<double>(), best);
  EXPECT_LE(j["bracket_width"].get<double>(), 1e-3 + 1e-12);
  ASSERT_TRUE(j["design"].is_object());
  EXPECT_TRUE(j["design"]["certified"].get<bool>());
  EXPECT_EQ(j["design"]["K"][0][0].get<double>(), -2.0);
  EXPECT_NEAR(j["design"]["validation"]["delay_margin_s"].get<double>(), exact, 1e-6);
}

TEST(SearchCli, SameSeedSameAnswer) {
  const tausynth::test_support::TestTempDir dir;
  int c1 = -1, c2 = -1;
  const std::string args = "search -c " + kSrc + "/data/examples/scalar_unstable.toml --max-tau-bar --tol 1e-3 --seed 7";
  const nlohmann::json a = RunJson(dir, args, &c1), b = RunJson(dir, args, &c2);
  ASSERT_FALSE(a.is_null());
  ASSERT_FALSE(b.is_null());
  EXPECT_EQ(c1, 0);
  EXPECT_EQ(c2, 0);
  ASSERT_TRUE(a["best_certified"].is_number()) << a.dump(1);
  EXPECT_EQ(a["best_certified"], b["best_certified"]);
  EXPECT_EQ(a["not_found_beyond"], b["not_found_beyond"]);
  EXPECT_EQ(a["solves"], b["solves"]);
  EXPECT_EQ(a["design"]["K"], b["design"]["K"]);
}

TEST(SearchCli, FrontierOverAnEmptyRangeIsRefused) {
  // Controller II's config has tau_bar = 0: the default range [0, 2 tau_bar] is empty. Refused
  // (exit 2) before any work, and no output is written; so is a negative --tau-bar-max.
  const tausynth::test_support::TestTempDir dir;
  int code = -1;
  EXPECT_TRUE(RunJson(dir, "search -c " + kSrc + "/data/controller_II.toml --frontier", &code).is_null());
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(RunJson(dir, "search -c " + kSrc + "/data/quarter_car.toml --frontier --tau-bar-max -1", &code).is_null());
  EXPECT_EQ(code, 2);
  EXPECT_TRUE(RunJson(dir, "search -c " + kSrc + "/data/quarter_car.toml --frontier --tau-bar-max 0", &code).is_null());
  EXPECT_EQ(code, 2);
}

}  // namespace

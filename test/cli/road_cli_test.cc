// road generate -> road fit -> [road] type = "fitted" driving rms, end to end; bad CSV -> exit 2.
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

using tausynth::test_support::TestTempDir;

// Runs the executable; its stderr goes to a file in dir (the test's own folder).
int Exec(const TestTempDir& dir, const std::string& args, std::string* err = nullptr) {
  const std::string e = dir.File("stderr.txt");
  const std::string cmd = std::string(TAUSYNTH_BINARY) + " " + args + " > /dev/null 2>" + e;
  const int st = std::system(cmd.c_str());
  if (err) {
    std::ifstream in(e);
    std::stringstream s;
    s << in.rdbuf();
    *err = s.str();
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

TEST(RoadCli, GenerateFitAndDriveTheCarWithTheFittedModel) {
  const TestTempDir dir;
  const std::string csv = dir.File("road.csv"), fit = dir.File("fit.json");
  ASSERT_EQ(Exec(dir, "road generate --Sg0 256e-6 --n1 2 --n2 1.5 --length 10000 --dx 0.05 --seed 3 -q -o " + csv), 0);
  ASSERT_EQ(Exec(dir, "road fit " + csv + " -q -o " + fit), 0);
  nlohmann::json j;
  std::ifstream(fit) >> j;
  for (const char* k : {"Sg0", "n1", "n2", "Omega0", "stderr", "iso8608_class", "psd", "band"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_NEAR(j["Sg0"].get<double>(), 256e-6, 0.05 * 256e-6);
  EXPECT_NEAR(j["n1"].get<double>(), 2.0, 0.1);
  EXPECT_NEAR(j["n2"].get<double>(), 1.5, 0.05);
  EXPECT_GT(j["stderr"]["n1"].get<double>(), 0.0);
  // The paper's "grade D" road is ISO 8608 class C (../shared/paper/NOTES.md item 4).
  EXPECT_EQ(j["iso8608_class"], "C");

  // A config whose road is the fitted model drives rms.
  const std::string cfg = dir.File("fitted.toml");
  std::ofstream(cfg) << "[plant]\ntype = \"quarter_car\"\n[gain]\nK = [[-3292.0, -6361.0, -10125.0, -20.0]]\n"
                        "[road]\ntype = \"fitted\"\nfile = \"" << fit << "\"\n";
  const std::string rms = dir.File("fitted_rms.json");
  ASSERT_EQ(Exec(dir, "rms -c " + cfg + " -q -o " + rms), 0);
  nlohmann::json r;
  std::ifstream(rms) >> r;
  // Close to the paper's Table 1 cell at 256e-6, tau = 0 (0.36 m/s^2), within the fit's accuracy.
  EXPECT_NEAR(r["results"][0]["closed_loop"]["accel"].get<double>(), 0.364, 0.03);
}

TEST(RoadCli, MalformedProfilesAreExit2WithTheLine) {
  const TestTempDir dir;
  const std::string nan = dir.File("nan.csv");
  std::ofstream(nan) << "distance_m,elevation_m\n0,0\n0.05,0.001\n0.1,nan\n";
  std::string err;
  EXPECT_EQ(Exec(dir, "road fit " + nan, &err), 2);
  EXPECT_NE(err.find(nan + ":4"), std::string::npos) << err;
  const std::string back = dir.File("back.csv");
  std::ofstream(back) << "distance_m,elevation_m\n0,0\n0.05,0.001\n0.02,0.0\n";
  EXPECT_EQ(Exec(dir, "road fit " + back, &err), 2);
  EXPECT_NE(err.find(back + ":4"), std::string::npos) << err;
  const std::string shortp = dir.File("short.csv");
  {
    std::ofstream s(shortp);
    s << "distance_m,elevation_m\n";
    for (int i = 0; i < 2000; ++i) s << i * 0.05 << "," << 1e-3 * std::sin(0.3 * i) << "\n";
  }
  EXPECT_EQ(Exec(dir, "road fit " + shortp, &err), 2);
  EXPECT_NE(err.find("39.5 m"), std::string::npos) << err;
}

}  // namespace

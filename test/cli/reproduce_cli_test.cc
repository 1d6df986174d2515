// tausynth reproduce: the figures drawn by the plotting script and named by the paper's figure
// number, summary.md with every claim of the paper beside the value found, and what happens
// without Python or matplotlib (the data written, the package named, exit 4). Small runs
// (--runs 2, no searches).

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/cli_run.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::RunShell;
using tausynth::test_support::Slurp;
using tausynth::test_support::TestTempDir;
using tausynth::test_support::WriteText;

const std::vector<std::string> kFigures = {
    "fig02_bump_acceleration_tau0.png",          "fig03_bump_suspension_deflection_tau0.png",
    "fig04_bump_tyre_deflection_tau0.png",       "fig05_bump_acceleration_tau24.png",
    "fig06_bump_suspension_deflection_tau24.png", "fig07_bump_tyre_deflection_tau24.png",
    "fig08_rms_ratio_to_tau0.png",               "fig09_rms_ratio_to_open_loop.png",
    "fig10_rms_ratio_acceleration_roughness.png", "fig11_rms_ratio_suspension_deflection_roughness.png",
    "fig12_rms_ratio_tyre_deflection_roughness.png"};

// `tausynth reproduce --skip-search --runs 2 --out DIR/rep ARGS` with the environment prefix ENV.
CliResult Reproduce(const TestTempDir& dir, const std::string& env, const std::string& args = "") {
  return RunShell(dir, env + " " + std::string(TAUSYNTH_BINARY) + " reproduce -q --skip-search --runs 2 --out " +
                           dir.File("rep") + " " + args);
}

bool PythonHasMatplotlib(const TestTempDir& dir) {
  return RunShell(dir, "/usr/bin/python3 -c 'import matplotlib'").code == 0;
}

int CountLines(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  int n = 0;
  for (std::string l; std::getline(in, l);) n += l.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

// What every run writes, drawn or not: the data of the figures and summary.md.
void ExpectDataAndSummary(const TestTempDir& dir) {
  const std::string rep = dir.File("rep");
  const std::string mc = Slurp(rep + "/rms_ratio_monte_carlo.csv");
  // Four levels x 15 delays (0 to 140 ms), after the comment and the header.
  for (const char* level : {"1.6e-05,", "6.4e-05,", "0.000256,", "0.001024,"}) EXPECT_EQ(CountLines(mc, level), 15) << level;
  EXPECT_NE(mc.find("accel_ratio0_se"), std::string::npos);
  EXPECT_EQ(CountLines(Slurp(rep + "/rms_ratio_vs_tau.csv"), "0."), 200);  // 1 ms to 200 ms
  const std::string md = Slurp(rep + "/summary.md");
  // The paper's three claims on Figs. 8-9, each with the value found on the exact curve.
  EXPECT_NE(md.find("largest tau with every J_i(tau)/J_i(0) <= 1.1: 17.45 ms (exact)"), std::string::npos) << md;
  EXPECT_NE(md.find("largest tau with every J_i(tau)/J_i0 < 1: 92.26 ms (exact)"), std::string::npos);
  EXPECT_NE(md.find("J_1(tau)/J_1(0) passes 2 at 128.62 ms (exact)"), std::string::npos);
  EXPECT_NE(md.find("the exact curve does not depend on S_g(Omega0)"), std::string::npos);
  for (const char* item : {"| Tables 1-3 |", "| Figs. 2-4 |", "| Figs. 5-7 |", "| Fig. 8 |", "| Fig. 9 |", "| Figs. 10-12 |",
                           "| Fig. 1 |", "| Fig. 12 |"})
    EXPECT_NE(md.find(item), std::string::npos) << item;
  for (const auto& f : kFigures) EXPECT_NE(md.find("`" + f + "`"), std::string::npos) << f;
  // The designs' column is the certificate margin, as check --min-margin gates it.
  EXPECT_NE(md.find("| design | certified | certificate margin |"), std::string::npos);
  EXPECT_EQ(md.find("margin (relative)"), std::string::npos);
  EXPECT_EQ(md.find("NOTES"), std::string::npos);  // cites only what ships
}

TEST(ReproduceCli, DrawsEveryFigureNamedByItsNumber) {
  const TestTempDir dir;
  if (!PythonHasMatplotlib(dir)) GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (scripts/setup installs python3-matplotlib)";
  const CliResult r = Reproduce(dir, "TAUSYNTH_PYTHON=/usr/bin/python3");
  ASSERT_EQ(r.code, 0) << r.err;
  ExpectDataAndSummary(dir);
  for (const auto& f : kFigures) {
    const std::string png = Slurp(dir.File("rep/" + f));
    ASSERT_GT(png.size(), 1000u) << f;
    EXPECT_EQ(png.substr(1, 3), "PNG") << f;
  }
  EXPECT_EQ(Slurp(dir.File("rep/summary.md")).find("not drawn"), std::string::npos);
  // The searches were skipped: no frontier figure promised.
  EXPECT_FALSE(std::filesystem::exists(dir.File("rep/frontier_gamma_tau_bar.png")));
}

TEST(ReproduceCli, WithoutPythonWritesTheDataNamesThePackageAndExitsIncomplete) {
  // PATH holds no python3 (and no TAUSYNTH_PYTHON): the interpreter cannot be started.
  const TestTempDir dir;
  std::filesystem::create_directories(dir.File("empty_bin"));
  const CliResult r = Reproduce(dir, "env -u TAUSYNTH_PYTHON PATH=" + dir.File("empty_bin"));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reproduce incomplete"), std::string::npos) << r.err;
  ExpectDataAndSummary(dir);
  const std::string md = Slurp(dir.File("rep/summary.md"));
  EXPECT_NE(md.find("**Figures not drawn: cannot run the Python interpreter 'python3'"), std::string::npos) << md;
  for (const auto& f : kFigures) EXPECT_FALSE(std::filesystem::exists(dir.File("rep/" + f))) << f;
}

TEST(ReproduceCli, PythonWithoutMatplotlibNamesThePackage) {
  const TestTempDir dir;
  if (RunShell(dir, "test -x /usr/bin/python3").code != 0) GTEST_SKIP() << "no /usr/bin/python3";
  // A module that shadows matplotlib and fails to import, first on the module path.
  std::filesystem::create_directories(dir.File("block"));
  WriteText(dir.File("block/matplotlib.py"), "raise ImportError('blocked by the test')\n");
  const CliResult r = Reproduce(dir, "TAUSYNTH_PYTHON=/usr/bin/python3 PYTHONPATH=" + dir.File("block"));
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(r.err.find("'/usr/bin/python3' has no matplotlib: install the package python3-matplotlib"), std::string::npos) << r.err;
  EXPECT_NE(Slurp(dir.File("rep/summary.md")).find("(not drawn)"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.File("rep/rms_ratio_monte_carlo.csv")));
}

TEST(ReproduceCli, NoFiguresFlagAndAnEmptyInterpreterName) {
  const TestTempDir dir;
  // An empty TAUSYNTH_PYTHON is refused before any work: exit 2, nothing written.
  CliResult r = Reproduce(dir, "TAUSYNTH_PYTHON=");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("TAUSYNTH_PYTHON is set but empty"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("rep")));
  // --no-figures: the data only, exit 0, no interpreter needed (and none run).
  std::filesystem::create_directories(dir.File("empty_bin"));
  r = Reproduce(dir, "env -u TAUSYNTH_PYTHON PATH=" + dir.File("empty_bin"), "--no-figures");
  EXPECT_EQ(r.code, 0) << r.err;
  ExpectDataAndSummary(dir);
  EXPECT_NE(Slurp(dir.File("rep/summary.md")).find("not drawn (--no-figures)"), std::string::npos);
}

}  // namespace

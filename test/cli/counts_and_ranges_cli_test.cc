// What the command line counts and refuses: the last progress line of a design, a search and a
// (resumed) sweep counts what the summary counts; an H-inf level beyond synth::kMaxGamma is
// refused with exit 2 naming the flag or key in every command, and kMaxGamma itself works; with
// -o the JSON goes to the file only.
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::RunCli;
using tausynth::test_support::Slurp;
using tausynth::test_support::TestTempDir;

const std::string kSrc = TAUSYNTH_SOURCE_DIR;
const std::string kQc = kSrc + "/data/quarter_car.toml";

// The last line of stderr that starts with `label`: "design: 12 solves, 0.4 s".
std::string LastLine(const std::string& err, const std::string& label) {
  std::istringstream in(err);
  std::string last;
  for (std::string line; std::getline(in, line);) {
    const size_t cr = line.rfind('\r');  // a redrawn terminal line keeps its last state
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (line.rfind(label, 0) == 0) last = line;
  }
  return last;
}

int SolvesOf(const std::string& line) {
  std::smatch m;
  if (!std::regex_search(line, m, std::regex(": ([0-9]+) solves"))) return -1;
  return std::stoi(m[1]);
}

TEST(CountsCli, TheLastProgressLineCountsWhatTheSummaryCounts) {
  const TestTempDir dir;
  struct Case {
    const char* label;
    std::string args;
    const char* solves;  // where the JSON keeps the summary's count
  };
  const std::vector<Case> cases = {
      {"design: ", "design -c " + kQc + " --method brl --min-gamma --no-validate --json", "solver"},
      {"design: ", "design -c " + kQc + " --method theorem1 --tau-bar 0.02 --min-gamma --no-validate --json", "solver"},
      {"search: ", "search -c " + kQc + " --min-gamma --tau-bar 0.02 --json", ""},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCli(dir, c.args);
    ASSERT_EQ(r.code, 0) << c.args << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    const int summary = std::string(c.solves).empty() ? j["solves"].get<int>() : j[c.solves]["solves"].get<int>();
    const std::string line = LastLine(r.err, c.label);
    EXPECT_GT(summary, 1) << c.args;
    EXPECT_EQ(SolvesOf(line), summary) << c.args << ": '" << line << "'";
  }
}

TEST(CountsCli, AResumedSweepCountsItsResumedPoints) {
  const TestTempDir dir;
  const std::string cfg = dir.File("sweep.toml"), out = dir.File("sweep.jsonl");
  std::ofstream(cfg) << "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\ntau_bar = 0.0\n"
                        "[sweep]\ngamma = [9.0, 11.0, 15.0]\n";
  ASSERT_EQ(RunCli(dir, "sweep -c " + cfg + " --no-validate -q -o " + out).code, 0);
  // Keep the first two finished points, as a killed run would, and resume.
  std::istringstream lines(Slurp(out));
  std::string a, b;
  std::getline(lines, a);
  std::getline(lines, b);
  std::ofstream(out, std::ios::trunc) << a << "\n" << b << "\n";
  const CliResult r = RunCli(dir, "sweep -c " + cfg + " --no-validate --resume -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  // Progress and summary count the three certified points, the two resumed ones included.
  const std::string progress = LastLine(r.err, "sweep: 3/3 points");
  EXPECT_NE(progress.find("3/3 points (100%), 3 certified"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweep: 3 of 3 points certified (1 run in"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(", 2 resumed)"), std::string::npos) << r.err;
}

TEST(RangesCli, AGammaBeyondTheLargestIsRefusedEverywhere) {
  const TestTempDir dir;
  // Before: gamma = 1e300 ran, and the solve said "locally_infeasible" (exit 1) for a plant that
  // K = 0 keeps below 15.2 at every delay.
  for (const std::string args :
       {"design -c " + kQc + " --method brl --gamma 1e300", "design -c " + kQc + " --gamma 1e13 --tau-bar 0.02",
        "search -c " + kQc + " --max-tau-bar --gamma 1e300",
        "analyze -c " + kQc + " --gain \"-3292,-6361,-10125,-20\" --certify --gamma 1e300 --tau-bar 0.02"}) {
    const CliResult r = RunCli(dir, args + " -q");
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find("--gamma: must be a finite number in (0, 1e+12]"), std::string::npos) << args << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  // The config keys, each named with its file and line.
  const std::string base = Slurp(kQc);
  struct Key {
    std::string text, key;
  };
  for (const Key& k : {Key{"[design]\nmethod = \"brl\"\ngamma = 1e300\ntau_bar = 0.0\n", "design.gamma"},
                       Key{"[design]\nmethod = \"brl\"\ntau_bar = 0.0\n[sweep]\ngamma = [10.0, 1e300]\n", "sweep.gamma"}}) {
    std::string cfg_text = base;
    const size_t at = cfg_text.find("[design]");
    if (at != std::string::npos) {
      // Drop the quarter car's own [design] section: the key under test replaces it.
      size_t end = cfg_text.find("\n[", at + 1);
      cfg_text.erase(at, end == std::string::npos ? std::string::npos : end + 1 - at);
    }
    const std::string cfg = dir.File("gamma.toml");
    std::ofstream(cfg) << cfg_text << "\n" << k.text;
    for (const std::string cmd : {"design", "sweep", "search --max-tau-bar"}) {
      if (k.key == "sweep.gamma" && cmd != "sweep") continue;
      const CliResult r = RunCli(dir, cmd + " -c " + cfg + " -q");
      EXPECT_EQ(r.code, 2) << cmd << " " << k.key << ": " << r.err;
      EXPECT_NE(r.err.find(k.key), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("must be a finite number in (0, 1e+12]"), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(cfg + ":"), std::string::npos) << r.err;
    }
  }
  // The largest level itself is a well-posed problem: K = 0's norm (15.18) is far below it.
  for (const std::string args : {"--method brl", "--method theorem1 --tau-bar 0.02"}) {
    const CliResult r = RunCli(dir, "design -c " + kQc + " " + args + " --gamma 1e12 --no-validate --json -q");
    EXPECT_EQ(r.code, 0) << args << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["certified"].get<bool>()) << args << ": " << j["certificate_message"];
    EXPECT_EQ(j["gamma"].get<double>(), 1e12);
  }
}

TEST(OutputCli, WithOutputTheJsonGoesToTheFileOnly) {
  const TestTempDir dir;
  const std::string road = dir.File("road.csv"), fit = dir.File("fit.json");
  ASSERT_EQ(RunCli(dir, "road generate --iso C --length 2000 --dx 0.05 --seed 3 -q -o " + road).code, 0);
  const CliResult r = RunCli(dir, "road fit " + road + " --json -o " + fit + " -q");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");  // before: the whole JSON (tens of thousands of lines) on the terminal too
  const nlohmann::json j = nlohmann::json::parse(Slurp(fit));
  EXPECT_GT(j["Sg0"].get<double>(), 0.0) << j.dump().substr(0, 400);
  // Without -o, --json prints it.
  const CliResult p = RunCli(dir, "road fit " + road + " --json -q");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out)["Sg0"], j["Sg0"]);
  // The same for a design.
  const std::string d = dir.File("design.json");
  const CliResult q = RunCli(dir, "design -c " + kQc + " --method brl --no-validate --json -q -o " + d);
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_EQ(q.out, "");
  EXPECT_TRUE(nlohmann::json::parse(Slurp(d))["certified"].get<bool>());
}

}  // namespace

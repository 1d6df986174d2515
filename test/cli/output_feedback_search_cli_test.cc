// search and sweep for [controller] (output feedback) and [robust] (plant sets): the certified
// tau_bar or gamma of the quarter car's static output feedback from y = [x1, x3], its stored design
// re-verified by `check`, and the stored controller's figures recomputed independently by
// `analyze` (sim's exact H-inf norm at delays of [0, tau_bar], its exact delay margin); a
// two-vertex plant set; a sweep over gamma; the time limit; and every combination that does
// nothing refused with exit 2. Every file goes to this test's own temporary folder.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"
#include "tausynth/contract/config.h"
#include "tausynth/contract/sweep_plan.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::ReadJson;
using tausynth::test_support::CompleteLines;
using tausynth::test_support::RunCli;
using tausynth::test_support::Slurp;
using tausynth::test_support::TestTempDir;
using tausynth::test_support::WriteText;

std::string Num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The quarter car measured in stroke and body speed (lines 1-3), static output feedback (4-5).
const char kStatic[] =
    "[plant]\ntype = \"quarter_car\"\nC2 = [[1, 0, 0, 0], [0, 0, 1, 0]]\n"
    "[controller]\ntype = \"static_output\"\n"
    "[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.026\ngamma = 6\n";
// Few starts and a low order keep each search within seconds; the claims are the same.
const char kFast[] = " --random-starts 0 --order 2";

// sim's figures of the loop u = F y(t - tau) by `analyze`: the H-inf norm at each delay of `taus`
// and the delay margin. Returns the largest norm (infinite if a delay is unstable).
double AnalyzedMaxNorm(const TestTempDir& tmp, const std::string& cfg, const nlohmann::json& F,
                       const std::vector<double>& taus, double* delay_margin) {
  std::string gain, tau;
  for (const auto& v : F[0]) gain += (gain.empty() ? "" : ",") + Num(v.get<double>());
  for (double t : taus) tau += (tau.empty() ? "" : ",") + Num(t);
  const std::string out = tmp.File("analyze.json");
  const CliResult r = RunCli(tmp, "analyze -c " + cfg + " --gain \"" + gain + "\" --tau " + tau + " -q --json -o " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  const nlohmann::json a = ReadJson(out);
  if (a.is_null() || !a.contains("hinf")) return INFINITY;
  double worst = 0.0;
  EXPECT_EQ(a["hinf"].size(), taus.size());
  for (const auto& h : a["hinf"]) worst = std::max(worst, h["stable"].get<bool>() ? h["norm"].get<double>() : INFINITY);
  if (delay_margin) *delay_margin = a["delay_margin_s"].is_null() ? INFINITY : a["delay_margin_s"].get<double>();
  return worst;
}

TEST(OutputFeedbackSearchCli, MaxTauBarOfStaticOutputIsRecheckedAndBelowGammaInSim) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("static.toml"), out = tmp.File("s.json");
  WriteText(cfg, kStatic);
  const double gamma = 6.5;
  CliResult r = RunCli(tmp, "search -c " + cfg + " --max-tau-bar --gamma 6.5 --tol 0.005" + kFast + " -q --json -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["quantity"], "tau_bar");
  EXPECT_EQ(j["condition"], "bessel_legendre");
  EXPECT_EQ(j["termination"], "converged");
  const double tb = j["best_certified"].get<double>();
  EXPECT_GT(tb, 0.03);  // measured 69.4 ms; the paper's state feedback reaches 44 ms at gamma 11
  ASSERT_TRUE(j["not_found_beyond"].is_number());
  EXPECT_GT(j["not_found_beyond"].get<double>(), tb);
  EXPECT_LE(j["not_found_beyond"].get<double>() - tb, 0.005 + 1e-12);
  EXPECT_EQ(j["probe_count"].get<size_t>(), j["probes"].size());
  // The design: a static output feedback F (1 x 2) with K = F C2 (columns of x2, x4 exactly zero).
  const nlohmann::json& d = j["design"];
  ASSERT_TRUE(d.is_object());
  EXPECT_TRUE(d["certified"].get<bool>());
  EXPECT_DOUBLE_EQ(d["tau_bar_s"].get<double>(), tb);
  EXPECT_DOUBLE_EQ(d["gamma"].get<double>(), gamma);
  EXPECT_EQ(d["controller"]["type"], "static_output");
  EXPECT_EQ(j["controller"], d["controller"]);
  const nlohmann::json F = d["controller"]["matrices"]["F"];
  ASSERT_EQ(F.size(), 1u);
  ASSERT_EQ(F[0].size(), 2u);
  EXPECT_DOUBLE_EQ(d["K"][0][0].get<double>(), F[0][0].get<double>());
  EXPECT_EQ(d["K"][0][1].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(d["K"][0][2].get<double>(), F[0][1].get<double>());
  EXPECT_EQ(d["K"][0][3].get<double>(), 0.0);
  // The true worst case over [0, tau_bar] stays below gamma.
  const nlohmann::json& w = j["worst_case"];
  EXPECT_EQ(w["plant"], "nominal");
  EXPECT_GE(w["tau_s"].get<double>(), 0.0);
  EXPECT_LE(w["tau_s"].get<double>(), tb + 1e-12);
  EXPECT_GT(w["norm"].get<double>(), 1.0);
  EXPECT_LT(w["norm"].get<double>(), gamma);
  // `check` re-verifies the stored design from its matrices, as a design file ...
  r = RunCli(tmp, "check " + out);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 passed, 0 failed"), std::string::npos) << r.out;
  // ... and a controller that is not the certified one fails it (K = F C2 kept).
  nlohmann::json bad = j;
  for (auto& v : bad["design"]["controller"]["matrices"]["F"][0]) v = 3.0 * v.get<double>();
  for (auto& v : bad["design"]["K"][0]) v = 3.0 * v.get<double>();
  const std::string tampered = tmp.File("tampered.json");
  WriteText(tampered, bad.dump());
  r = RunCli(tmp, "check " + tampered);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL"), std::string::npos) << r.out;
  // Independently, sim's exact figures of the stored F: delay margin beyond tau_bar, and the
  // H-inf norm below gamma at every delay of [0, tau_bar] probed.
  double margin = 0.0;
  const double sim_worst = AnalyzedMaxNorm(tmp, cfg, F, {0.0, tb / 4, tb / 2, 3 * tb / 4, tb}, &margin);
  EXPECT_GT(margin, tb);
  EXPECT_LT(sim_worst, gamma);
  EXPECT_LE(sim_worst, w["norm"].get<double>() * (1.0 + 1e-6));  // the worst case is refined beyond the grid
}

TEST(OutputFeedbackSearchCli, MinGammaOfStaticOutputIsAtLeastTheTrueWorstCase) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("static.toml"), out = tmp.File("g.json");
  WriteText(cfg, kStatic);
  CliResult r = RunCli(tmp, "search -c " + cfg + " --min-gamma --tau-bar 0.026" + std::string(kFast) + " -q --json -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["quantity"], "gamma");
  EXPECT_EQ(j["termination"], "converged");
  EXPECT_DOUBLE_EQ(j["tau_bar_s"].get<double>(), 0.026);
  const double g = j["best_certified"].get<double>();
  const double J = j["worst_case"]["norm"].get<double>();
  EXPECT_GE(g, J);
  EXPECT_LE(g, 1.03 * J);  // measured 1.0 %
  EXPECT_NEAR(J, 5.619, 0.02);  // the target: the best static F from [x1, x3] at 26 ms
  EXPECT_DOUBLE_EQ(j["design"]["gamma"].get<double>(), g);
  EXPECT_EQ(j["design"]["controller"]["type"], "static_output");
  r = RunCli(tmp, "check " + out);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // sim's norm of the stored F at delays of [0, 0.026]: at most the certified gamma, and its
  // largest the true worst case the result reports.
  double margin = 0.0;
  const double sim_worst =
      AnalyzedMaxNorm(tmp, cfg, j["design"]["controller"]["matrices"]["F"], {0.0, 0.0065, 0.013, 0.0195, 0.026}, &margin);
  EXPECT_GT(margin, 0.026);
  EXPECT_LE(sim_worst, g);
  EXPECT_NEAR(sim_worst, J, 2e-3 * J);
}

// An open-loop unstable two-state plant measured in x1 (lines 1-8), static output feedback (9-10).
const char kSmall[] =
    "[plant]\ntype = \"matrices\"\nA = [[0, 1], [1, -1]]\nB1 = [[0], [1]]\nB2 = [[0], [1]]\nC1 = [[1, 0], [0, 0]]\n"
    "D12 = [[0], [0.5]]\nC2 = [[1, 0]]\n[controller]\ntype = \"static_output\"\n";
const char kSmallDesign[] = "[design]\nmethod = \"bessel_legendre\"\ntau_bar = 0.1\ngamma = 3\n";

TEST(OutputFeedbackSearchCli, SweepOverGammaIsMonotoneAndEachPointIsTheSingleSearch) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("sweep.toml"), out = tmp.File("sweep.jsonl");
  WriteText(cfg, std::string(kSmall) + kSmallDesign + "[sweep]\nmode = \"max_tau_bar\"\ngamma = [2.5, 3]\ntau_bar_tol = 0.005\n");
  CliResult r = RunCli(tmp, "sweep -c " + cfg + " --jobs 2 --random-starts 0 -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<double, nlohmann::json> by_gamma;
  int solves = 0, probes = 0;
  for (const std::string& l : CompleteLines(Slurp(out))) {
    const nlohmann::json j = nlohmann::json::parse(l);
    by_gamma[j["point"]["gamma"].get<double>()] = j;
    solves += j["search"]["solves"].get<int>();
    probes += j["search"]["probe_count"].get<int>();
  }
  ASSERT_EQ(by_gamma.size(), 2u);
  // The last line of the points' heartbeat counts what the lines count.
  const std::string err = r.err;
  const size_t at = err.rfind("sweep work: ");
  ASSERT_NE(at, std::string::npos) << err;
  EXPECT_EQ(err.substr(at, err.find('\n', at) - at).rfind("sweep work: " + std::to_string(solves) + " solves, " +
                                                          std::to_string(probes) + " probes", 0),
            0u)
      << err;
  double previous = 0.0;
  for (const auto& [gamma, j] : by_gamma) {
    SCOPED_TRACE("gamma " + Num(gamma));
    EXPECT_TRUE(j["certified"].get<bool>());
    EXPECT_EQ(j["search"]["termination"], "converged");
    const double tb = j["search"]["best_certified"].get<double>();
    EXPECT_DOUBLE_EQ(j["tau_bar_s"].get<double>(), tb);
    EXPECT_DOUBLE_EQ(j["gamma"].get<double>(), gamma);
    EXPECT_GT(tb, previous);  // a larger gamma certifies a larger tau_bar
    previous = tb;
    EXPECT_EQ(j["controller"]["type"], "static_output");
    EXPECT_LT(j["worst_case"]["norm"].get<double>(), gamma);
    // The single search at this gamma finds the same bracket and controller (a point depends on
    // the point and the config alone).
    const std::string single = tmp.File("single.json");
    r = RunCli(tmp, "search -c " + cfg + " --max-tau-bar --gamma " + Num(gamma) +
                        " --tol 0.005 --random-starts 0 -q --json -o " + single);
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json s = ReadJson(single);
    EXPECT_DOUBLE_EQ(s["best_certified"].get<double>(), tb);
    EXPECT_EQ(s["controller"], j["controller"]);
    EXPECT_EQ(s["design"]["certificate"], j["certificate"]);
    // sim's norm of the point's F below gamma on [0, tau_bar], its delay margin beyond.
    double margin = 0.0;
    const std::string plant = tmp.File("plant.toml");
    WriteText(plant, kSmall);
    EXPECT_LT(AnalyzedMaxNorm(tmp, plant, j["controller"]["matrices"]["F"], {0.0, tb / 3, 2 * tb / 3, tb}, &margin), gamma);
    EXPECT_GT(margin, tb);
  }
  // `check` re-verifies every line against the config's grid.
  r = RunCli(tmp, "check -c " + cfg + " " + out);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("2 passed, 0 failed"), std::string::npos) << r.out;
}

// kSmall and a second vertex (lines 11-12): one static F for both, certified with one common
// functional on their convex hull.
const std::string kTwoVertices = std::string(kSmall) + "[[robust.plant]]\nA = [[0, 1], [1.5, -1]]\n" + kSmallDesign;

TEST(OutputFeedbackSearchCli, PlantSetMinGammaBoundsEveryVertex) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("set.toml"), out = tmp.File("g.json");
  WriteText(cfg, kTwoVertices);
  CliResult r = RunCli(tmp, "search -c " + cfg + " --min-gamma --tau-bar 0.1 --random-starts 0 -q --json -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = ReadJson(out);
  const double g = j["best_certified"].get<double>();
  EXPECT_GE(g, j["worst_case"]["norm"].get<double>());
  EXPECT_EQ(j["worst_case"]["plant"], "robust.plant[1]");  // the less stable vertex
  EXPECT_EQ(j["design"]["robust"]["claim"], "hull");
  EXPECT_EQ(j["design"]["robust"]["vertices"].size(), 2u);
  EXPECT_NE(j["design"]["robust"]["proved"].get<std::string>().find("one common functional at the 2 vertices"),
            std::string::npos);
  r = RunCli(tmp, "check " + out);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  // Each vertex alone, by sim: the stored F's norm at delays of [0, 0.1] is at most gamma.
  const nlohmann::json& F = j["design"]["controller"]["matrices"]["F"];
  double worst = 0.0;
  for (const std::string A : {"[[0, 1], [1, -1]]", "[[0, 1], [1.5, -1]]"}) {
    std::string v = kSmall;
    v.replace(v.find("[[0, 1], [1, -1]]"), std::string("[[0, 1], [1, -1]]").size(), A);
    const std::string path = tmp.File("vertex.toml");
    WriteText(path, v);
    worst = std::max(worst, AnalyzedMaxNorm(tmp, path, F, {0.0, 0.025, 0.05, 0.075, 0.1}, nullptr));
  }
  EXPECT_LE(worst, g);
  EXPECT_NEAR(worst, j["worst_case"]["norm"].get<double>(), 1e-2 * worst);
}

TEST(OutputFeedbackSearchCli, PlantSetSweepOfMinGammaOverTauBarIsMonotone) {
  const TestTempDir tmp;
  const std::string sw = tmp.File("sweep.toml"), lines = tmp.File("sweep.jsonl");
  WriteText(sw, kTwoVertices + "[sweep]\nmode = \"min_gamma\"\ntau_bar = [0.05, 0.1]\n");
  CliResult r = RunCli(tmp, "sweep -c " + sw + " --jobs 2 --random-starts 0 -q -o " + lines);
  ASSERT_EQ(r.code, 0) << r.err;
  std::map<double, double> gamma_at;
  for (const std::string& l : CompleteLines(Slurp(lines))) {
    const nlohmann::json p = nlohmann::json::parse(l);
    EXPECT_TRUE(p["certified"].get<bool>()) << l;
    EXPECT_EQ(p["robust"]["claim"], "hull");
    EXPECT_GE(p["gamma"].get<double>(), p["worst_case"]["norm"].get<double>());
    gamma_at[p["point"]["tau_bar_s"].get<double>()] = p["gamma"].get<double>();
  }
  ASSERT_EQ(gamma_at.size(), 2u);
  EXPECT_LE(gamma_at[0.05], gamma_at[0.1] * (1.0 + 1e-3));  // gamma does not fall as tau_bar grows
  r = RunCli(tmp, "check -c " + sw + " " + lines);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
}

TEST(OutputFeedbackSearchCli, TimeLimitEndsWithTimeLimitAndTheCountsOfTheProgress) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("static.toml"), out = tmp.File("t.json");
  WriteText(cfg, kStatic);
  const CliResult r = RunCli(tmp, "search -c " + cfg + " --max-tau-bar --gamma 6.5 --time-limit 2 --json -o " + out);
  const nlohmann::json j = ReadJson(out);
  ASSERT_TRUE(j.is_object()) << r.err;
  EXPECT_EQ(j["termination"], "time_limit");
  EXPECT_EQ(r.code, j["best_certified"].is_null() ? 1 : 4) << r.err;  // 4: incomplete
  // The last progress line counts what the result counts.
  const std::regex line("search: ([0-9]+) solves(, ([0-9]+) probes)?");
  std::string solves, probes = "0";
  for (const std::string& l : CompleteLines(r.err)) {
    std::smatch m;
    if (!std::regex_search(l, m, line)) continue;
    solves = m[1].str();
    probes = m[3].matched ? m[3].str() : "0";
  }
  ASSERT_FALSE(solves.empty()) << r.err;
  EXPECT_EQ(std::stoi(solves), j["solves"].get<int>()) << r.err;
  EXPECT_EQ(std::stoi(probes), j["probe_count"].get<int>()) << r.err;
}

// A state-feedback search result is re-verified the same way (its design embeds its plant).
TEST(OutputFeedbackSearchCli, CheckReverifiesAStateFeedbackSearchResult) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("brl.toml"), out = tmp.File("s.json");
  WriteText(cfg, "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\ntau_bar = 0\n");
  CliResult r = RunCli(tmp, "search -c " + cfg + " --min-gamma --tau-bar 0 -q --json -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = ReadJson(out);
  EXPECT_EQ(j["design"]["plant"]["type"], "quarter_car");
  r = RunCli(tmp, "check " + out);
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("1 passed, 0 failed"), std::string::npos) << r.out;
  for (auto& v : j["design"]["K"][0]) v = 0.5 * v.get<double>();  // not the certified gain
  WriteText(out, j.dump());
  r = RunCli(tmp, "check " + out);
  EXPECT_EQ(r.code, 1) << r.out << r.err;
}

TEST(OutputFeedbackSearchCli, CombinationsThatDoNothingExit2NamingFileLineKey) {
  const TestTempDir tmp;
  const std::string cfg = tmp.File("static.toml"), out = tmp.File("o.json");
  WriteText(cfg, kStatic);
  struct Case {
    std::string args, fragment;
  };
  const std::vector<Case> cases = {
      {"search --frontier", cfg + ":4: key 'controller'"},
      {"search --max-tau-bar --fixed-gain --gain \"-1,-1\"", cfg + ":4: key 'controller'"},
      {"search --min-gamma --tau-bar 0", "--tau-bar: the delay-free optimum"},
      {"search --max-tau-bar --gamma 6 --method theorem1", cfg + ":5: key 'controller.type'"},
      {"search --min-gamma --tau-bar 0.026 --tol 0.001", "--tol"},
      {"search --min-gamma --tau-bar 0.026 --gamma 6", "--gamma"},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCli(tmp, c.args + " -c " + cfg + " -q -o " + out);
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << c.args << ": " << r.err;
    EXPECT_FALSE(std::ifstream(out).good()) << c.args;  // no partial output
  }
  // A given controller is analysed, not searched.
  std::string given = kStatic;
  given.replace(given.find("[design]"), 0, "F = [[-1, -1]]\n");
  WriteText(cfg, given);
  CliResult r = RunCli(tmp, "search --max-tau-bar -c " + cfg + " -q");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(cfg + ":6: key 'controller'"), std::string::npos) << r.err;
  // sweep: a fixed-gain sweep, a parameter both swept and robust, a method without output feedback.
  const std::string sw = tmp.File("sweep.toml"), lines = tmp.File("s.jsonl");
  WriteText(sw, "[plant]\ntype = \"quarter_car\"\n[robust]\nms = { min = 800, max = 900 }\n[design]\n"
                "method = \"bessel_legendre\"\n[gain]\nK = [[-1, -1, -1, -1]]\n[sweep]\nfixed_gain = true\ngamma = [6, 7]\n");
  r = RunCli(tmp, "sweep -c " + sw + " -q -o " + lines);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(sw + ":9: key 'sweep.fixed_gain'"), std::string::npos) << r.err;
  WriteText(sw, "[plant]\ntype = \"quarter_car\"\n[robust]\nms = { min = 800, max = 900 }\n[design]\n"
                "method = \"bessel_legendre\"\n[sweep]\nms = [850, 870]\n");
  r = RunCli(tmp, "sweep -c " + sw + " -q -o " + lines);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(sw + ":4: key 'robust.ms'"), std::string::npos) << r.err;
  WriteText(sw, std::string(kStatic) + "[sweep]\ngamma = [6, 7]\n");
  r = RunCli(tmp, "sweep -c " + sw + " --method theorem1 -q -o " + lines);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(sw + ":5: key 'controller.type'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(lines).good());
  // The controller is part of the sweep's identity: a static and a dynamic sweep differ.
  const std::string dyn = tmp.File("dyn.toml");
  std::string d = std::string(kStatic) + "[sweep]\ngamma = [6, 7]\n";
  d.replace(d.find("\"static_output\""), std::string("\"static_output\"").size(), "\"dynamic_output\"\norder = 1");
  WriteText(dyn, d);
  const tausynth::contract::SweepGrid a(tausynth::contract::LoadConfig(sw)), b(tausynth::contract::LoadConfig(dyn));
  EXPECT_NE(a.grid_hash(), b.grid_hash());
  EXPECT_EQ(a.Identity()["problem"]["controller"]["type"], "static_output");
  EXPECT_EQ(b.Identity()["problem"]["controller"]["order"], 1);
}

}  // namespace

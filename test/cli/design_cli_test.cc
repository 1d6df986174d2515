// design -> design.json -> check, end to end; and trouble as a clean status.
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::RunCli;
using tausynth::test_support::TestTempDir;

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
  const TestTempDir dir;
  const std::string out = dir.File("brl.json");
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/quarter_car.toml --method brl --gamma 11 -q -o " + out), 0);
  const nlohmann::json d = Read(out);
  for (const char* k : {"certified", "method", "gamma", "tau_bar_s", "K", "margin", "certificate", "validation"})
    EXPECT_TRUE(d.contains(k)) << k;
  EXPECT_TRUE(d["certified"].get<bool>());
  EXPECT_EQ(d["method"], "brl");
  EXPECT_GT(d["margin"]["raw"].get<double>(), 0.0);
  EXPECT_TRUE(d["certificate"].contains("L"));
  EXPECT_TRUE(d["validation"]["passed"].get<bool>()) << d["validation"].dump(1);
  // The delay-free H-inf norm of the loop is at most gamma, and no gain beats the delay-free
  // optimum (about 5.16, by Riccati bisection in test/synth/brl_test.cc).
  EXPECT_LE(d["validation"]["max_hinf_norm"].get<double>(), 11.0 * (1 + 1e-6));
  EXPECT_GT(d["validation"]["max_hinf_norm"].get<double>(), 5.0);

  // check re-verifies from the stored matrices alone.
  EXPECT_EQ(Exec("check " + out + " -c " + kSrc + "/data/quarter_car.toml -q"), 0);
  // A tampered certificate fails the check.
  nlohmann::json bad = d;
  for (auto& row : bad["certificate"]["L"])
    for (auto& v : row) v = -v.get<double>();
  const std::string tampered = dir.File("brl_tampered.json");
  std::ofstream(tampered) << bad.dump();
  EXPECT_EQ(Exec("check " + tampered + " -c " + kSrc + "/data/quarter_car.toml -q"), 1);
  // An impossible margin requirement fails too.
  EXPECT_EQ(Exec("check " + out + " -c " + kSrc + "/data/quarter_car.toml --min-margin 10 -q"), 1);
}

// What a design of an unstabilisable plant says, whatever the method: the mode, before any solve.
void ExpectDiagnosed(const nlohmann::json& d, const std::string& mode, const std::string& what) {
  EXPECT_FALSE(d["certified"].get<bool>()) << what;
  ASSERT_TRUE(d["diagnosis"].is_string()) << what << ": " << d.dump(1);
  EXPECT_NE(d["diagnosis"].get<std::string>().find(mode), std::string::npos) << what << ": " << d["diagnosis"];
  EXPECT_EQ(d["certificate_message"], d["diagnosis"]) << what;
  // No solve ran: nothing was iterated and there is no certificate to check.
  EXPECT_EQ(d["solver"]["termination"], "not_run") << what;
  EXPECT_EQ(d["solver"]["solves"].get<int>(), 0) << what;
  EXPECT_EQ(d["solver"]["newton_steps"].get<int>(), 0) << what;
  EXPECT_TRUE(d["checks"].empty()) << what;
  EXPECT_TRUE(d["certificate"].empty()) << what;
  EXPECT_TRUE(d["K"].empty()) << what;
  EXPECT_TRUE(!d.contains("validation") || d["validation"].is_null()) << what;
}

TEST(DesignCli, UnstabilisablePlantIsDiagnosedBeforeAnySolve) {
  const TestTempDir dir;
  struct Case {
    const char* config;
    const char* mode;  // the sentence of the diagnosis
  };
  const Case cases[] = {
      {"unstabilisable.toml", "mode lambda = 1 (Re >= 0) is uncontrollable from u"},
      // The undamped pair +/- 1j out of reach of u, excited by w and seen by z.
      {"undamped_uncontrollable.toml", "mode lambda = 0 +/- 1j (Re >= 0) is uncontrollable from u"},
  };
  for (const Case& c : cases) {
    const std::string cfg = kSrc + "/data/examples/" + c.config;
    for (const std::string method : {"--method brl", "--method theorem1 --tau-bar 0.02",
                                     "--method bessel_legendre --tau-bar 0.02"}) {
      for (const std::string mode : {"", " --min-gamma"}) {
        const std::string what = std::string(c.config) + " " + method + mode;
        const std::string out = dir.File("diagnosed.json");
        const CliResult r = RunCli(dir, "design -c " + cfg + " " + method + mode + " -o " + out);
        EXPECT_EQ(r.code, 1) << what << ": " << r.err;
        const nlohmann::json d = Read(out);
        ExpectDiagnosed(d, c.mode, what);
        if (std::string(c.config) == "undamped_uncontrollable.toml")
          EXPECT_NE(d["diagnosis"].get<std::string>().find("makes every H-inf norm infinite"), std::string::npos)
              << d["diagnosis"];
        // The text says why, names no gain and no start.
        EXPECT_NE(r.out.find("not certified: " + std::string(c.mode)), std::string::npos) << what << ": " << r.out;
        EXPECT_NE(r.out.find("K = none (no gain designed)"), std::string::npos) << r.out;
        EXPECT_EQ(r.out.find("K = []"), std::string::npos) << r.out;
        EXPECT_EQ(r.out.find("start ,"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("solver: not_run (barrier), 0 iterations; 0 solves"), std::string::npos) << r.out;
        // check says "not certified" with the reason (exit 1), not bad input.
        const CliResult k = RunCli(dir, "check " + out);
        EXPECT_EQ(k.code, 1) << k.err;
        EXPECT_NE((k.out + k.err).find(c.mode), std::string::npos) << k.out << k.err;
      }
    }
    // The searches and a sweep point say the same, without a probe.
    for (const std::string args : {"--max-tau-bar --gamma 10", "--min-gamma --tau-bar 0.02"}) {
      const CliResult r = RunCli(dir, "search -c " + cfg + " --method theorem1 " + args + " --json -q");
      EXPECT_EQ(r.code, 1) << args << ": " << r.err;
      const nlohmann::json j = nlohmann::json::parse(r.out);
      ASSERT_TRUE(j["diagnosis"].is_string()) << j.dump(1);
      EXPECT_NE(j["diagnosis"].get<std::string>().find(c.mode), std::string::npos);
      EXPECT_EQ(j["termination"], "no_certified_point");
      EXPECT_EQ(j["solves"].get<int>(), 0);
      EXPECT_EQ(j["probe_count"].get<int>(), 0);
      EXPECT_TRUE(j["best_certified"].is_null());
      ExpectDiagnosed(j["design"], c.mode, "search " + args);
    }
    const std::string sweep_cfg = dir.File("sweep.toml");
    std::ofstream(sweep_cfg) << std::ifstream(cfg).rdbuf() << "\n[sweep]\ngamma = [5.0, 10.0]\n";
    const CliResult s = RunCli(dir, "sweep -c " + sweep_cfg + " --no-validate");
    EXPECT_EQ(s.code, 0) << s.err;  // a sweep's exit code gates on --require-all only
    std::istringstream lines(s.out);
    int n = 0;
    for (std::string line; std::getline(lines, line); ++n) ExpectDiagnosed(nlohmann::json::parse(line), c.mode, "sweep");
    EXPECT_EQ(n, 2);
    EXPECT_NE(s.err.find("not certified, no solve run: " + std::string(c.mode)), std::string::npos) << s.err;
    EXPECT_EQ(RunCli(dir, "sweep -c " + sweep_cfg + " --no-validate --require-all -q").code, 1);
  }
}

TEST(DesignCli, AGivenGainBlindToAnUnstableModeIsDiagnosed) {
  // analyze --certify of a gain that does not see the unstable mode x1 of a controllable plant
  // (A = [[0.5, 1], [0, -1]], B2 = [1; 1]: K = [0, k] has K e1 = 0): the mode stays in the loop
  // for every delay, and no certificate is sought.
  const TestTempDir dir;
  const std::string cfg = dir.File("blind.toml");
  std::ofstream(cfg) << "[plant]\ntype = \"matrices\"\nA = [[0.5, 1.0], [0.0, -1.0]]\nB1 = [[1.0], [0.0]]\n"
                        "B2 = [[1.0], [1.0]]\nC1 = [[1.0, 1.0], [0.0, 0.0]]\nD12 = [[0.0], [1.0]]\n"
                        "[design]\nmethod = \"theorem1\"\ngamma = 10.0\ntau_bar = 0.01\n";
  const CliResult r = RunCli(dir, "analyze -c " + cfg + " --gain \"0,-3\" --certify --json -q");
  EXPECT_EQ(r.code, 1) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& c = j["certify"];
  EXPECT_FALSE(c["certified"].get<bool>());
  ASSERT_TRUE(c["diagnosis"].is_string()) << c.dump(1);
  EXPECT_NE(c["diagnosis"].get<std::string>().find("mode lambda = 0.5 (Re >= 0) is unseen by the given gain K"),
            std::string::npos)
      << c["diagnosis"];
  EXPECT_EQ(c["solver"]["solves"].get<int>(), 0);
}

TEST(DesignCli, InfeasibleGammaIsNotCertified) {
  // Below the delay-free optimum (about 5.16 for the quarter car) nothing can be certified.
  const TestTempDir dir;
  const std::string out = dir.File("low_gamma.json");
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/quarter_car.toml --method brl --gamma 4 -q -o " + out), 1);
  const nlohmann::json d = Read(out);
  EXPECT_FALSE(d["certified"].get<bool>());
  EXPECT_LT(d["margin"]["raw"].get<double>(), 0.0);
  // Whatever gain came back, its true norm is above 4 (above the optimum, in fact).
  if (d["validation"]["max_hinf_norm"].is_number()) {
    EXPECT_GT(d["validation"]["max_hinf_norm"].get<double>(), 5.0);
  }
  EXPECT_FALSE(d["validation"]["hinf_within_gamma"].get<bool>());
}

TEST(DesignCli, SweepShardsCoverTheGridAndPassTheCheck) {
  // Two shards of the 3 x 2 grid of data/examples/sweep.toml: together every point once.
  const TestTempDir dir;
  const std::string a = dir.File("sweep_0.jsonl"), b = dir.File("sweep_1.jsonl");
  const std::string cfg = kSrc + "/data/examples/sweep.toml";
  ASSERT_EQ(Exec("sweep -c " + cfg + " --shard 0/2 --no-validate -q -o " + a), 0);
  ASSERT_EQ(Exec("sweep -c " + cfg + " --shard 1/2 --no-validate -q -o " + b), 0);
  std::vector<int> seen;
  for (const std::string& f : {a, b}) {
    std::ifstream in(f);
    for (std::string line; std::getline(in, line);) {
      const nlohmann::json j = nlohmann::json::parse(line);
      const int index = j["point"]["index"].get<int>();
      seen.push_back(index);
      EXPECT_TRUE(j.contains("certified") && j.contains("K") && j.contains("certificate"));
      // The grid is gamma-major: index = 2 i_gamma + i_tau_bar over [9, 11, 15] x [0.010, 0.026];
      // Theorem 1 certifies every point (min gamma at 26 ms is about 8.7).
      ASSERT_GE(index, 0);
      ASSERT_LT(index, 6);
      EXPECT_DOUBLE_EQ(j["gamma"].get<double>(), (std::vector<double>{9.0, 11.0, 15.0})[index / 2]) << index;
      EXPECT_DOUBLE_EQ(j["tau_bar_s"].get<double>(), (std::vector<double>{0.010, 0.026})[index % 2]) << index;
      EXPECT_TRUE(j["certified"].get<bool>()) << index;
      EXPECT_GT(j["margin"]["raw"].get<double>(), 0.0) << index;
    }
    // Every certified point re-verifies from its stored matrices (and plant); against the
    // config's grid one shard alone is incomplete.
    EXPECT_EQ(Exec("check " + f + " -q"), 0) << f;
    EXPECT_EQ(Exec("check " + f + " -c " + cfg + " -q"), 1) << f;
  }
  const std::string all = dir.File("sweep.jsonl");
  ASSERT_EQ(Exec("merge -c " + cfg + " " + a + " " + b + " -q -o " + all), 0);
  EXPECT_EQ(Exec("check " + all + " -c " + cfg + " -q"), 0);
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(Exec("sweep -c " + cfg + " --shard 2/2 -q"), 2);  // bad shard: usage error
}

TEST(DesignCli, WarningsSayWhatTheNumbersDoNot) {
  const TestTempDir dir;
  auto codes = [](const nlohmann::json& d) {
    std::vector<std::string> c;
    for (const auto& w : d["warnings"]) c.push_back(w["code"].get<std::string>());
    return c;
  };
  auto has = [&](const nlohmann::json& d, const std::string& code) {
    const auto c = codes(d);
    return std::find(c.begin(), c.end(), code) != c.end();
  };
  // The quarter car's BRL optimum: K ~ -1.6e8, a delay margin of about 0.07 ms against the open
  // loop's 1/rho(A) of about 33 ms.
  const std::string brl = dir.File("brl.json");
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/quarter_car.toml --method brl --min-gamma -q -o " + brl), 0);
  const nlohmann::json b = Read(brl);
  ASSERT_TRUE(b["validation"]["delay_margin_s"].is_number());
  EXPECT_LT(b["validation"]["delay_margin_s"].get<double>(), 3e-4);
  EXPECT_TRUE(has(b, "low_delay_margin")) << b["warnings"].dump();
  EXPECT_FALSE(has(b, "unbounded_gain_infimum")) << "D12 has full column rank on the quarter car";
  // Theorem 1 at the paper's point: a delay margin of ~149 ms, no warning.
  const std::string t1 = dir.File("t1.json");
  ASSERT_EQ(Exec("design -c " + kSrc + "/data/quarter_car.toml -q -o " + t1), 0);
  EXPECT_TRUE(Read(t1)["warnings"].empty()) << Read(t1)["warnings"].dump();
  // Cheap control (D12 = 0): the min-gamma infimum needs unbounded gains.
  const std::string cfg = dir.File("cheap.toml");
  std::ofstream(cfg) << "[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [-2.0, -0.3]]\nB1 = [[0.0], [1.0]]\n"
                        "B2 = [[0.0], [1.0]]\nC1 = [[1.0, 0.0]]\nD12 = [[0.0]]\n";
  const std::string cheap = dir.File("cheap.json");
  ASSERT_EQ(Exec("design -c " + cfg + " --method brl --min-gamma --no-validate -q -o " + cheap), 0);
  EXPECT_TRUE(has(Read(cheap), "unbounded_gain_infimum")) << Read(cheap)["warnings"].dump();
}

}  // namespace

namespace {

double CertMargin(const nlohmann::json& d) { return d["certificate_margin"]["scaled"].get<double>(); }

}  // namespace

TEST(DesignCli, MinMarginGivesTheSmallestGammaWhoseCertificateKeepsIt) {
  const TestTempDir dir;
  const std::string qc = kSrc + "/data/quarter_car.toml";
  const std::string plain = dir.File("plain.json"), target = dir.File("target.json");
  ASSERT_EQ(Exec("design -c " + qc + " --method brl --min-gamma -q -o " + plain), 0);
  const nlohmann::json p = Read(plain);
  const double M = 1e-3;
  ASSERT_LT(CertMargin(p), M) << "the min-gamma point sits on the margin floor";
  ASSERT_EQ(Exec("design -c " + qc + " --method brl --min-gamma --min-margin 1e-3 -q -o " + target), 0);
  const nlohmann::json t = Read(target);
  EXPECT_TRUE(t["certified"].get<bool>());
  EXPECT_GE(CertMargin(t), M);
  EXPECT_GT(t["gamma"].get<double>(), p["gamma"].get<double>());
  EXPECT_EQ(t["margin_target"]["min_margin"].get<double>(), M);
  EXPECT_TRUE(t["margin_target"]["met"].get<bool>());
  // check re-verifies it from the file with the same gate; the plain design fails that gate.
  EXPECT_EQ(Exec("check " + target + " --min-margin 1e-3 -q"), 0);
  EXPECT_EQ(Exec("check " + plain + " --min-margin 1e-3 -q"), 1);
  // Just below the gamma found (twice the search's tolerance), a fixed-gamma design misses it.
  char g[64];
  std::snprintf(g, sizeof g, "%.12g", t["gamma"].get<double>() * (1.0 - 2e-3));
  const std::string below = dir.File("below.json");
  EXPECT_EQ(Exec("design -c " + qc + " --method brl --gamma " + g + " --tau-bar 0 --min-margin 1e-3 -q -o " + below), 1);
  const nlohmann::json b = Read(below);
  EXPECT_TRUE(b["certified"].get<bool>());
  EXPECT_LT(CertMargin(b), M);
  EXPECT_FALSE(b["margin_target"]["met"].get<bool>());
}

TEST(DesignCli, MinMarginFromTheConfigAtAFixedGamma) {
  const TestTempDir dir;
  const std::string cfg = dir.File("cfg.toml");
  std::ofstream(cfg) << "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"theorem1\"\ngamma = 11.0\n"
                        "tau_bar = 0.026\nmin_margin = 0.5\n";
  const std::string out = dir.File("d.json");
  // Certified at gamma = 11, 26 ms, but far from a scaled margin of 0.5: exit 1, and it says so.
  ASSERT_EQ(Exec("design -c " + cfg + " -q -o " + out), 1);
  const nlohmann::json d = Read(out);
  EXPECT_TRUE(d["certified"].get<bool>());
  EXPECT_LT(CertMargin(d), 0.5);
  EXPECT_FALSE(d["margin_target"]["met"].get<bool>());
  // The flag overrides the key: 0 = certified is enough.
  EXPECT_EQ(Exec("design -c " + cfg + " --min-margin 0 -q -o " + out), 0);
}

// Every design result names its worst case by the true norm, plain state feedback on one plant
// too: the nominal plant, the worst delay on [0, tau_bar] and sim's norm there, the same figure
// as the validation's maximum over [0, tau_bar]; tau = 0 for the delay-free BRL.
TEST(DesignCli, PlainStateFeedbackReportsItsWorstCase) {
  const TestTempDir dir;
  struct Case {
    std::string flags;
    double tau_bar;
  };
  for (const Case& c : {Case{"--method theorem1 --gamma 11 --tau-bar 0.026", 0.026}, Case{"--method brl --gamma 11", 0.0}}) {
    const std::string out = dir.File("wc.json");
    const CliResult r = RunCli(dir, "design -c " + kSrc + "/data/quarter_car.toml " + c.flags + " -q -o " + out);
    ASSERT_EQ(r.code, 0) << c.flags << "\n" << r.err;
    const nlohmann::json d = Read(out);
    ASSERT_TRUE(d.contains("worst_case") && d["worst_case"].is_object()) << c.flags;
    const nlohmann::json& w = d["worst_case"];
    EXPECT_EQ(w["plant"], "nominal") << c.flags;
    EXPECT_EQ(w["plant_index"], 0) << c.flags;
    const double tau = w["tau_s"].get<double>(), norm = w["norm"].get<double>();
    EXPECT_GE(tau, 0.0) << c.flags;
    EXPECT_LE(tau, c.tau_bar + 1e-12) << c.flags;
    EXPECT_GT(norm, 5.0) << c.flags;  // no gain beats the delay-free optimum (about 5.16)
    EXPECT_LT(norm, 11.0) << c.flags;  // certified at gamma = 11
    EXPECT_NEAR(norm, d["validation"]["max_hinf_norm"].get<double>(), 1e-6 * norm) << c.flags;
    EXPECT_NE(r.out.find("worst case (true norm): plant nominal, tau "), std::string::npos) << r.out;
  }
}

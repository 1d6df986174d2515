// tausynth reproduce: everything the paper shows, recomputed into one folder, with the printed
// values beside ours (summary.md), and more than the paper: the certified largest tau_bar and
// smallest gamma of Theorem 1, the fixed-gain bracket of the published gain, and the frontier.
//
//   tables_exact.json, tables_monte_carlo.json   Tables 1-3 (closed and open loop) vs print
//   analyze_controller_{I,II}.json              exact delay margins (Section 5.1-5.2 observations)
//   bump_tau{0,24}ms_<case>.csv                 Figs. 2-7 (open loop, Controller I, II, re-design)
//   rms_ratio_vs_tau.csv                        Figs. 8-12 (exact RMS ratios vs tau, Controller I)
//   design_theorem1.json, design_brl.json       Theorem 1 at gamma = 11, tau_bar = 26 ms; the BRL
//   certify_controller_I.json                   Theorem 1 with the published gain fixed
//   search_max_tau_bar.json, search_min_gamma.json, search_fixed_gain_tau_bar.json, frontier.{json,csv},
//   frontier_bessel_legendre.{json,csv}

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "app.h"
#include "command_support.h"
#include "design_flags.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/road_input.h"
#include "search_print.h"
#include "tausynth/contract/search_json.h"
#include "tables_support.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/exact_rms.h"

namespace tausynth::cli {
namespace {

struct ReproduceOptions {
  CommonOptions common;
  std::string out_dir = "out/paper";
  int runs = 100;
  bool skip_search = false;
  int frontier_points = 20;
  int bessel_legendre_points = 6;
};

class Reporter {
 public:
  Reporter(std::string dir, bool quiet) : dir_(std::move(dir)), quiet_(quiet), t0_(std::chrono::steady_clock::now()) {}
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  void Json(const std::string& name, const nlohmann::json& j) { WriteFileAtomic(Path(name), j.dump(2) + "\n"); }
  void Step(const std::string& what) {
    if (quiet_) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr, "[reproduce %6.1f s] %s\n", s, what.c_str());
  }
  std::ostringstream md;

 private:
  std::string dir_;
  bool quiet_;
  std::chrono::steady_clock::time_point t0_;
};

void WriteBump(const Config& config, const Eigen::MatrixXd& K, double tau, const std::string& path) {
  const double dt = config.simulation.dt_s;
  Config c = config;
  c.road.type = "bump";
  c.road.bump_height_m = 0.1;
  c.road.bump_length_m = 2.0;
  c.road.bump_speed_m_s = 12.5;
  const RoadInput road = MakeRoadInput(c, "bump", dt, 3.0, 0, 1);
  sim::SimulatorOptions so;
  so.dt_s = dt;
  so.duration_s = 3.0;
  const sim::SimulationResult r = sim::Simulate(c.plant.dynamics, c.plant.physical, K, tau, road.w, so);
  std::ostringstream csv;
  csv.precision(9);
  csv << "t_s,zr_m";
  for (const auto& n : c.plant.physical.names) csv << "," << n;
  csv << "\n";
  for (long k = 0; k < r.t_s.size(); ++k) {
    csv << r.t_s[k] << "," << (k < road.zr_m.size() ? road.zr_m[k] : NAN);
    for (int i = 0; i < r.y.rows(); ++i) csv << "," << r.y(i, k);
    csv << "\n";
  }
  WriteFileAtomic(path, csv.str());
}

double Num(const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); }

int RunReproduce(const ReproduceOptions& o) {
  // Every argument is checked before the first file is written.
  const GivenFlags& given = o.common.given;
  Config config = LoadConfigOrDefault(o.common.config_path);
  if (config.plant.type != "quarter_car") throw UsageError("reproduce: needs the quarter-car config (data/quarter_car.toml)");
  CheckIntRange(o.runs, 1, 1000000, "--runs");
  given.RefuseUnless(!o.skip_search, {"--frontier-points", "--bessel-legendre-points"}, "with --skip-search");
  CheckIntRange(o.frontier_points, 2, 1000, "--frontier-points");
  CheckIntRange(o.bessel_legendre_points, 0, 1000, "--bessel-legendre-points");
  if (o.out_dir.empty()) throw UsageError("--out: give a folder");
  {
    struct stat st;
    if (::stat(o.out_dir.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) throw UsageError("--out " + o.out_dir + ": exists and is not a folder");
      if (::access(o.out_dir.c_str(), W_OK | X_OK) != 0) throw UsageError("--out " + o.out_dir + ": the folder is not writable");
    } else {
      std::string parent = o.out_dir.substr(0, o.out_dir.find_last_of('/') == std::string::npos ? 0 : o.out_dir.find_last_of('/'));
      if (parent.empty()) parent = o.out_dir[0] == '/' ? "/" : ".";
      if (::stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
        throw UsageError("--out " + o.out_dir + ": its parent folder " + parent + " does not exist");
      if (::access(parent.c_str(), W_OK | X_OK) != 0) throw UsageError("--out " + o.out_dir + ": cannot create it in " + parent);
    }
  }
  ::mkdir(o.out_dir.c_str(), 0755);
  struct stat st;
  if (::stat(o.out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) throw UsageError("--out: cannot create folder " + o.out_dir);
  Reporter rep(o.out_dir, o.common.quiet);
  const Eigen::MatrixXd K1 = sim::PaperControllerI();
  const Eigen::MatrixXd K2 = sim::PaperControllerII();
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(1, 4);
  const auto& g = config.plant.dynamics;
  int failures = 0;
  auto& md = rep.md;
  md << "# Reproduction of the paper's results\n\n"
     << "Plant: quarter car of Section 5 (Eq. 3 with row 4 over m_u), alpha = " << config.plant.alpha
     << ", beta = " << config.plant.beta << ". Config: `" << config.path << "`.\n\n";

  // 1. Delay margins of the published gains.
  rep.Step("delay margins of Controllers I and II");
  md << "## Delay margins of the published gains (exact crossing analysis)\n\n| gain | delay margin | paper |\n|---|---|---|\n";
  double margin[2];
  for (int c = 0; c < 2; ++c) {
    sim::DelayMarginOptions mo;
    mo.tau_max_s = 0.5;
    const auto m = sim::ComputeDelayMargin(g, c == 0 ? K1 : K2, mo);
    margin[c] = m.delay_margin_s;
    nlohmann::json j = Envelope("analyze", config);
    j["K"] = MatrixToJson(c == 0 ? K1 : K2);
    j["delay_margin_s"] = NumberOrNull(m.delay_margin_s);
    nlohmann::json iv = nlohmann::json::array();
    for (const auto& x : m.stable_intervals_s) iv.push_back({x[0], x[1]});
    j["stable_intervals_s"] = iv;
    j["tau_max_s"] = mo.tau_max_s;
    rep.Json(c == 0 ? "analyze_controller_I.json" : "analyze_controller_II.json", j);
    md << "| Controller " << (c == 0 ? "I" : "II") << " | " << Ms(m.delay_margin_s, 1) << " | "
       << (c == 0 ? "stable and performing until about 140 ms" : "bump response diverges at 24 ms") << " |\n";
  }
  if (!(margin[0] > 0.10 && margin[0] < 0.20) || !(margin[1] < 0.024)) ++failures;

  // 2. Tables 1-3.
  md << "\n## Tables 1-3 (RMS; accel m/s^2, deflections cm)\n\n";
  const double period_s = config.road.segment_length_m / config.road.speed_m_s;  // l / v0
  for (const char* method : {"exact", "exact_finite", "monte_carlo"}) {
    rep.Step(std::string("Tables 1-3, ") + method);
    TablesRequest req;
    req.method = method;
    // The printed tables match the expectation over one road period T = l/v0 (Eq. 35's text).
    if (std::string(method) == "exact_finite") req.horizon_s = period_s;
    req.runs = o.runs;
    req.seed = config.simulation.seed;
    req.printed_path = DataDir() + "/paper/tables.csv";
    req.quiet = o.common.quiet;
    nlohmann::json t = Envelope("tables", config, {req.seed});
    t.update(ComputeTablesJson(config, K1, req));
    rep.Json(std::string("tables_") + method + ".json", t);
    md << "- " << method << (std::string(method) == "exact" ? " (steady state)" : std::string(method) == "exact_finite" ? " (T = l/v0 = 5 s, from rest)" : " (100 runs, T = 100 s)") << ": largest |closed loop - print| = " << Num(t["max_abs_closed_loop_difference"])
       << ", largest open-loop relative difference = " << 100 * Num(t["max_open_loop_relative_difference"])
       << " %, " << Num(t["wall_s"]) << " s\n";
    if (std::string(method) == "exact_finite") {
      if (Num(t["max_abs_closed_loop_difference"]) > 0.011) ++failures;
    }
    if (std::string(method) == "exact") {
      md << "\n| table | Sg0 (10^-6 m^3) | tau (ms) | open | paper | closed | paper | diff |\n|---|---|---|---|---|---|---|---|\n";
      for (const auto& c : t["cells"]) {
        char row[256];
        std::snprintf(row, sizeof row, "| %d | %.0f | %.0f | %.3f | %.2f | %.3f | %.2f | %+.3f |\n", c["table"].get<int>(),
                      1e6 * Num(c["Sg0"]), 1e3 * Num(c["tau_s"]), Num(c["open_loop"]), Num(c["paper_open_loop"]),
                      Num(c["closed_loop"]), Num(c["paper_closed_loop"]), Num(c["closed_loop_difference"]));
        md << row;
      }
      md << "\n";
    }
  }

  // 3. Bump responses, Figs. 2-7.
  rep.Step("bump responses (Figs. 2-7)");
  for (int tau_ms : {0, 24}) {
    const double tau = tau_ms * 1e-3;
    WriteBump(config, K0, tau, rep.Path("bump_tau" + std::to_string(tau_ms) + "ms_open_loop.csv"));
    WriteBump(config, K1, tau, rep.Path("bump_tau" + std::to_string(tau_ms) + "ms_controller_I.csv"));
    WriteBump(config, K2, tau, rep.Path("bump_tau" + std::to_string(tau_ms) + "ms_controller_II.csv"));
  }

  // 4. RMS ratios vs tau, Figs. 8-12 (exact; the ratios do not depend on Sg0: RMS scales with sqrt(Sg0)).
  rep.Step("RMS ratios vs tau (Figs. 8-12)");
  {
    const roads::HarmonicRoadParams road = HarmonicRoadFromConfig(config.road);
    const auto out = config.plant.physical.Select({0, 1, 2});
    const auto open = sim::ExactSteadyStateRmsOpenLoop(g, out, road);
    const auto zero = sim::ExactSteadyStateRms(g, out, K1, 0.0, road);
    std::ostringstream csv;
    csv.precision(8);
    csv << "tau_s,accel_ratio0,susp_defl_ratio0,tyre_defl_ratio0,accel_ratio_open,susp_defl_ratio_open,tyre_defl_ratio_open\n";
    double better_until = 0;
    bool still_better = true;
    for (int i = 0; i <= 100; ++i) {
      const double tau = 0.002 * i;
      const bool stable = tau < margin[0];
      const auto r = sim::ExactSteadyStateRms(g, out, K1, tau, road);
      csv << tau;
      for (int q = 0; q < 3; ++q) csv << "," << (stable ? r.rms[q] / zero.rms[q] : NAN);
      bool better = stable;
      for (int q = 0; q < 3; ++q) {
        const double ratio = stable ? r.rms[q] / open.rms[q] : NAN;
        csv << "," << ratio;
        better = better && ratio < 1;
      }
      csv << "\n";
      if (still_better && better) better_until = tau;
      else still_better = false;
    }
    WriteFileAtomic(rep.Path("rms_ratio_vs_tau.csv"), csv.str());
    md << "## RMS ratios (Figs. 8-12)\n\nWith Controller I every ratio J_i(tau)/J_i0 stays below 1 up to tau = "
       << Ms(better_until, 0) << " (paper: about 80 ms); the loop is stable up to " << Ms(margin[0], 1)
       << " (paper: about 140 ms).\n\n";
  }

  // 5. Designs at the paper's point.
  rep.Step("Theorem 1 design at gamma = 11, tau_bar = 26 ms");
  md << "## Designs\n\n| design | certified | margin (relative) | delay margin | max true H-inf norm on [0, tau_bar] |\n|---|---|---|---|---|\n";
  const synth::Plant plant = ToSynthPlant(config.plant);
  const synth::DesignOptions dopts = MakeDesignOptions(config, SolverSettings{});
  Eigen::MatrixXd K_new;
  auto design_row = [&](const std::string& name, const nlohmann::json& d) {
    const auto& v = d["validation"];
    md << "| " << name << " | " << (d["certified"].get<bool>() ? "yes" : "**no**") << " | " << d["margin"]["relative"].dump()
       << " | " << (v.is_null() || v["delay_margin_s"].is_null() ? "-" : Ms(Num(v["delay_margin_s"]), 1)) << " | "
       << (v.is_null() ? "-" : v["max_hinf_norm"].dump()) << " |\n";
  };
  {
    const synth::DesignResult r = synth::Design(plant, "theorem1", 11.0, 0.026, dopts);
    nlohmann::json j = Envelope("design", config, {1});
    nlohmann::json d = DesignToJson(r);
    if (!AttachValidation(config, r, &d)) ++failures;
    j.update(d);
    rep.Json("design_theorem1.json", j);
    design_row("Theorem 1, gamma 11, tau_bar 26 ms, K = " + d["K"].dump(), d);
    if (!r.certified) ++failures;
    K_new = r.K;
  }
  rep.Step("BRL design at gamma = 11");
  {
    const synth::DesignResult r = synth::Design(plant, "brl", 11.0, 0.0, dopts);
    nlohmann::json j = Envelope("design", config, {1});
    nlohmann::json d = DesignToJson(r);
    if (!AttachValidation(config, r, &d)) ++failures;
    j.update(d);
    rep.Json("design_brl.json", j);
    design_row("BRL, gamma 11, K = " + d["K"].dump(), d);
    if (!r.certified) ++failures;
  }
  rep.Step("Theorem 1 with the published Controller I gain fixed");
  {
    nlohmann::json j = Envelope("analyze", config);
    const int code = CertifyGainJson(config, K1, 0.026, 11.0, &j);
    rep.Json("certify_controller_I.json", j);
    md << "| Controller I (published), Theorem 1 with K fixed, gamma 11, tau_bar 26 ms | "
       << (code == 0 ? "yes" : "**no**") << " | " << j["margin"]["relative"].dump() << " | " << Ms(margin[0], 1) << " | - |\n";
    if (code != 0) ++failures;
  }
  if (K_new.size() == 4) {
    WriteBump(config, K_new, 0.0, rep.Path("bump_tau0ms_theorem1_design.csv"));
    WriteBump(config, K_new, 0.024, rep.Path("bump_tau24ms_theorem1_design.csv"));
  }

  // 6. Searches and the frontier.
  if (!o.skip_search) {
    SearchRequest req;

    req.gamma = 11.0;
    req.tau_bar_s = 0.026;
    md << "\n## Searches (beyond the paper)\n\n";
    rep.Step("largest certified tau_bar at gamma = 11");
    nlohmann::json s1 = Envelope("search", config, {1});
    s1.update(SearchMaxTauBar(config, req));
    rep.Json("search_max_tau_bar.json", s1);
    md << "- Largest tau_bar certified by Theorem 1 at gamma = 11: " << Ms(Num(s1["best_certified"]), 2)
       << " (not found beyond " << Ms(Num(s1["not_found_beyond"]), 2) << "; paper: 26 ms), " << s1["probe_count"].get<int>()
       << " probes, " << s1["solves"].get<int>() << " NLP solves, " << Num(s1["wall_s"]) << " s.\n";
    rep.Step("smallest certified gamma at tau_bar = 26 ms");
    nlohmann::json s2 = Envelope("search", config, {1});
    s2.update(SearchMinGamma(config, req));
    rep.Json("search_min_gamma.json", s2);
    md << "- Smallest gamma certified by Theorem 1 at tau_bar = 26 ms: " << Num(s2["best_certified"]) << " (not found below "
       << Num(s2["not_found_beyond"]) << "; paper: 11), " << s2["probe_count"].get<int>() << " probes, "
       << s2["solves"].get<int>() << " NLP solves, " << Num(s2["wall_s"]) << " s.\n";
    rep.Step("largest tau_bar certified for the published Controller I gain");
    SearchRequest fixed = req;
    fixed.K = K1;
    nlohmann::json s3 = Envelope("search", config, {1});
    s3.update(SearchMaxTauBar(config, fixed));
    rep.Json("search_fixed_gain_tau_bar.json", s3);
    md << "- Published Controller I gain, Theorem 1 with K fixed at gamma = 11: certified up to "
       << Ms(Num(s3["best_certified"]), 2) << ", not beyond " << Ms(Num(s3["not_found_beyond"]), 2)
       << " (exact delay margin " << Ms(margin[0], 1) << ").\n";
    rep.Step("gamma-tau_bar frontier");
    SearchRequest fr = req;
    fr.points = o.frontier_points;
    fr.tau_bar_max_s = s1["best_certified"].is_null() ? 0.05 : Num(s1["best_certified"]);
    nlohmann::json f = Envelope("search", config, {1});
    f.update(Frontier(config, fr));
    rep.Json("frontier.json", f);
    WriteFileAtomic(rep.Path("frontier.csv"), FrontierCsv(f));
    md << "- Frontier gamma_min(tau_bar): " << f["certified_points"].get<int>() << " of " << f["points"].size()
       << " points certified on [0, " << Ms(fr.tau_bar_max_s, 1) << "] (`frontier.csv`), " << Num(f["wall_s"]) << " s.\n";
    if (o.bessel_legendre_points >= 2) {
      // The same frontier by the bessel_legendre method (gains on the true norm, certified by the
      // hierarchy), on the same range, for the comparison plot.
      rep.Step("gamma-tau_bar frontier, bessel_legendre");
      SearchRequest bl = fr;
      bl.method = "bessel_legendre";
      bl.points = o.bessel_legendre_points;
      nlohmann::json fb = Envelope("search", config, {1});
      fb.update(Frontier(config, bl));
      rep.Json("frontier_bessel_legendre.json", fb);
      WriteFileAtomic(rep.Path("frontier_bessel_legendre.csv"), FrontierCsv(fb));
      md << "- Frontier by bessel_legendre: " << fb["certified_points"].get<int>() << " of " << fb["points"].size()
         << " points certified (`frontier_bessel_legendre.csv`), " << Num(fb["wall_s"]) << " s.\n";
    }
  }
  md << "\nChecks that failed: " << failures << ".\n";
  WriteFileAtomic(rep.Path("summary.md"), md.str());
  rep.Step("done: " + rep.Path("summary.md"));
  if (!o.common.quiet) std::fputs(md.str().c_str(), stdout);
  return failures == 0 ? kExitOk : kExitNotCertified;
}

}  // namespace

void AddReproduceCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* sub = app.add_subcommand("reproduce",
      "Reproduce the paper's tables, figures and designs into one folder\n"
      "Reproduce the paper into one folder: Tables 1-3 (exact and Monte Carlo) beside print, the\n"
      "delay margins of the published gains, the bump responses (Figs. 2-7), the RMS ratios\n"
      "(Figs. 8-12), the Theorem 1 and BRL designs with certificates and validation, and the\n"
      "searches (largest tau_bar, smallest gamma, fixed-gain bracket, frontier). Writes summary.md.\n"
      "scripts/reproduce runs this and then plots the figures.\n"
      "Example: tausynth reproduce -c data/quarter_car.toml --out out/paper");
  CommonFlagsSpec spec;
  spec.json = false;    // writes a folder of files
  spec.output = false;  // --out names the folder
  AddCommonOptions(sub, &o->common, spec);
  sub->add_option("--out", o->out_dir, "output folder (default out/paper; its parent must exist)");
  sub->add_option("--runs", o->runs, "Monte Carlo draws per table cell, >= 1 (default 100)");
  sub->add_option("--frontier-points", o->frontier_points, "points of the frontier, in [2, 1000] (default 20)");
  sub->add_option("--bessel-legendre-points", o->bessel_legendre_points,
                  "points of the bessel_legendre frontier on the same range, in [0, 1000] (default 6; 0 or 1 skips it)");
  sub->add_flag("--skip-search", o->skip_search, "skip the searches and the frontier");
  sub->callback([run, o]() { *run = [o]() { return RunReproduce(*o); }; });
}

}  // namespace tausynth::cli

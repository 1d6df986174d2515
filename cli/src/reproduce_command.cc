// tausynth reproduce: everything the paper shows, recomputed into one folder, with the printed
// values beside ours (summary.md), and more than the paper: the certified largest tau_bar and
// smallest gamma of Theorem 1, the fixed-gain bracket of the published gain, and the frontier.
//
//   tables_exact.json, tables_monte_carlo.json   Tables 1-3 (closed and open loop) vs print
//   analyze_controller_{I,II}.json              exact delay margins (Section 5.1-5.2 observations)
//   bump_tau{0,24}ms_<case>.csv                 Figs. 2-7 (open loop, Controller I, II, re-design)
//   rms_ratio_vs_tau.csv                        Figs. 8-12 (exact RMS ratios vs tau, Controller I)
//   rms_ratio_monte_carlo.csv                   Figs. 10-12 (seeded Monte Carlo, four roughness levels)
//   fig02_....png ... fig12_....png             the figures, drawn by plot_figures.py (figure_plotter.h)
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
#include "tausynth/contract/problem_config.h"
#include "command_support.h"
#include "design_flags.h"
#include "figure_plotter.h"
#include "reproduce_figures.h"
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
  bool no_figures = false;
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

// The largest |y| of each physical output over the whole bump run and over its last second.
struct BumpPeaks {
  Eigen::VectorXd peak, late_peak;
};

BumpPeaks WriteBump(const Config& config, const Eigen::MatrixXd& K, double tau, const std::string& path) {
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
  BumpPeaks p;
  p.peak = Eigen::VectorXd::Zero(r.y.rows());
  p.late_peak = p.peak;
  for (long k = 0; k < r.t_s.size(); ++k) {
    for (int i = 0; i < r.y.rows(); ++i) {
      const double a = std::abs(r.y(i, k));
      p.peak[i] = std::max(p.peak[i], std::isfinite(a) ? a : INFINITY);
      if (r.t_s[k] >= so.duration_s - 1.0) p.late_peak[i] = std::max(p.late_peak[i], std::isfinite(a) ? a : INFINITY);
    }
  }
  return p;
}

std::string Fixed(double v, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

double Num(const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); }

int RunReproduce(const ReproduceOptions& o) {
  // Every argument is checked before the first file is written.
  const GivenFlags& given = o.common.given;
  Config config = LoadConfigOrDefault(o.common.config_path);
  RefuseProblemSections(config, "reproduce");
  if (config.plant.type != "quarter_car") throw UsageError("reproduce: needs the quarter-car config (data/quarter_car.toml)");
  CheckIntRange(o.runs, 1, 1000000, "--runs");
  given.RefuseUnless(!o.skip_search, {"--frontier-points", "--bessel-legendre-points"}, "with --skip-search");
  CheckIntRange(o.frontier_points, 2, 1000, "--frontier-points");
  CheckIntRange(o.bessel_legendre_points, 0, 1000, "--bessel-legendre-points");
  if (!o.no_figures) PlotInterpreter();  // refuses a TAUSYNTH_PYTHON set but empty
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
  // The details, section by section; the item-by-item comparison with the paper comes first.
  auto& md = rep.md;
  std::ostringstream items;
  auto item = [&items](const std::string& what, const std::string& paper, const std::string& ours, const std::string& files) {
    items << "| " << what << " | " << paper << " | " << ours << " | " << files << " |\n";
  };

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
  std::string table_diffs;
  double reduction_lo[3] = {INFINITY, INFINITY, INFINITY}, reduction_hi[3] = {-INFINITY, -INFINITY, -INFINITY};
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
    const std::string label = std::string(method) == "exact" ? "exact steady state"
                              : std::string(method) == "exact_finite" ? "exact expectation over T = l/v0 = 5 s from rest"
                                                                      : "Monte Carlo, " + std::to_string(o.runs) + " runs of T = 100 s";
    md << "- " << label << ": largest |closed loop - print| = " << Num(t["max_abs_closed_loop_difference"])
       << ", largest open-loop relative difference = " << 100 * Num(t["max_open_loop_relative_difference"])
       << " %, " << Num(t["wall_s"]) << " s (`tables_" << method << ".json`)\n";
    table_diffs += (table_diffs.empty() ? "" : "; ") + label + ": " + Fixed(Num(t["max_abs_closed_loop_difference"]), 3);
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
        // The text under the tables: the reduction relative to the open loop at tau = 20 ms.
        const int tb = c["table"].get<int>();
        if (std::abs(Num(c["tau_s"]) - 0.020) < 1e-9 && tb >= 1 && tb <= 3) {
          const double red = 1.0 - Num(c["closed_loop"]) / Num(c["open_loop"]);
          reduction_lo[tb - 1] = std::min(reduction_lo[tb - 1], red);
          reduction_hi[tb - 1] = std::max(reduction_hi[tb - 1], red);
        }
      }
      md << "\n";
    }
  }
  item("Tables 1-3", "RMS values, mean of 100 random roads of T = 100 s (`data/paper/tables.csv`)",
       "largest closed-loop difference from print: " + table_diffs, "`tables_exact.json`, `tables_exact_finite.json`, `tables_monte_carlo.json`");
  auto range_pct = [&](int i) {
    return Fixed(100 * reduction_lo[i], 1) + (std::abs(reduction_hi[i] - reduction_lo[i]) < 5e-4 ? "" : "-" + Fixed(100 * reduction_hi[i], 1)) + " %";
  };
  item("Text under Tables 1-3", "at tau = 20 ms, for every roughness, the RMS acceleration is about 40 % below the open loop, the suspension deflection about 35 %, the tyre deflection about 24 %",
       "exact steady state at 20 ms: " + range_pct(0) + ", " + range_pct(1) + ", " + range_pct(2) + " below the open loop",
       "`tables_exact.json`");

  // 3. Bump responses, Figs. 2-7.
  rep.Step("bump responses (Figs. 2-7)");
  BumpPeaks peaks[2][3];
  for (int t = 0; t < 2; ++t) {
    const int tau_ms = t == 0 ? 0 : 24;
    const double tau = tau_ms * 1e-3;
    const std::string pre = "bump_tau" + std::to_string(tau_ms) + "ms_";
    peaks[t][0] = WriteBump(config, K0, tau, rep.Path(pre + "open_loop.csv"));
    peaks[t][1] = WriteBump(config, K1, tau, rep.Path(pre + "controller_I.csv"));
    peaks[t][2] = WriteBump(config, K2, tau, rep.Path(pre + "controller_II.csv"));
  }
  {
    auto peak3 = [&](int t, int q, double scale, int digits) {
      return Fixed(scale * peaks[t][0].peak[q], digits) + " / " + Fixed(scale * peaks[t][1].peak[q], digits) + " / " +
             Fixed(scale * peaks[t][2].peak[q], digits);
    };
    item("Figs. 2-4", "bump (Eq. 30), tau = 0: better responses for both closed loops than the open loop; Controller I similar to Controller II",
         "largest absolute value, open loop / Controller I / Controller II: acceleration " + peak3(0, 0, 1, 2) +
             " m/s^2; suspension deflection " + peak3(0, 1, 100, 2) + " cm; tyre deflection " + peak3(0, 2, 100, 2) + " cm",
         "`fig02..04_*.png`, `bump_tau0ms_*.csv`");
    item("Figs. 5-7", "bump, tau = 24 ms: Controller II becomes unstable, Controller I still stabilises",
         "largest absolute acceleration in the last second of 3 s: Controller I " + Fixed(peaks[1][1].late_peak[0], 4) + ", Controller II " +
             Fixed(peaks[1][2].late_peak[0], 4) + " m/s^2 (its largest over the whole run: " + Fixed(peaks[1][2].peak[0], 2) +
             "); delay margins " + Ms(margin[0], 2) + " and " + Ms(margin[1], 2),
         "`fig05..07_*.png`, `bump_tau24ms_*.csv`");
  }

  // 4. RMS ratios vs tau, Figs. 8-12: the exact curve (independent of S_g0: the RMS scales with
  // sqrt(S_g0)) and the seeded Monte Carlo of four roughness levels.
  rep.Step("RMS ratios vs tau (Figs. 8-12)");
  const RatioFigureFacts rf = WriteRatioFigureData(config, K1, o.runs, o.out_dir, o.common.quiet);
  {
    const auto& e = rf.exact;
    const std::string mc = std::to_string(rf.runs) + " runs, T = " + Fixed(rf.duration_s, 0) + " s";
    item("Fig. 8", "\"no significant degradation in the performance up to the obtained maximal time-delay (26 ms)\"",
         "largest tau with every J_i(tau)/J_i(0) <= 1.1: " + Ms(e.no_degradation_until_s, 2) + " (exact); " +
             Ms(rf.mc_no_degradation_until_s, 0) + " on the 10 ms grid of the Monte Carlo (" + mc + ")",
         "`fig08_rms_ratio_to_tau0.png`, `rms_ratio_vs_tau.csv`");
    item("Fig. 8", "\"as the time-delay exceeds about 140 ms, the degradation of the control performance increases\"",
         "J_1(tau)/J_1(0) passes 2 at " + Ms(e.accel_ratio_two_at_s, 2) + " (exact); the loop is stable up to " +
             Ms(e.delay_margin_s, 2),
         "`fig08_rms_ratio_to_tau0.png`");
    item("Fig. 9", "\"the ratios J_i(tau)/J_i0 are all less than 1 ... when the time-delay is less than about 80 ms\"",
         "largest tau with every J_i(tau)/J_i0 < 1: " + Ms(e.better_than_open_loop_until_s, 2) + " (exact); " +
             Ms(rf.mc_better_than_open_loop_until_s, 0) + " on the Monte Carlo's grid",
         "`fig09_rms_ratio_to_open_loop.png`");
    item("Figs. 10-12", "J_i(tau)/J_i(0) for S_g(Omega0) = 16, 64, 256, 1024e-6 m^3 (100 random runs each): \"the effect of time delay on the performance is nearly same in spite of the different road roughness\"",
         "the exact curve does not depend on S_g(Omega0); the Monte Carlo of every level (" + mc +
             ", an independent road per level) is within " + Fixed(100 * rf.largest_mc_relative_difference, 2) +
             " % of it; the largest difference, at " + Ms(rf.largest_mc_difference_tau_s, 0) + ", is " +
             Fixed(rf.largest_mc_difference_in_se, 1) + " standard errors: the start-up transient over T, slowest near the delay margin",
         "`fig10..12_*.png`, `rms_ratio_monte_carlo.csv`");
    md << "## RMS ratios (Figs. 8-12)\n\nExact steady state, Controller I (the same for every S_g(Omega0)): every "
       << "J_i(tau)/J_i(0) <= 1.1 up to " << Ms(e.no_degradation_until_s, 2) << "; every J_i(tau)/J_i0 < 1 up to "
       << Ms(e.better_than_open_loop_until_s, 2) << "; J_1(tau)/J_1(0) = 2 at " << Ms(e.accel_ratio_two_at_s, 2)
       << "; stable up to " << Ms(e.delay_margin_s, 2) << ". Monte Carlo of Figs. 10-12: " << rf.runs << " runs per level and delay, "
       << rf.mc_tau_s.size() << " delays, " << Fixed(rf.mc_wall_s, 1) << " s.\n\n";
  }

  // 5. Designs at the paper's point.
  rep.Step("Theorem 1 design at gamma = 11, tau_bar = 26 ms");
  md << "## Designs\n\n| design | certified | certificate margin | delay margin | max true H-inf norm on [0, tau_bar] |\n|---|---|---|---|---|\n";
  const synth::Plant plant = ToSynthPlant(config.plant);
  const synth::DesignOptions dopts = MakeDesignOptions(config, SolverSettings{});
  Eigen::MatrixXd K_new;
  auto cert_margin = [](const nlohmann::json& d) {
    return d.contains("certificate_margin") ? d["certificate_margin"]["scaled"].dump() : std::string("-");
  };
  auto design_row = [&](const std::string& name, const nlohmann::json& d) {
    const auto& v = d["validation"];
    md << "| " << name << " | " << (d["certified"].get<bool>() ? "yes" : "**no**") << " | " << cert_margin(d)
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
    item("Section 5, design", "Theorem 1 at gamma = 11, alpha = 21, beta = 42 gives Controller I, feasible up to tau_bar = 26 ms",
         std::string("re-designed at gamma = 11, tau_bar = 26 ms: ") + (r.certified ? "certified" : "**not certified**") +
             ", certificate margin " + cert_margin(d) + ", K = " + d["K"].dump() + " (another feasible point of Theorem 1: the same guarantee, other digits)",
         "`design_theorem1.json`");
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
       << (code == 0 ? "yes" : "**no**") << " | " << cert_margin(j["certify"]) << " | " << Ms(margin[0], 1) << " | - |\n";
    item("Section 5, Controller I", "the published gain meets gamma = 11 for every delay in [0, 26 ms]",
         std::string("Theorem 1 with the published gain fixed at gamma = 11, tau_bar = 26 ms: ") +
             (code == 0 ? "certified" : "**not certified**") + ", certificate margin " + cert_margin(j["certify"]),
         "`certify_controller_I.json`");
    if (code != 0) ++failures;
  }
  if (K_new.size() == 4) {
    WriteBump(config, K_new, 0.0, rep.Path("bump_tau0ms_theorem1_design.csv"));
    WriteBump(config, K_new, 0.024, rep.Path("bump_tau24ms_theorem1_design.csv"));
  }
  item("Section 5.1", "Controller II (BRL, delay ignored): the bump response diverges at tau = 24 ms",
       "exact delay margin of Controller II: " + Ms(margin[1], 2), "`analyze_controller_II.json`");
  item("Section 5.2", "\"the performance and stability of the closed-loop can be kept until the time-delay is about 140 ms\"",
       "exact delay margin of Controller I: " + Ms(margin[0], 2), "`analyze_controller_I.json`");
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
    item("Section 5, tau_bar", "\"Controller I is feasible for the maximum time-delay as tau_bar = 26 ms\" (gamma = 11)",
         "largest tau_bar certified by Theorem 1 at gamma = 11: " + Ms(Num(s1["best_certified"]), 2) + " (not beyond " +
             Ms(Num(s1["not_found_beyond"]), 2) + ")",
         "`search_max_tau_bar.json`");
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

  // 7. The figures, drawn from the files above by the plotting script.
  const std::vector<FigureFile> figures = ReproduceFigureFiles(!o.skip_search);
  PlotOutcome plot;
  if (o.no_figures) {
    plot.status = PlotStatus::kFailed;
    plot.message = "not drawn (--no-figures)";
  } else {
    rep.Step("figures (plot_figures.py)");
    std::vector<std::string> names;
    for (const auto& f : figures) names.push_back(f.file);
    plot = DrawFigures(o.out_dir, names, o.common.quiet);
  }
  const bool drawn = plot.status == PlotStatus::kDrawn;
  std::ostringstream figs;
  figs << "## Figures\n\n";
  if (!drawn) figs << "**Figures not drawn: " << plot.message << ".** Their data are the CSV files named below.\n\n";
  figs << "| figure | what it shows | file |\n|---|---|---|\n"
       << "| Fig. 1 | the quarter-car model (a diagram, not a result): Eq. (3), with row 4 over m_u (Newton's law for the unsprung mass, Eq. 1) | `"
       << (o.common.config_path.empty() ? std::string("data/quarter_car.toml (built-in defaults)") : config.path) << "` |\n";
  for (const auto& f : figures) {
    bool missing = !drawn;
    for (const auto& m : plot.missing) missing = missing || m == f.file;
    figs << "| " << (f.number > 0 ? "Fig. " + std::to_string(f.number) : std::string("beyond the paper")) << " | " << f.what
         << " | `" << f.file << "`" << (missing ? " (not drawn)" : "") << " |\n";
  }

  std::ostringstream head;
  head << "# Reproduction of the paper's results\n\n"
       << "The paper: \"H-infinity control of active vehicle suspensions with actuator time delay\" (quarter car, Section 5). "
       << "Plant: Eq. (3) with row 4 over m_u, alpha = " << config.plant.alpha << ", beta = " << config.plant.beta
       << ". Config: `" << config.path << "`.\n\n"
       << "## The paper, item by item\n\n| item | the paper prints or says | tausynth finds | files |\n|---|---|---|---|\n"
       << items.str() << "\n" << figs.str() << "\n";
  md << "\nChecks that failed: " << failures << ".\n";
  const std::string summary = head.str() + md.str();
  WriteFileAtomic(rep.Path("summary.md"), summary);
  rep.Step("done: " + rep.Path("summary.md"));
  if (!o.common.quiet) std::fputs(summary.c_str(), stdout);
  if (failures > 0) return kExitNotCertified;
  if (!drawn && !o.no_figures) {
    std::fprintf(stderr, "tausynth: reproduce incomplete: figures not drawn: %s. Every other result, and the data of the figures, is in %s (exit %d).\n",
                 plot.message.c_str(), o.out_dir.c_str(), kExitIncomplete);
    return kExitIncomplete;
  }
  return kExitOk;
}

}  // namespace

void AddReproduceCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* sub = app.add_subcommand("reproduce",
      "Reproduce the paper's tables, figures and designs into one folder\n"
      "Reproduce the paper into one folder: Tables 1-3 (exact and Monte Carlo) beside print, the\n"
      "delay margins of the published gains, the bump responses (Figs. 2-7), the RMS ratios\n"
      "(Figs. 8-9 exact; Figs. 10-12 by seeded Monte Carlo on the four roughness levels, --runs\n"
      "draws of T = [road] T per level and delay, beside the exact curve), the Theorem 1 and BRL\n"
      "designs with certificates and validation, and the searches (largest tau_bar, smallest\n"
      "gamma, fixed-gain bracket, frontier). Writes summary.md (every table and figure of the paper\n"
      "beside what it prints or says) and the figures as PNG files named by the paper's figure\n"
      "number (fig02_bump_acceleration_tau0.png, ..., fig12_...), drawn by plot_figures.py\n"
      "(installed in share/tausynth/, or next to the executable in a build) with python3 and\n"
      "matplotlib; TAUSYNTH_PYTHON names another interpreter.\n"
      "Exit codes: 0 everything reproduced and drawn; 1 a check failed (see summary.md); 2 bad\n"
      "usage; 3 internal error; 4 incomplete: every result and the figures' data are written, but\n"
      "the figures could not be drawn (the message names what to install: python3-matplotlib).\n"
      "Example: tausynth reproduce -c data/quarter_car.toml --out out/paper");
  CommonFlagsSpec spec;
  spec.json = false;    // writes a folder of files
  spec.output = false;  // --out names the folder
  AddCommonOptions(sub, &o->common, spec);
  sub->add_option("--out", o->out_dir, "output folder (default out/paper; its parent must exist)");
  sub->add_option("--runs", o->runs,
                  "Monte Carlo draws per table cell and per (roughness level, delay) of Figs. 10-12, >= 1 (default 100)");
  sub->add_option("--frontier-points", o->frontier_points, "points of the frontier, in [2, 1000] (default 20)");
  sub->add_option("--bessel-legendre-points", o->bessel_legendre_points,
                  "points of the bessel_legendre frontier on the same range, in [0, 1000] (default 6; 0 or 1 skips it)");
  sub->add_flag("--skip-search", o->skip_search, "skip the searches and the frontier");
  sub->add_flag("--no-figures", o->no_figures, "write the figures' data (CSV) but do not draw them (no Python needed)");
  sub->callback([run, o]() { *run = [o]() { return RunReproduce(*o); }; });
}

}  // namespace tausynth::cli

#include "search_support.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>

#include "command_support.h"
#include "errors.h"
#include "output.h"

namespace tausynth::cli {
namespace {

using Clock = std::chrono::steady_clock;

// One solve at (gamma, tau_bar): Theorem 1 with K free, or with K fixed.
synth::DesignResult Solve(const synth::Plant& plant, const SearchRequest& req, const synth::DesignOptions& opts,
                          double gamma, double tau_bar, const synth::DesignResult* warm) {
  if (req.K) return synth::AnalyzeFixedGain(plant, *req.K, gamma, tau_bar, opts, warm);
  return synth::Design(plant, synth::Method::kTheorem1, gamma, tau_bar, opts, warm);
}

// Keeps the certified result nearest the boundary, for warm starts and for the output.
struct ProbeLog {
  std::shared_ptr<synth::DesignResult> best;  // certified, furthest toward the goal
  std::shared_ptr<synth::DesignResult> last;
  int nlp_solves = 0;     // NLP / convex solves over all probes (one per start)
  long newton_steps = 0;  // barrier Newton steps over all probes

  void Count(const synth::DesignResult& r) {
    nlp_solves += r.summary.solves;
    newton_steps += r.summary.barrier_newton_steps;
  }
};

// The margin the search steers by: the NLP's relative margin t, which varies smoothly with τ̄
// and γ on both sides of the edge (the certificate's scaled eigenvalues do not: at an
// infeasible point the matrices derived for (7), (8) jump by orders of magnitude). Where the
// certificate's strictness makes t > 0 points uncertified, the search shifts its target
// (bracket_search.h).
double MarginForSearch(const synth::DesignResult& r) {
  const double m = r.margin.relative;
  return std::isfinite(m) ? m : -1.0;
}

nlohmann::json Conservatism(const nlohmann::json& design) {
  if (!design.contains("validation") || design["validation"].is_null()) return nullptr;
  const auto& v = design["validation"];
  nlohmann::json c;
  const double tau_bar = design["tau_bar_s"].is_null() ? NAN : design["tau_bar_s"].get<double>();
  const double gamma = design["gamma"].is_null() ? NAN : design["gamma"].get<double>();
  c["delay_margin_s"] = v["delay_margin_s"];
  c["max_true_hinf_norm"] = v["max_hinf_norm"];
  c["tau_bar_over_delay_margin"] =
      v["delay_margin_s"].is_null() ? nlohmann::json(0.0) : NumberOrNull(tau_bar / v["delay_margin_s"].get<double>());
  c["gamma_over_true_norm"] =
      v["max_hinf_norm"].is_null() ? nlohmann::json(nullptr) : NumberOrNull(gamma / v["max_hinf_norm"].get<double>());
  return c;
}

nlohmann::json FinishBracket(const Config& config, const SearchRequest& req, const char* quantity,
                             const synth::BracketSearchSummary& s, const ProbeLog& log) {
  nlohmann::json j;
  j["quantity"] = quantity;
  j["condition"] = req.K ? "fixed_gain" : "theorem1";
  if (req.K) j["K"] = MatrixToJson(*req.K);
  j["best_certified"] = s.has_certified ? nlohmann::json(s.best_certified) : nlohmann::json(nullptr);
  j["not_found_beyond"] = s.has_bound ? nlohmann::json(s.not_found_beyond) : nlohmann::json(nullptr);
  j["bracket_width"] = NumberOrNull(s.Width());
  j["termination"] = synth::ToString(s.termination);
  j["message"] = s.message;
  j["algorithm"] = synth::ToString(req.algorithm);
  j["nlopt_result"] = s.nlopt_result;
  j["solves"] = log.nlp_solves;
  j["probe_count"] = s.solves;
  j["newton_steps"] = log.newton_steps;
  j["wall_s"] = s.wall_s;
  nlohmann::json probes = nlohmann::json::array();
  for (const auto& p : s.probes)
    probes.push_back({{"value", p.value}, {"certified", p.result.certified}, {"margin", NumberOrNull(p.result.margin)}});
  j["probes"] = probes;
  if (log.best) {
    nlohmann::json d = DesignToJson(*log.best);
    if (req.validate) AttachValidation(config, *log.best, &d);
    j["conservatism"] = Conservatism(d);
    j["design"] = d;
  } else {
    j["design"] = nullptr;
    j["conservatism"] = nullptr;
  }
  return j;
}

// Runs the bracket search, then pushes its good end: up to 3 times, the full multi-start at the
// far end (full_probe); if that certifies, the search continues from it, the bracket reopened
// just beyond (twice the old width, extended geometrically while certified). The probes and
// wall time of all rounds are merged into the summary.
synth::BracketSearchSummary SearchWithRounds(const synth::BracketOracle& oracle, synth::BracketGoal goal,
                                             synth::BracketSearchOptions bo, bool rounds,
                                             const synth::BracketOracle& full_probe) {
  synth::BracketSearchSummary s = synth::BracketSearch(oracle, goal, bo);
  int total_probes = s.solves;
  double total_wall = s.wall_s;
  std::vector<synth::BracketSearchSummary::Probe> all = s.probes;
  const double sign = goal == synth::BracketGoal::kLargest ? 1.0 : -1.0;
  for (int round = 0; rounds && round < 3 && s.termination == synth::BracketTermination::kConverged && s.has_bound;
       ++round) {
    const auto t0 = Clock::now();
    const double far = s.not_found_beyond;
    const synth::BracketProbe p = full_probe(far);
    total_probes += 1;
    all.push_back({far, p});
    total_wall += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!p.certified) break;
    const double step = std::max(2.0 * (bo.abs_tol + bo.rel_tol * std::abs(far)), 2.0 * s.Width());
    bo.good = far;
    bo.good_known_margin = std::max(p.margin, 1e-300);
    bo.bad = far + sign * step;
    if (goal == synth::BracketGoal::kSmallest) bo.bad = std::max(bo.bad, 0.5 * (far + bo.limit));
    s = synth::BracketSearch(oracle, goal, bo);
    total_probes += s.solves;
    total_wall += s.wall_s;
    all.insert(all.end(), s.probes.begin(), s.probes.end());
  }
  s.solves = total_probes;
  s.wall_s = total_wall;
  s.probes = all;
  return s;
}

}  // namespace

nlohmann::json SearchMaxTauBar(const Config& config, const SearchRequest& req) {
  const synth::Plant plant = ToSynthPlant(config.plant);
  const synth::DesignOptions full = MakeDesignOptions(config, req.solver);
  // kNlopt: once a certified design exists, probes start from it alone (a continuation in
  // tau_bar); the full multi-start (seed gains, BRL, random starts) is spent where it can move
  // the bracket: on the first probes and on the far end of each converged bracket.
  // kBisection, the baseline: every probe is an independent design with the full multi-start,
  // as a loop over `tausynth design` would be.
  const bool cold = req.algorithm == synth::BracketAlgorithm::kBisection;
  synth::DesignOptions warm_only = full;
  warm_only.seed_gains.clear();
  warm_only.brl_seed = false;
  warm_only.random_starts = 0;
  ProbeLog log;
  auto progress = ProgressPrinter("search tau_bar (solves)", req.quiet);
  int calls = 0;
  auto solve = [&](double tau_bar, const synth::DesignOptions& opts, bool use_warm) {
    const synth::DesignResult* warm = (log.best && use_warm) ? log.best.get() : nullptr;
    auto r = std::make_shared<synth::DesignResult>(Solve(plant, req, opts, req.gamma, tau_bar, warm));
    log.Count(*r);
    log.last = r;
    if (r->certified && (!log.best || tau_bar > log.best->tau_bar_s)) log.best = r;
    ++calls;
    if (progress) progress(calls, calls + 1);
    if (!req.quiet)
      std::fprintf(stderr, "  tau_bar = %s: %s (margin %.3g)\n", Ms(tau_bar, 3).c_str(),
                   r->certified ? "certified" : "not certified", MarginForSearch(*r));
    return r;
  };
  const synth::BracketOracle oracle = [&](double tau_bar) {
    auto r = solve(tau_bar, (cold || !log.best) ? full : warm_only, !cold);
    return synth::BracketProbe{r->certified, MarginForSearch(*r)};
  };
  synth::BracketSearchOptions bo;
  bo.good = 1e-3;
  bo.bad = 0.1;
  bo.limit = 10.0;
  bo.abs_tol = req.tol_s;
  bo.algorithm = req.algorithm;
  // The rounds are not for a fixed gain: its condition is convex, a multi-start finds the same point.
  const synth::BracketOracle full_probe = [&](double tau_bar) {
    auto r = solve(tau_bar, full, true);
    return synth::BracketProbe{r->certified, MarginForSearch(*r)};
  };
  const synth::BracketSearchSummary s =
      SearchWithRounds(oracle, synth::BracketGoal::kLargest, bo, !cold && !req.K, full_probe);
  nlohmann::json j = FinishBracket(config, req, "tau_bar", s, log);
  j["gamma"] = req.gamma;
  return j;
}

nlohmann::json SearchMinGamma(const Config& config, const SearchRequest& req) {
  const synth::Plant plant = ToSynthPlant(config.plant);
  const synth::DesignOptions opts = MakeDesignOptions(config, req.solver);
  ProbeLog log;
  // A first estimate from the min-gamma NLP (gamma^2 as a variable), then a certified bracket.
  const synth::DesignResult first =
      req.K ? synth::AnalyzeFixedGainMinGamma(plant, *req.K, req.tau_bar_s, opts)
            : synth::DesignMinGamma(plant, synth::Method::kTheorem1, req.tau_bar_s, opts);
  log.Count(first);
  if (first.certified) log.best = std::make_shared<synth::DesignResult>(first);
  double g0 = std::isfinite(first.gamma) && first.gamma > 0 ? first.gamma : 100.0;
  if (!req.quiet) std::fprintf(stderr, "search gamma: min-gamma NLP gives %.6g (%s)\n", g0, first.certified ? "certified" : "not certified");
  // As for tau_bar: kNlopt continues from the nearest certified design (the warm start alone),
  // with the full multi-start at the far end of each converged bracket; kBisection, the
  // baseline, solves independent probes (full multi-start, no warm start).
  const bool cold = req.algorithm == synth::BracketAlgorithm::kBisection;
  synth::DesignOptions warm_only = opts;
  warm_only.seed_gains.clear();
  warm_only.brl_seed = false;
  warm_only.random_starts = 0;
  auto solve = [&](double gamma, const synth::DesignOptions& o, bool use_warm) {
    const synth::DesignResult* warm = !use_warm ? nullptr : log.best ? log.best.get() : &first;
    auto r = std::make_shared<synth::DesignResult>(Solve(plant, req, o, gamma, req.tau_bar_s, warm));
    log.Count(*r);
    if (r->certified && (!log.best || gamma < log.best->gamma)) log.best = r;
    if (!req.quiet)
      std::fprintf(stderr, "  gamma = %.6g: %s (margin %.3g)\n", gamma, r->certified ? "certified" : "not certified",
                   MarginForSearch(*r));
    return synth::BracketProbe{r->certified, MarginForSearch(*r)};
  };
  const synth::BracketOracle oracle = [&](double gamma) {
    return cold ? solve(gamma, opts, false) : solve(gamma, warm_only, true);
  };
  const synth::BracketOracle full_probe = [&](double gamma) { return solve(gamma, opts, true); };
  synth::BracketSearchOptions bo;
  // A certified estimate is the good end as it is (not solved again).
  bo.good = first.certified ? g0 : 2 * g0;
  if (first.certified) bo.good_known_margin = std::max(MarginForSearch(first), 1e-300);
  bo.bad = g0 * (1 - 2 * req.rel_tol);
  bo.limit = 0.0;
  bo.growth = 2.0;
  bo.abs_tol = 0.0;
  bo.rel_tol = req.rel_tol;
  bo.algorithm = req.algorithm;
  const bool rounds = !cold && !req.K;
  synth::BracketSearchSummary s = SearchWithRounds(oracle, synth::BracketGoal::kSmallest, bo, rounds, full_probe);
  if (s.termination == synth::BracketTermination::kNoCertifiedPoint) {
    // The estimate was off: widen once toward large gamma.
    bo.good = 100 * g0;
    bo.good_known_margin = std::numeric_limits<double>::quiet_NaN();
    bo.bad = g0;
    s = SearchWithRounds(oracle, synth::BracketGoal::kSmallest, bo, rounds, full_probe);
  }
  nlohmann::json j = FinishBracket(config, req, "gamma", s, log);
  j["tau_bar_s"] = req.tau_bar_s;
  j["min_gamma_nlp"] = {{"gamma", NumberOrNull(first.gamma)}, {"certified", first.certified},
                        {"ipopt_status", first.summary.ipopt_status}};
  return j;
}

nlohmann::json Frontier(const Config& config, const SearchRequest& req) {
  const auto t0 = Clock::now();
  const synth::Plant plant = ToSynthPlant(config.plant);
  const synth::DesignOptions opts = MakeDesignOptions(config, req.solver);
  nlohmann::json points = nlohmann::json::array();
  int certified = 0, solves = 0;
  std::shared_ptr<synth::DesignResult> prev;
  const std::vector<double> taus = Linspace(0.0, req.tau_bar_max_s, req.points);
  auto progress = ProgressPrinter("frontier", req.quiet);
  for (size_t i = 0; i < taus.size(); ++i) {
    const double tau = taus[i];
    synth::DesignResult r;
    if (tau == 0.0) {
      // tau_bar = 0: the delay-free optimum (BRL; NOTES item 10: Theorem 1 at tau_bar -> 0 differs).
      r = req.K ? synth::AnalyzeFixedGainMinGamma(plant, *req.K, 1e-6, opts)
                : synth::DesignMinGamma(plant, synth::Method::kBrl, 0.0, opts);
    } else {
      r = req.K ? synth::AnalyzeFixedGainMinGamma(plant, *req.K, tau, opts, prev.get())
                : synth::DesignMinGamma(plant, synth::Method::kTheorem1, tau, opts, prev && prev->method == synth::Method::kTheorem1 ? prev.get() : nullptr);
    }
    solves += r.summary.solves;
    // If the min-gamma point is not certified, back off gamma a little (up to 3 times).
    for (int k = 0; k < 3 && !r.certified && std::isfinite(r.gamma) && r.gamma > 0; ++k) {
      const double g = r.gamma * (1 + 0.002 * (k + 1));
      synth::DesignResult again = req.K ? synth::AnalyzeFixedGain(plant, *req.K, g, std::max(tau, 1e-6), opts, &r)
                                        : tau == 0.0 ? synth::Design(plant, synth::Method::kBrl, g, 0.0, opts, &r)
                                                     : synth::Design(plant, synth::Method::kTheorem1, g, tau, opts, &r);
      solves += again.summary.solves;
      r = again;
    }
    nlohmann::json d = DesignToJson(r);
    if (req.validate && r.certified) AttachValidation(config, r, &d);
    nlohmann::json pt = {{"tau_bar_s", tau}, {"gamma_min", NumberOrNull(r.gamma)}, {"certified", r.certified},
                         {"method", synth::ToString(r.method)}};
    pt["conservatism"] = Conservatism(d);
    pt["design"] = d;
    points.push_back(pt);
    if (r.certified) {
      ++certified;
      prev = std::make_shared<synth::DesignResult>(r);
    }
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(taus.size()));
  }
  nlohmann::json j;
  j["quantity"] = "frontier";
  j["condition"] = req.K ? "fixed_gain" : "theorem1";
  j["points"] = points;
  j["certified_points"] = certified;
  j["solves"] = solves;
  j["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
  return j;
}

std::string FrontierCsv(const nlohmann::json& f) {
  std::ostringstream s;
  s.precision(10);
  s << "tau_bar_s,gamma_min,certified,method,delay_margin_s,true_hinf_max,tau_bar_over_delay_margin,gamma_over_true_norm\n";
  for (const auto& p : f["points"]) {
    auto num = [](const nlohmann::json& v) { return v.is_null() ? std::string("") : v.dump(); };
    const auto& c = p["conservatism"];
    s << p["tau_bar_s"].get<double>() << "," << num(p["gamma_min"]) << "," << (p["certified"].get<bool>() ? 1 : 0)
      << "," << p["method"].get<std::string>() << "," << (c.is_null() ? "" : num(c["delay_margin_s"])) << ","
      << (c.is_null() ? "" : num(c["max_true_hinf_norm"])) << ","
      << (c.is_null() ? "" : num(c["tau_bar_over_delay_margin"])) << ","
      << (c.is_null() ? "" : num(c["gamma_over_true_norm"])) << "\n";
  }
  return s.str();
}

void PrintSearch(const nlohmann::json& j) {
  const std::string q = j["quantity"].get<std::string>();
  if (q == "frontier") {
    std::printf("gamma_min(tau_bar) (%s): %d of %zu points certified, %d solves, %.2f s\n",
                j["condition"].get<std::string>().c_str(), j["certified_points"].get<int>(), j["points"].size(),
                j["solves"].get<int>(), j["wall_s"].get<double>());
    std::printf("%12s %12s %10s %14s %14s\n", "tau_bar", "gamma_min", "certified", "delay margin", "true norm");
    auto num = [](const nlohmann::json& v) {
      if (!v.is_number()) return std::string("-");
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", v.get<double>());
      return std::string(b);
    };
    for (const auto& p : j["points"]) {
      const auto& c = p["conservatism"];
      std::printf("%12s %12s %10s %14s %14s\n", Ms(p["tau_bar_s"].get<double>(), 2).c_str(), num(p["gamma_min"]).c_str(),
                  p["certified"].get<bool>() ? "yes" : "no",
                  c.is_null() || c["delay_margin_s"].is_null() ? "-" : Ms(c["delay_margin_s"].get<double>(), 1).c_str(),
                  c.is_null() ? "-" : num(c["max_true_hinf_norm"]).c_str());
    }
    return;
  }
  const bool tau = q == "tau_bar";
  auto show = [&](const nlohmann::json& v) {
    if (v.is_null()) return std::string("none");
    return tau ? Ms(v.get<double>(), 3) : std::to_string(v.get<double>());
  };
  std::printf("%s (%s, %s): best certified %s, not found beyond %s; %s, %d probes, %d NLP solves, %.2f s\n",
              tau ? "largest tau_bar" : "smallest gamma", j["condition"].get<std::string>().c_str(),
              j["algorithm"].get<std::string>().c_str(), show(j["best_certified"]).c_str(),
              show(j["not_found_beyond"]).c_str(), j["termination"].get<std::string>().c_str(),
              j["probe_count"].get<int>(), j["solves"].get<int>(), j["wall_s"].get<double>());
  if (j["termination"] != "converged" && j["message"].is_string())
    std::printf("note: %s\n", j["message"].get<std::string>().c_str());
  if (!j["design"].is_null()) std::printf("design: %s\n", DesignBrief(j["design"]).c_str());
  if (!j["conservatism"].is_null()) {
    const auto& c = j["conservatism"];
    std::printf("conservatism: tau_bar / delay margin = %s, gamma / true norm = %s\n",
                c["tau_bar_over_delay_margin"].dump().c_str(), c["gamma_over_true_norm"].dump().c_str());
  }
}

}  // namespace tausynth::cli

#include "design_support.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "command_support.h"
#include "errors.h"
#include "flag_checks.h"
#include "output.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/synth/bessel_legendre.h"
#include "tausynth/synth/true_norm_design.h"

namespace tausynth::cli {

synth::Plant ToSynthPlant(const PlantConfig& p) {
  synth::Plant s;
  s.A = p.dynamics.A;
  s.B1 = p.dynamics.B1;
  s.B2 = p.dynamics.B2;
  s.C1 = p.performance.C;
  s.D12 = p.performance.D;
  if (s.C1.rows() == 0) {
    // No performance output: pure stability (synth drops the z block when C1 = D12 = 0).
    s.C1 = Eigen::MatrixXd::Zero(1, s.A.rows());
    s.D12 = Eigen::MatrixXd::Zero(1, s.B2.cols());
  }
  return s;
}

void CheckSolverFlags(const SolverFlags& f, const GivenFlags& given, const std::string& method) {
  // Ranges first, each named by its flag (synth's own messages name its internal fields).
  if (given("--max-iter")) CheckIntRange(f.max_iterations, 1, 1000000, "--max-iter");
  if (given("--random-starts")) CheckIntRange(f.random_starts, 0, 1000, "--random-starts");
  if (given("--ipopt-print-level")) CheckIntRange(f.print_level, 0, 12, "--ipopt-print-level");
  if (given("--time-limit")) CheckNonNegative(f.time_limit_s, "--time-limit", "s (0 = none)");
  if (given("--order")) CheckIntRange(f.order, 0, 12, "--order");
  if (given("--pieces")) CheckIntRange(f.pieces, 0, 64, "--pieces");
  if (given("--solver") && f.solver != "barrier" && f.solver != "ipopt")
    throw UsageError("--solver: expected barrier or ipopt, got '" + f.solver + "'");
  // Flags that would change nothing.
  given.RefuseUnless(f.solver == "ipopt", {"--ipopt-print-level"}, "without --solver ipopt (the barrier solver prints nothing)");
  given.RefuseUnless(method == "bessel_legendre", {"--order", "--pieces"},
                     "with method " + method + " (the order and the pieces are those of the bessel_legendre hierarchy)");
}

synth::DesignOptions MakeDesignOptions(const Config& config, const SolverFlags& f) {
  synth::DesignOptions o;
  if (f.max_iterations < 1) throw UsageError("--max-iter: must be an integer >= 1, got " + std::to_string(f.max_iterations));
  if (f.random_starts < 0) throw UsageError("--random-starts: must be an integer >= 0, got " + std::to_string(f.random_starts));
  if (f.print_level < 0 || f.print_level > 12)
    throw UsageError("--ipopt-print-level: must be an integer in [0, 12], got " + std::to_string(f.print_level));
  // One iteration limit per backend solve, whichever backend runs it: Ipopt iterations of an NLP,
  // Newton steps of a barrier solve (each half-step of Theorem 1's alternation is one solve).
  o.ipopt.ipopt.max_iterations = f.max_iterations;
  o.barrier.max_newton_steps = f.max_iterations;
  o.alternation.barrier.max_newton_steps = f.max_iterations;
  o.ipopt.ipopt.print_level = f.print_level;
  o.random_starts = f.random_starts;
  o.random_seed = f.seed;
  if (!(f.time_limit_s >= 0.0) || !std::isfinite(f.time_limit_s))
    throw UsageError("--time-limit: expected seconds >= 0 (0 = none), got " + Fmt(f.time_limit_s));
  o.time_limit_s = f.time_limit_s;
  o.brl_seed = f.brl_seed;
  if (f.solver == "ipopt") {
    o.backend = synth::Backend::kIpopt;
  } else if (f.solver == "barrier") {
    o.backend = synth::Backend::kBarrier;
  } else {
    throw UsageError("--solver: expected barrier or ipopt, got '" + f.solver + "'");
  }
  if (f.paper_seeds && config.plant.type == "quarter_car") {
    o.seed_gains = {sim::PaperControllerI(), sim::PaperControllerII()};  // Section 5
  }
  if (config.gain && config.gain->rows() == config.plant.dynamics.m()) o.seed_gains.push_back(*config.gain);
  o.order = f.order >= 0 ? f.order : config.design.order;
  o.pieces = f.pieces >= 0 ? f.pieces : config.design.pieces;
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  return o;
}

void AddSolverFlags(CLI::App* sub, SolverFlags* f, bool* no_paper_seeds) {
  sub->add_option("--max-iter", f->max_iterations,
                  "iteration limit per backend solve, >= 1 (default 300): Newton steps of a barrier solve (each\n"
                  "half-step of Theorem 1's alternation is one), Ipopt iterations of an NLP");
  sub->add_option("--random-starts", f->random_starts, "seeded random starts after the BRL and paper seeds, >= 0 (default 2)");
  sub->add_option("--seed", f->seed, "seed of the random starts, >= 0 (default 1)")->check(NonNegativeInteger());
  sub->add_flag("--no-paper-seeds", *no_paper_seeds, "do not start from the published gains (quarter car)");
  sub->add_option("--ipopt-print-level", f->print_level, "Ipopt's own output, 0-12 (default 0; needs --solver ipopt)");
  sub->add_option("--time-limit", f->time_limit_s,
                  "wall-clock limit in s (0 = none, the default; Ipopt's own share is CPU time): design ends with\n"
                  "termination time_limit and"
                  " the best point so far; search: of the whole search (the bracket so far); sweep: of each point");
  sub->add_option("--solver", f->solver,
                  "barrier (default: LMI log-barrier Newton, Theorem 1 by alternating convex steps) or ipopt\n"
                  "(Ipopt on the nonlinear program: each LMI G < 0 as G + t I + S S^T = 0 over Cholesky factors\n"
                  "of the positive-definite variables and slack factors S, maximising the margin t)");
  sub->add_option("--order", f->order, "bessel_legendre: order N of the hierarchy, 0-12 (default: [design] order, else 3)");
  sub->add_option("--pieces", f->pieces,
                  "bessel_legendre: pieces of [0, tau_bar], 0 = automatic, 0-64 (default: [design] pieces, else 0)");
}

nlohmann::json PlantToJson(const PlantConfig& p) {
  const synth::Plant s = ToSynthPlant(p);
  nlohmann::json j;
  j["type"] = p.type;
  j["A"] = MatrixToJson(s.A);
  j["B1"] = MatrixToJson(s.B1);
  j["B2"] = MatrixToJson(s.B2);
  j["C1"] = MatrixToJson(s.C1);
  j["D12"] = MatrixToJson(s.D12);
  if (p.type == "quarter_car") {
    const sim::QuarterCarParams& q = p.quarter_car;
    j["quarter_car"] = {{"ms", q.ms_kg}, {"mu", q.mu_kg}, {"ks", q.ks_N_per_m},
                        {"cs", q.cs_Ns_per_m}, {"kt", q.kt_N_per_m}, {"ct", q.ct_Ns_per_m}};
    j["weights"] = {{"alpha", p.alpha}, {"beta", p.beta}};
  }
  return j;
}

PlantConfig PlantFromJson(const nlohmann::json& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where, 0, "plant", "expected an object");
  PlantConfig p;
  auto matrix = [&](const char* key) {
    if (!j.contains(key)) throw InputError(where, 0, std::string("plant.") + key, "missing in the design's plant");
    try {
      return MatrixFromJson(j[key], key);
    } catch (const std::invalid_argument& e) {
      throw InputError(where, 0, std::string("plant.") + key, e.what());
    }
  };
  p.type = j.value("type", std::string("matrices"));
  p.dynamics.A = matrix("A");
  p.dynamics.B1 = matrix("B1");
  p.dynamics.B2 = matrix("B2");
  const Eigen::MatrixXd C1 = matrix("C1"), D12 = matrix("D12");
  const long n = p.dynamics.A.rows();
  if (p.dynamics.A.cols() != n || p.dynamics.B1.rows() != n || p.dynamics.B2.rows() != n || C1.cols() != n ||
      D12.rows() != C1.rows() || D12.cols() != p.dynamics.B2.cols())
    throw InputError(where, 0, "plant", "the matrices' sizes do not fit together (A n x n, B1 n x p, B2 n x m, C1 q x n, D12 q x m)");
  // ToSynthPlant writes one zero row for a plant without performance output (pure stability).
  const bool no_output = C1.isZero(0.0) && D12.isZero(0.0);
  p.performance.C = no_output ? Eigen::MatrixXd(0, n) : C1;
  p.performance.D = no_output ? Eigen::MatrixXd(0, p.dynamics.B2.cols()) : D12;
  std::string why;
  if (!p.dynamics.IsValid(&why)) throw InputError(where, 0, "plant", why);
  if (p.type == "quarter_car" && j.contains("quarter_car")) {
    const nlohmann::json& q = j["quarter_car"];
    try {
      for (const char* key : {"ms", "mu", "ks", "cs", "kt", "ct"}) SetQuarterCarParam(key, q.at(key).get<double>(), &p.quarter_car);
      p.alpha = j.at("weights").at("alpha").get<double>();
      p.beta = j.at("weights").at("beta").get<double>();
    } catch (const nlohmann::json::exception& e) {
      throw InputError(where, 0, "plant.quarter_car", std::string("malformed: ") + e.what());
    }
    if (!p.quarter_car.IsValid(&why)) throw InputError(where, 0, "plant.quarter_car", why);
    // The physical outputs of the car (acceleration, deflections, force); the performance output
    // stays the stored C1, D12 that the certificate was made for.
    p.physical = sim::QuarterCarOutputs(p.quarter_car);
    const Eigen::MatrixXd C = p.performance.C, D = p.performance.D;
    p.performance = sim::QuarterCarPerformance(p.quarter_car, p.alpha, p.beta);
    if (C.rows() != p.performance.C.rows() || C.cols() != p.performance.C.cols())
      throw InputError(where, 0, "plant.C1", "a quarter car's C1 is 3 x 4");
    p.performance.C = C;
    p.performance.D = D;
  } else {
    p.type = "matrices";
    CompleteMatrixPlantOutputs(&p);
  }
  return p;
}

double PlantDistance(const synth::Plant& a, const synth::Plant& b) {
  double worst = 0.0;
  auto cmp = [&](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
    if (x.rows() != y.rows() || x.cols() != y.cols()) {
      worst = INFINITY;
      return;
    }
    for (long i = 0; i < x.rows(); ++i)
      for (long k = 0; k < x.cols(); ++k)
        worst = std::max(worst, std::abs(x(i, k) - y(i, k)) / std::max(1.0, std::abs(x(i, k))));
  };
  cmp(a.A, b.A);
  cmp(a.B1, b.B1);
  cmp(a.B2, b.B2);
  cmp(a.C1, b.C1);
  cmp(a.D12, b.D12);
  return worst;
}

nlohmann::json DesignToJson(const synth::DesignResult& r) {
  nlohmann::json j;
  j["certified"] = r.certified;
  j["method"] = synth::ToString(r.method);
  j["gamma"] = NumberOrNull(r.gamma);
  j["tau_bar_s"] = NumberOrNull(r.tau_bar_s);
  j["K"] = MatrixToJson(r.K);
  if (r.method == synth::Method::kBesselLegendre) {
    j["order"] = r.order;
    j["pieces"] = r.pieces();
    j["breakpoints_s"] = r.breakpoints_s;
  }
  if (r.true_norm) {
    const synth::TrueNormFigures& t = *r.true_norm;
    j["true_norm"] = {{"max_hinf_norm", NumberOrNull(t.max_norm)},
                      {"tau_at_max_s", NumberOrNull(t.tau_at_max_s)},
                      {"delay_margin_s", NumberOrNull(t.delay_margin_s)},
                      {"tau_limit_s", NumberOrNull(t.tau_limit_s)},
                      {"tau_bar_over_true_limit", NumberOrNull(t.tau_ratio)},
                      {"gamma_over_true_norm", NumberOrNull(t.gamma_ratio)}};
  }
  j["margin"] = {{"raw", NumberOrNull(r.margin.raw)}, {"relative", NumberOrNull(r.margin.relative)}};
  nlohmann::json cert = nlohmann::json::object();
  for (const auto& [name, M] : r.certificate) cert[name] = MatrixToJson(M);
  j["certificate"] = cert;
  nlohmann::json checks = nlohmann::json::array();
  double worst_scaled = -INFINITY, worst_rel = -INFINITY;
  for (const auto& c : r.checks) {
    checks.push_back({{"name", c.name}, {"size", c.size}, {"max_eig_raw", NumberOrNull(c.max_eig_raw)},
                      {"max_eig_relative", NumberOrNull(c.max_eig_relative)},
                      {"max_eig_scaled", NumberOrNull(c.max_eig_scaled)},
                      {"rounding_bound", NumberOrNull(c.rounding_bound)}, {"proven", c.proven}, {"required", c.required},
                      {"coordinates", c.coordinates}, {"passed", c.passed}});
    if (!c.required) continue;  // the margin is the proof's
    worst_scaled = std::max(worst_scaled, c.max_eig_scaled);
    worst_rel = std::max(worst_rel, c.max_eig_relative);
  }
  j["checks"] = checks;
  // The certificate margin recomputed from the matrices: how far the worst inequality is from 0.
  j["certificate_margin"] = {{"scaled", NumberOrNull(r.checks.empty() ? NAN : -worst_scaled)},
                             {"relative", NumberOrNull(r.checks.empty() ? NAN : -worst_rel)}};
  j["gain_consistency"] = NumberOrNull(r.gain_consistency);
  j["certificate_message"] = r.certificate_message;
  // Backend-neutral; Ipopt's own status only where Ipopt ran the returned solve.
  const synth::DesignSummary& s = r.summary;
  j["solver"] = {{"backend", synth::ToString(s.backend)},
                 {"termination", synth::ToString(s.termination)},
                 {"message", s.message},
                 {"iterations", s.iterations},
                 {"solves", s.solves},
                 {"newton_steps", s.newton_steps},
                 {"ipopt_iterations", s.ipopt_iterations},
                 {"start", s.start},
                 {"min_gamma_reached", NumberOrNull(s.solver_min_gamma)},
                 {"wall_s", s.wall_time_s}};
  if (s.ipopt)
    j["solver"]["ipopt"] = {{"solver_return", synth::ToString(s.ipopt->solver_return)},
                            {"application_status", s.ipopt->application_status},
                            {"callback_error", s.ipopt->callback_error}};
  return j;
}

bool AttachValidation(const Config& config, const synth::DesignResult& r, nlohmann::json* j,
                      sim::GainValidation* out) {
  if (r.K.size() == 0 || !r.K.allFinite()) {
    (*j)["validation"] = nullptr;
    return true;
  }
  const double tau_bar = std::isfinite(r.tau_bar_s) ? r.tau_bar_s : 0.0;
  const double gamma = std::isfinite(r.gamma) ? r.gamma : INFINITY;
  const PlantConfig& p = config.plant;
  const sim::GainValidation v = sim::ValidateGain(p.dynamics, p.performance, p.physical, r.K, tau_bar, gamma);
  (*j)["validation"] = ValidationToJson(v);
  if (out) *out = v;
  const bool consistent = !r.certified || v.passed();
  (*j)["validation"]["agrees_with_certificate"] = consistent;
  if (!consistent) {
    std::cerr << "tausynth: BUG: the design is certified but fails validation in the simulator "
                 "(delay margin " << v.delay_margin_s << " s vs tau_bar " << tau_bar << " s; max H-inf norm "
              << v.max_hinf_norm << " vs gamma " << gamma << "; bump bounded " << v.bump_bounded
              << "). Please report this with the design file.\n";
  }
  return consistent;
}

int CertifyFixedGain(const Config& config, const Eigen::MatrixXd& K, double tau_bar_s, double gamma,
                     nlohmann::json* j, const std::string& method, const SolverFlags& flags) {
  if (!(tau_bar_s > 0) || !std::isfinite(tau_bar_s)) throw UsageError("--certify needs --tau-bar > 0 (s) or [design] tau_bar");
  if (!(gamma > 0) || !std::isfinite(gamma)) throw UsageError("--certify needs --gamma > 0 or [design] gamma");
  if (method != "theorem1" && method != "bessel_legendre")
    throw UsageError("--method: expected theorem1 or bessel_legendre for --certify, got '" + method + "'");
  const synth::Plant plant = ToSynthPlant(config.plant);
  synth::DesignOptions o = MakeDesignOptions(config, flags);
  const synth::DesignResult r = method == "bessel_legendre" ? synth::AnalyzeBesselLegendre(plant, K, gamma, tau_bar_s, o)
                                                            : synth::AnalyzeFixedGain(plant, K, gamma, tau_bar_s, o);
  nlohmann::json d = DesignToJson(r);
  d["conservatism"] = TrueNormJson(config, r);
  (*j)["certified"] = r.certified;
  (*j)["margin"] = d["margin"];
  (*j)["certify"] = d;
  return r.certified ? 0 : 1;
}

nlohmann::json TrueNormJson(const Config& config, const synth::DesignResult& r) {
  const synth::Plant plant = ToSynthPlant(config.plant);
  if (r.K.size() == 0 || !r.K.allFinite() || !synth::HasDisturbanceBlock(plant) || !synth::HasOutputBlock(plant) ||
      !std::isfinite(r.gamma) || !std::isfinite(r.tau_bar_s))
    return nullptr;
  const synth::TrueNormFigures t =
      r.true_norm ? *r.true_norm : synth::EvaluateTrueNorm(plant, r.K, r.gamma, r.tau_bar_s);
  return {{"true_max_hinf_norm", NumberOrNull(t.max_norm)},
          {"true_tau_limit_s", NumberOrNull(t.tau_limit_s)},
          {"delay_margin_s", NumberOrNull(t.delay_margin_s)},
          {"tau_bar_over_true_limit", NumberOrNull(t.tau_ratio)},
          {"gamma_over_true_norm", NumberOrNull(t.gamma_ratio)}};
}

void PrintCertifySummary(const nlohmann::json& j) {
  const auto& c = j["certify"];
  const std::string what = c["method"] == "bessel_legendre"
                               ? "Bessel-Legendre (order " + c["order"].dump() + ", " + c["pieces"].dump() + " pieces)"
                               : "Theorem 1";
  std::printf("%s with K fixed at gamma = %g, tau_bar = %s: %s, %s; %s %s\n", what.c_str(), c["gamma"].get<double>(),
              Ms(c["tau_bar_s"].get<double>(), 3).c_str(), c["certified"].get<bool>() ? "CERTIFIED" : "not certified",
              MarginText(c).c_str(), c["solver"]["backend"].get<std::string>().c_str(),
              c["solver"]["termination"].get<std::string>().c_str());
  if (c.contains("conservatism") && !c["conservatism"].is_null()) {
    const auto& k = c["conservatism"];
    std::printf("true figures: norm reaches gamma at tau = %s (tau_bar / that = %s), max norm on [0, tau_bar] %s "
                "(gamma / that = %s)\n",
                k["true_tau_limit_s"].is_null() ? "never" : Ms(k["true_tau_limit_s"].get<double>(), 3).c_str(),
                k["tau_bar_over_true_limit"].dump().c_str(), k["true_max_hinf_norm"].dump().c_str(),
                k["gamma_over_true_norm"].dump().c_str());
  }
}

std::string DesignBrief(const nlohmann::json& d) {
  std::ostringstream s;
  s << d["method"].get<std::string>() << " gamma=" << d["gamma"].dump() << " tau_bar=" << d["tau_bar_s"].dump()
    << " s: " << (d["certified"].get<bool>() ? "CERTIFIED" : "not certified") << ", " << MarginText(d)
    << ", K = " << d["K"].dump();
  return s.str();
}

std::string MarginText(const nlohmann::json& d) {
  // The one margin users gate on (check --min-margin): the certificate's, recomputed from the
  // matrices; the solver's own figures follow as details.
  const nlohmann::json cm = d.contains("certificate_margin") ? d["certificate_margin"]["scaled"] : nlohmann::json();
  return "certificate margin " + cm.dump() + " (solver margin raw " + d["margin"]["raw"].dump() + ", relative " +
         d["margin"]["relative"].dump() + ")";
}

}  // namespace tausynth::cli

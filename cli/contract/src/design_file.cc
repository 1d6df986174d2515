#include "tausynth/contract/design_file.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>


#include "tausynth/contract/common.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/value_checks.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/problem_config.h"
#include "tausynth/sim/quarter_car.h"

namespace tausynth::contract {

synth::Plant ToSynthPlant(const PlantConfig& p) {
  synth::Plant s;
  s.A = p.dynamics.A;
  s.B1 = p.dynamics.B1;
  s.B2 = p.dynamics.B2;
  s.C1 = p.performance.C;
  s.D12 = p.performance.D;
  s.C2 = p.C2;  // empty: every state measured
  if (s.C1.rows() == 0) {
    // No performance output: pure stability (synth drops the z block when C1 = D12 = 0).
    s.C1 = Eigen::MatrixXd::Zero(1, s.A.rows());
    s.D12 = Eigen::MatrixXd::Zero(1, s.B2.cols());
  }
  return s;
}

synth::Backend AutoBackend(int n) {
  return n >= kAutoSdpStates && synth::BackendAvailable(synth::Backend::kCsdp) ? synth::Backend::kCsdp
                                                                              : synth::Backend::kBarrier;
}

synth::Backend ParseSolver(const std::string& name) {
  synth::Backend b;
  try {
    b = synth::BackendFromString(name);
  } catch (const std::invalid_argument&) {
    throw UsageError("--solver: expected auto or one of " + synth::BackendNames() + ", got '" + name + "'");
  }
  if (!synth::BackendAvailable(b))
    throw UsageError("--solver " + name + ": not in this build (" + SolverAvailability() + ")");
  return b;
}

std::string SolverAvailability() {
  std::string s;
  for (synth::Backend b : synth::AllBackends())
    s += (s.empty() ? "" : ", ") + synth::ToString(b) + (synth::BackendAvailable(b) ? "" : " (not built)");
  return s;
}

synth::DesignOptions MakeDesignOptions(const Config& config, const SolverSettings& f) {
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
  if (f.memory_limit_gb) {
    if (!(*f.memory_limit_gb > 0.0) || !std::isfinite(*f.memory_limit_gb))
      throw UsageError("--memory-limit: expected GB > 0, got " + Fmt(*f.memory_limit_gb));
    o.memory_limit_bytes = *f.memory_limit_gb * 1e9;
  }
  o.brl_seed = f.brl_seed;
  o.backend = f.solver == "auto" ? AutoBackend(config.plant.dynamics.n()) : ParseSolver(f.solver);
  o.sdp.max_iterations = f.max_iterations;
  if (f.paper_seeds && config.plant.type == "quarter_car") {
    o.seed_gains = {sim::PaperControllerI(), sim::PaperControllerII()};  // Section 5
  }
  if (config.gain && config.gain->rows() == config.plant.dynamics.m()) o.seed_gains.push_back(*config.gain);
  o.min_certificate_margin = config.design.min_margin;
  o.order = f.order >= 0 ? f.order : config.design.order;
  o.pieces = f.pieces >= 0 ? f.pieces : config.design.pieces;
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  return o;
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
  if (s.C2.size()) j["C2"] = MatrixToJson(s.C2);  // the measured output of an output feedback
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
  if (j.contains("C2")) {
    p.C2 = matrix("C2");
    if (p.C2.cols() != n || p.C2.rows() < 1) throw InputError(where, 0, "plant.C2", "must be py x n with py >= 1");
  }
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
  j["method"] = r.method;
  j["gamma"] = NumberOrNull(r.gamma);
  j["tau_bar_s"] = NumberOrNull(r.tau_bar_s);
  j["K"] = MatrixToJson(r.K);
  if (r.order >= 0) {  // a hierarchy of order N over pieces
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
  double worst_rel = -INFINITY;
  for (const auto& c : r.checks) {
    checks.push_back({{"name", c.name}, {"size", c.size}, {"max_eig_raw", NumberOrNull(c.max_eig_raw)},
                      {"max_eig_relative", NumberOrNull(c.max_eig_relative)},
                      {"max_eig_scaled", NumberOrNull(c.max_eig_scaled)},
                      {"rounding_bound", NumberOrNull(c.rounding_bound)}, {"proven", c.proven}, {"required", c.required},
                      {"coordinates", c.coordinates}, {"passed", c.passed}});
    if (!c.required) continue;  // the margin is the proof's
    worst_rel = std::max(worst_rel, c.max_eig_relative);
  }
  j["checks"] = checks;
  // The certificate margin recomputed from the matrices: how far the worst inequality is from 0.
  j["certificate_margin"] = {{"scaled", NumberOrNull(synth::CertificateMargin(r))},
                             {"relative", NumberOrNull(r.checks.empty() ? NAN : -worst_rel)}};
  j["gain_consistency"] = NumberOrNull(r.gain_consistency);
  j["certificate_message"] = r.certificate_message;
  // Why no design can be certified, found before any solve (synth::Diagnose); null otherwise.
  j["diagnosis"] = r.diagnosis.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.diagnosis);
  // Backend-neutral; Ipopt's own status only where Ipopt ran the returned solve.
  const synth::DesignSummary& s = r.summary;
  j["solver"] = {{"backend", s.solver},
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

synth::StoredDesign StoredDesignFromJson(const nlohmann::json& d, const PlantConfig& plant, const std::string& where) {
  synth::StoredDesign s;
  s.method = d.contains("method") && d["method"].is_string() ? d["method"].get<std::string>() : "";
  if (s.method.empty()) throw InputError(where, 0, "method", "missing in the design");
  if (!d.contains("gamma")) throw InputError(where, 0, "gamma", "missing in the design (a number)");
  if (!d["gamma"].is_number()) throw InputError(where, 0, "gamma", "must be a number, got " + d["gamma"].dump());
  s.gamma = d["gamma"].get<double>();
  if (!(s.gamma > 0.0) || !std::isfinite(s.gamma))
    throw InputError(where, 0, "gamma", "must be a finite number > 0, got " + d["gamma"].dump());
  // Every matrix: an array of rows of finite numbers (an overflowing 1e999 is not a number).
  auto matrix = [&](const nlohmann::json& v, const std::string& key) {
    try {
      Eigen::MatrixXd M = MatrixFromJson(v, key);
      if (!M.allFinite()) throw std::invalid_argument(key + ": a non-finite entry");
      return M;
    } catch (const std::invalid_argument& e) {
      throw InputError(where, 0, key, e.what());
    }
  };
  // A controller other than state feedback by K: the certificate is of its closed loop; K (F C2
  // for a static output feedback) is then only for the readers of the gain.
  if (d.contains("controller")) {
    const synth::Controller c = ControllerFromJson(d["controller"], where);
    if (c.type != synth::ControllerType::kState) s.controller = c;
    else s.K = c.K;
  }
  const bool dynamic = s.controller && s.controller->type == synth::ControllerType::kDynamicOutput;
  if (!d.contains("K") && !dynamic) throw InputError(where, 0, "K", "missing in the design");
  if (d.contains("K") && !(dynamic && d["K"].is_null())) s.K = matrix(d["K"], "K");
  if (d.contains("robust")) {
    const nlohmann::json& rb = d["robust"];
    if (!rb.is_object() || !rb.contains("vertices") || !rb.contains("claim") || !rb["claim"].is_string())
      throw InputError(where, 0, "robust", "expected an object {claim, description, vertices}");
    s.vertices = VerticesFromJson(rb["vertices"], where);
    s.set_claim = rb["claim"].get<std::string>();
  }
  if (!d.contains("certificate") || !d["certificate"].is_object())
    throw InputError(where, 0, "certificate", "missing in the design (an object of matrices)");
  for (auto it = d["certificate"].begin(); it != d["certificate"].end(); ++it)
    s.matrices[it.key()] = matrix(it.value(), "certificate." + it.key());
  // The delay bound the design claims: a number in [0, 10] s, or absent (a delay-free design).
  if (d.contains("tau_bar_s")) {
    if (!d["tau_bar_s"].is_number())
      throw InputError(where, 0, "tau_bar_s", "must be a number (s), got " + d["tau_bar_s"].dump());
    const double t = d["tau_bar_s"].get<double>();
    if (!(t >= 0) || !std::isfinite(t) || t > 10)
      throw InputError(where, 0, "tau_bar_s", "must be a delay in [0, 10] s, got " + d["tau_bar_s"].dump());
    s.tau_bar_s = t;
  }
  if (d.contains("order")) {
    if (!d["order"].is_number_integer() || d["order"].get<long>() < 0 || d["order"].get<long>() > 64)
      throw InputError(where, 0, "order", "must be an integer in [0, 64], got " + d["order"].dump());
    s.order = d["order"].get<int>();
  }
  if (d.contains("breakpoints_s")) {
    if (!d["breakpoints_s"].is_array()) throw InputError(where, 0, "breakpoints_s", "must be an array of delays (s)");
    std::vector<double> b;
    for (const auto& x : d["breakpoints_s"]) {
      if (!x.is_number()) throw InputError(where, 0, "breakpoints_s", "not a number: " + x.dump());
      b.push_back(x.get<double>());
    }
    s.breakpoints_s = b;
  }
  s.plant = ToSynthPlant(plant);
  if (s.controller && s.controller->type == synth::ControllerType::kStaticOutput && s.K.size()) {
    // K is F C2: a file whose K is not that is not one design.
    const Eigen::MatrixXd FC2 = s.controller->StateGain(s.plant);
    if (FC2.rows() != s.K.rows() || FC2.cols() != s.K.cols() ||
        (FC2 - s.K).norm() > 1e-9 * std::max(1.0, FC2.norm()))
      throw InputError(where, 0, "K", "is not F C2 of the design's static output feedback controller");
  }
  return s;
}

}  // namespace tausynth::contract

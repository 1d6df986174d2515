// The public design API (design.h): argument checks, then the registered method's strategy
// (methods/method.h). No method is named here.

#include "tausynth/synth/design.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "diagnosis.h"
#include "methods/lmi_driver.h"
#include "methods/method.h"

namespace tausynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckCommon(const Plant& plant, const DesignOptions& o) {
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
}
void CheckGamma(const Plant& plant, double gamma) {
  if (plant.IsPureStability()) return;  // γ is ignored
  if (!(gamma > 0.0) || !(gamma <= kMaxGamma))
    throw std::invalid_argument("gamma must be in (0, " + std::to_string(kMaxGamma) + "] (kMaxGamma)");
}
// τ̄ as the method claims it: > 0 for a delay-dependent method; a delay-free one ignores it.
double CheckTau(const MethodInfo& m, double tau) {
  if (!m.delay_dependent) return 0.0;
  if (!(tau > 0.0) || !std::isfinite(tau))
    throw std::invalid_argument("tau_bar_s must be > 0 and finite for method " + m.name);
  return tau;
}
void CheckGain(const Plant& plant, const Eigen::MatrixXd& K) {
  if (K.rows() != plant.m() || K.cols() != plant.n() || !K.allFinite())
    throw std::invalid_argument("K must be m x n and finite");
}
// A state-feedback result names its controller (the K it certified).
DesignResult Completed(DesignResult r, const Plant& plant) {
  const Controller& c = r.controller;
  if (c.type == ControllerType::kState && c.K.size() == 0 && r.K.rows() == plant.m() && r.K.cols() == plant.n())
    r.controller = Controller::State(r.K);
  return r;
}

// Every backend solve of a call emits one "solve" progress event (lmi_driver.h, RunSolve): the
// call's summary counts those events, so that a progress line and the summary are one quantity
// (every start, phase, seed, piece and order of the call).
class CountedOptions {
 public:
  explicit CountedOptions(const DesignOptions& o) : o_(o), n_(std::make_shared<std::atomic<int>>(0)) {
    ProgressSink inner = o.progress;
    std::shared_ptr<std::atomic<int>> n = n_;
    o_.progress = [inner, n](const ProgressEvent& e) {
      if (e.kind == "solve") ++*n;
      if (inner) inner(e);
    };
  }
  const DesignOptions& get() const { return o_; }
  DesignResult Counted(DesignResult r) const {
    r.summary.solves = n_->load();
    return r;
  }

 private:
  DesignOptions o_;
  std::shared_ptr<std::atomic<int>> n_;
};

const Method& DesignMethod(const std::string& name) {
  const Method& m = FindMethod(name);
  if (!m.info().designs_gain)
    throw std::invalid_argument("method " + name + " certifies a given gain and designs none (use Certify)");
  return m;
}

// Min γ with a certificate-margin target: from the min-γ result r (certified, below the target),
// max-margin designs at γ (1 + u), u = 1e-3, 4e-3, 1.6e-2, … until one reaches the target, then
// bisection to min_gamma_tolerance. For a convex condition the margin of a max-margin design grows
// with γ (its feasible set does), so the bracket [not reached, reached] holds the smallest such γ;
// for a local method (Theorem 1's alternation, the true-norm design) it is the search's answer.
DesignResult TargetMargin(const Method& m, MethodCall c, DesignResult r) {
  const DesignOptions& o = *c.options;
  const double target = o.min_certificate_margin;
  if (!(target > 0.0) || !r.certified || MeetsMarginTarget(r, target) || !(r.gamma > 0.0)) return r;
  const auto t0 = std::chrono::steady_clock::now();
  const double before_s = r.summary.wall_time_s;
  DesignSummary total;
  total.SetCounts(r.summary);
  const double reached = CertificateMargin(r);
  DesignResult best;
  bool have = false;
  const double lo_start = r.gamma;
  double lo = r.gamma, hi = std::numeric_limits<double>::infinity();
  auto probe = [&](double g) {
    c.gamma = g;
    c.warm = have ? &best : &r;
    DesignResult d = Completed(m.MaxMargin(c), *c.plant);
    total.Accumulate(d.summary);
    if (MeetsMarginTarget(d, target)) {
      hi = g;
      best = std::move(d);
      have = true;
    } else {
      lo = g;
    }
  };
  for (double u = 1e-3; !have && u < 1e3 && !c.stop.StopRequested(); u *= 4.0) probe(r.gamma * (1.0 + u));
  for (int k = 0; k < 40 && have && hi - lo > o.min_gamma_tolerance * hi && !c.stop.StopRequested(); ++k)
    probe(0.5 * (lo + hi));
  // The result (the point that reaches the target, else the min-γ point) carries the call's
  // counts and time; a stop before the bracket closed is the stop's status, never converged.
  DesignResult out = have ? std::move(best) : std::move(r);
  char b[200];
  if (have)
    std::snprintf(b, sizeof b, "; certificate margin >= %g from gamma %.6g (the min-gamma point %.6g has %.3g)", target,
                  out.gamma, lo_start, reached);
  else
    std::snprintf(b, sizeof b, "; no gamma up to %.6g reached the certificate margin %g (at %.6g: %.3g)", lo, target,
                  lo_start, reached);
  out.summary.message += b;
  out.summary.SetCounts(total);
  out.summary.wall_time_s = before_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (c.stop.StopRequested() && !(have && hi - lo <= o.min_gamma_tolerance * hi)) MarkStopped(c.stop, &out.summary);
  return out;
}

}  // namespace

double DefaultMemoryLimitBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double half = pages > 0 && page > 0 ? 0.5 * static_cast<double>(pages) * static_cast<double>(page) : 4e9;
  return std::min(4.0 * 1024 * 1024 * 1024, half);
}

double CertificateMargin(const DesignResult& r) {
  double worst = -std::numeric_limits<double>::infinity();
  bool any = false;
  for (const CertificateCheck& k : r.checks) {
    if (!k.required) continue;
    any = true;
    worst = std::max(worst, k.max_eig_scaled);
  }
  return any ? -worst : std::numeric_limits<double>::quiet_NaN();
}

bool MeetsMarginTarget(const DesignResult& r, double min_certificate_margin) {
  return r.certified && CertificateMargin(r) >= min_certificate_margin;
}

bool DesignOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  std::string sub;
  {
    bool known = false;
    for (Backend b : AllBackends()) known = known || b == backend;
    if (!known) return fail("options.backend must be one of " + BackendNames());
    if (!BackendAvailable(backend))
      return fail("options.backend: " + ToString(backend) + " is not in this build (an optional SDP library; see scripts/setup)");
  }
  if (!sdp.IsValid(&sub)) return fail("options.sdp." + sub);
  if (!barrier.IsValid(&sub)) return fail("options.barrier." + sub);
  if (!alternation.IsValid(&sub)) return fail("options.alternation." + sub);
  if (!ipopt.IsValid(&sub)) return fail("options.ipopt." + sub);
  if (!certificate.IsValid(&sub)) return fail("options." + sub);
  if (!(min_gamma_margin > 0.0) || !std::isfinite(min_gamma_margin)) return fail("options.min_gamma_margin must be > 0");
  if (!(min_gamma_tolerance > 0.0) || !(min_gamma_tolerance < 1.0)) return fail("options.min_gamma_tolerance must be in (0, 1)");
  if (!(min_gamma_start >= 0.0) || !std::isfinite(min_gamma_start)) return fail("options.min_gamma_start must be >= 0");
  if (random_starts < 0) return fail("options.random_starts must be >= 0");
  if (!(min_certificate_margin >= 0.0) || !std::isfinite(min_certificate_margin))
    return fail("options.min_certificate_margin must be >= 0 and finite");
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) return fail("options.time_limit_s must be >= 0");
  if (!(memory_limit_bytes > 0.0)) return fail("options.memory_limit_bytes must be > 0");
  if (order < 0 || order > 12) return fail("options.order must be in [0, 12]");
  if (pieces < 0) return fail("options.pieces must be >= 0");
  if (max_pieces < 1) return fail("options.max_pieces must be >= 1");
  if (!true_norm.IsValid(&sub)) return fail("options.true_norm." + sub);
  for (const auto& K : seed_gains)
    if (!K.allFinite()) return fail("options.seed_gains has a non-finite entry");
  return true;
}

bool TrueNormOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (tau_points < 2) return fail("tau_points must be >= 2");
  if (max_refinements < 0) return fail("max_refinements must be >= 0");
  if (!(refine_tolerance > 0.0) || !std::isfinite(refine_tolerance)) return fail("refine_tolerance must be > 0");
  if (max_evaluations < 10) return fail("max_evaluations must be >= 10");
  if (!(relative_tolerance > 0.0) || !std::isfinite(relative_tolerance)) return fail("relative_tolerance must be > 0");
  if (omega_grid_points < 50) return fail("omega_grid_points must be >= 50");
  if (!(gamma_tolerance > 0.0) || !std::isfinite(gamma_tolerance)) return fail("gamma_tolerance must be > 0");
  if (!(tau_tolerance > 0.0) || !std::isfinite(tau_tolerance)) return fail("tau_tolerance must be > 0");
  if (max_order < 0 || max_order > 12) return fail("max_order must be in [0, 12]");
  return true;
}

bool DesignSummary::IsUsable() const {
  return termination == SolveTermination::kConverged || termination == SolveTermination::kAcceptable;
}

void DesignSummary::Accumulate(const DesignSummary& other) {
  solves += other.solves;
  newton_steps += other.newton_steps;
  ipopt_iterations += other.ipopt_iterations;
}

void DesignSummary::SetCounts(const DesignSummary& other) {
  solves = other.solves;
  newton_steps = other.newton_steps;
  ipopt_iterations = other.ipopt_iterations;
}

std::string DesignSummary::BriefReport() const {
  char buf[320];
  // A call that ran no solve (a diagnosis before it) names no start.
  const std::string from = start.empty() ? "" : ", start " + start;
  std::snprintf(buf, sizeof buf, "%s (%s%s%s)%s, %d iterations; %d solves, %d Newton steps, %d Ipopt iterations, %.1f ms",
                ToString(termination).c_str(), solver.c_str(), ipopt ? " " : "",
                ipopt ? ToString(ipopt->solver_return).c_str() : "", from.c_str(), iterations, solves,
                newton_steps, ipopt_iterations, 1e3 * wall_time_s);
  return buf;
}

std::string DesignSummary::FullReport() const {
  std::ostringstream s;
  s << "Design summary\n"
    << "  termination          " << ToString(termination) << "\n"
    << "  message              " << message << "\n"
    << "  backend              " << ToString(backend) << " (of the returned solve: " << solver << ")\n"
    << "  start                " << start << "\n"
    << "  iterations           " << iterations << " (returned solve)\n"
    << "  solves               " << solves << "\n"
    << "  Newton steps         " << newton_steps << " (all solves)\n"
    << "  Ipopt iterations     " << ipopt_iterations << " (all solves)\n";
  if (std::isfinite(solver_min_gamma)) s << "  min gamma reached    " << solver_min_gamma << "\n";
  if (ipopt) {
    s << "  Ipopt return         " << ToString(ipopt->solver_return) << " (application status "
      << ipopt->application_status << ")\n";
    if (!ipopt->callback_error.empty()) s << "  Ipopt callback error " << ipopt->callback_error << "\n";
  }
  s << "  wall time            " << wall_time_s << " s\n";
  return s.str();
}

bool Problem::IsPlainStateFeedback() const {
  return set.vertices.size() == 1 && set.interior.empty() && controller.type == ControllerType::kState &&
         controller.mask.size() == 0;
}

Problem Problem::Of(const Plant& plant) {
  Problem p;
  p.set.vertices = {plant};
  p.set.vertex_labels = {"nominal"};
  return p;
}

bool Problem::IsValid(std::string* why, const MethodInfo* m) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  std::string sub;
  if (!set.IsValid(&sub)) return fail(sub);
  if (!controller.IsValid(nominal(), &sub)) return fail(sub);
  if (!m) return true;
  if (std::find(m->controllers.begin(), m->controllers.end(), controller.type) == m->controllers.end())
    return fail("method " + m->name + " does not take " + ToString(controller.type) +
                " controllers (it designs state feedback for one plant)");
  if ((set.vertices.size() > 1 || !set.interior.empty()) && !m->plant_sets)
    return fail("method " + m->name + " takes one plant, not a plant set");
  const bool masked = controller.mask.size() || controller.mask_Ac.size() || controller.mask_Bc.size() ||
                      controller.mask_Cc.size();
  if (masked && !m->structure) return fail("method " + m->name + " takes no structure mask");
  return true;
}

namespace {

void CheckProblem(const Problem& problem, const MethodInfo& m) {
  std::string why;
  if (!problem.IsValid(&why, &m)) throw std::invalid_argument(why);
}

MethodCall CallOf(const Problem& problem, const DesignOptions& options, const DesignResult* warm) {
  MethodCall c;
  c.plant = &problem.nominal();
  c.problem = &problem;
  c.options = &options;
  c.stop = CallStop(options);
  c.warm = warm;
  return c;
}

}  // namespace

DesignResult Design(const Problem& problem, const std::string& method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(problem.nominal(), options);
  const CountedOptions counted(options);
  const Method& m = DesignMethod(method);
  CheckProblem(problem, m.info());
  CheckGamma(problem.nominal(), gamma);
  MethodCall c = CallOf(problem, counted.get(), warm_start);
  c.gamma = gamma;
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  if (auto d = Diagnosed(problem, method, gamma, c.tau_bar_s, options, nullptr)) return *d;
  return counted.Counted(Completed(m.MaxMargin(c), *c.plant));
}

DesignResult DesignMinGamma(const Problem& problem, const std::string& method, double tau_bar_s,
                            const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(problem.nominal(), options);
  const CountedOptions counted(options);
  const Method& m = DesignMethod(method);
  CheckProblem(problem, m.info());
  if (problem.nominal().IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  MethodCall c = CallOf(problem, counted.get(), warm_start);
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  if (auto d = Diagnosed(problem, method, kNaN, c.tau_bar_s, options, nullptr)) return *d;
  return counted.Counted(TargetMargin(m, c, Completed(m.CertifiedMinGamma(c), *c.plant)));
}

DesignResult Certify(const Problem& problem, const std::string& method, const Controller& controller, double gamma,
                     double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(problem.nominal(), options);
  const CountedOptions counted(options);
  const Method& m = FindGivenGainMethod(method);
  CheckProblem(problem, m.info());
  std::string why;
  if (!controller.IsValid(problem.nominal(), &why, &problem.controller)) throw std::invalid_argument(why);
  CheckGamma(problem.nominal(), gamma);
  MethodCall c = CallOf(problem, counted.get(), warm_start);
  c.gamma = gamma;
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  c.controller = &controller;
  if (controller.type == ControllerType::kState) c.gain = &controller.K;
  if (auto d = Diagnosed(problem, m.info().name, gamma, c.tau_bar_s, options, &controller)) return *d;
  return counted.Counted(Completed(m.MaxMargin(c), *c.plant));
}

DesignResult CertifyMinGamma(const Problem& problem, const std::string& method, const Controller& controller,
                             double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start,
                             double gamma_floor) {
  CheckCommon(problem.nominal(), options);
  const CountedOptions counted(options);
  const Method& m = FindGivenGainMethod(method);
  CheckProblem(problem, m.info());
  std::string why;
  if (!controller.IsValid(problem.nominal(), &why, &problem.controller)) throw std::invalid_argument(why);
  if (problem.nominal().IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  if (!(gamma_floor >= 0.0) || !std::isfinite(gamma_floor)) throw std::invalid_argument("gamma_floor must be >= 0");
  MethodCall c = CallOf(problem, counted.get(), warm_start);
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  c.controller = &controller;
  if (controller.type == ControllerType::kState) c.gain = &controller.K;
  c.gamma_floor = gamma_floor;
  if (auto d = Diagnosed(problem, m.info().name, kNaN, c.tau_bar_s, options, &controller)) return *d;
  return counted.Counted(Completed(m.MinGamma(c), *c.plant));
}

DesignResult Design(const Plant& plant, const std::string& method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(plant, options);
  const CountedOptions counted(options);
  const Method& m = DesignMethod(method);
  CheckGamma(plant, gamma);
  MethodCall c;
  c.plant = &plant;
  c.gamma = gamma;
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  c.options = &counted.get();
  c.stop = CallStop(options);
  c.warm = warm_start;
  if (auto d = Diagnosed(Problem::Of(plant), method, gamma, c.tau_bar_s, options, nullptr)) return *d;
  return counted.Counted(Completed(m.MaxMargin(c), *c.plant));
}

DesignResult DesignMinGamma(const Plant& plant, const std::string& method, double tau_bar_s,
                            const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(plant, options);
  const CountedOptions counted(options);
  const Method& m = DesignMethod(method);
  if (plant.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  MethodCall c;
  c.plant = &plant;
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  c.options = &counted.get();
  c.stop = CallStop(options);
  c.warm = warm_start;
  if (auto d = Diagnosed(Problem::Of(plant), method, kNaN, c.tau_bar_s, options, nullptr)) return *d;
  return counted.Counted(TargetMargin(m, c, Completed(m.CertifiedMinGamma(c), *c.plant)));
}

DesignResult Certify(const Plant& plant, const std::string& method, const Eigen::MatrixXd& K, double gamma,
                     double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(plant, options);
  const CountedOptions counted(options);
  CheckGain(plant, K);
  const Method& m = FindGivenGainMethod(method);
  CheckGamma(plant, gamma);
  MethodCall c;
  c.plant = &plant;
  c.gamma = gamma;
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  c.gain = &K;
  c.options = &counted.get();
  c.stop = CallStop(options);
  c.warm = warm_start;
  const Controller given = Controller::State(K);
  if (auto d = Diagnosed(Problem::Of(plant), m.info().name, gamma, c.tau_bar_s, options, &given)) return *d;
  return counted.Counted(Completed(m.MaxMargin(c), *c.plant));
}

DesignResult CertifyMinGamma(const Plant& plant, const std::string& method, const Eigen::MatrixXd& K,
                             double tau_bar_s, const DesignOptions& options, const DesignResult* warm_start,
                             double gamma_floor) {
  CheckCommon(plant, options);
  const CountedOptions counted(options);
  CheckGain(plant, K);
  const Method& m = FindGivenGainMethod(method);
  if (plant.IsPureStability())
    throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  if (!(gamma_floor >= 0.0) || !std::isfinite(gamma_floor)) throw std::invalid_argument("gamma_floor must be >= 0");
  MethodCall c;
  c.plant = &plant;
  c.tau_bar_s = CheckTau(m.info(), tau_bar_s);
  c.gain = &K;
  c.options = &counted.get();
  c.stop = CallStop(options);
  c.warm = warm_start;
  c.gamma_floor = gamma_floor;
  const Controller given = Controller::State(K);
  if (auto d = Diagnosed(Problem::Of(plant), m.info().name, kNaN, c.tau_bar_s, options, &given)) return *d;
  return counted.Counted(Completed(m.MinGamma(c), *c.plant));
}

}  // namespace tausynth::synth

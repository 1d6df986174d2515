// "bessel_legendre": the Bessel–Legendre hierarchy of order N (Seuret & Gouaisbaut 2015) for a
// given gain, one functional per piece of [0, τ̄] (bessel_legendre_certificate.h); with K free,
// the gain search on the true delayed-loop norm (true_norm/) paired with that certificate.

#include <cmath>
#include <limits>
#include <stdexcept>

#include "methods/bessel_legendre/bessel_legendre_analysis.h"
#include "methods/bessel_legendre/bessel_legendre_cover.h"
#include "methods/method.h"
#include "methods/true_norm/true_norm_design.h"
#include "search/search_engine.h"
#include "tausynth/synth/bessel_legendre_certificate.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::synth {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The problem of a call: its own, or the plant alone with state feedback.
const Problem& Of(const MethodCall& c, Problem* tmp) {
  if (c.problem) return *c.problem;
  *tmp = Problem::Of(c.P());
  return *tmp;
}

bool IsSet(const Problem& p) { return p.set.vertices.size() > 1 || !p.set.interior.empty(); }

// The controller's true worst-case norm on [0, τ̄] over the set: no certificate can go below it
// (a floor of the min-γ bisection), 0 when it is not finite.
double NormFloor(const Problem& problem, const Controller& c, double tau_bar_s) {
  const double f = IsSet(problem) ? EvaluateWorstCase(problem.set, c, tau_bar_s, 5).norm
                                  : EvaluateTrueNorm(problem.nominal(), c, kNaN, tau_bar_s, 5).max_norm;
  return std::isfinite(f) ? f : 0.0;
}

// A given controller's certificate: its controller, state gain, and over a set the worst case
// and the claim.
DesignResult Finish(const Problem& problem, const Controller& c, double tau_bar_s, DesignResult r) {
  r.controller = c;
  r.K = c.type == ControllerType::kDynamicOutput ? Eigen::MatrixXd() : c.StateGain(problem.nominal());
  if (IsSet(problem)) {
    r.worst_case = EvaluateWorstCase(problem.set, c, tau_bar_s);
    r.set_claim = r.certified ? ToString(problem.set.claim) : "";
  }
  return r;
}

class BesselLegendreMethod final : public Method {
 public:
  const MethodInfo& info() const override {
    static const MethodInfo kInfo = [] {
      MethodInfo i;
      i.name = "bessel_legendre";
      i.summary = "the Bessel-Legendre hierarchy of order N over pieces of [0, tau_bar] for a given gain; with K "
                  "free, the gain minimising the true worst-case norm of the delayed loop, then certified";
      i.designs_gain = true;
      i.given_gain_method = "bessel_legendre";
      i.convex = true;
      i.has_order_and_pieces = true;
      i.delay_free_method = "brl";
      i.matrices = {"piece<i>.P", "piece<i>.S", "piece<i>.R"};
      i.needs = "convex LMI";
      i.controllers = {ControllerType::kState, ControllerType::kStaticOutput, ControllerType::kDynamicOutput};
      i.plant_sets = true;
      i.structure = true;
      return i;
    }();
    return kInfo;
  }

  DesignResult MaxMargin(const MethodCall& c) const override {
    Problem tmp;
    const Problem& pb = Of(c, &tmp);
    Controller given;
    if (c.Given(&given))
      return Finish(pb, given, c.tau_bar_s,
                    AnalyzeBesselLegendre(CloseLoops(pb.set.vertices, given), c.gamma, c.tau_bar_s, c.O(), c.stop));
    return DesignTrueNorm(pb, c.gamma, c.tau_bar_s, c.O(), c.stop);
  }

  DesignResult MinGamma(const MethodCall& c) const override {
    Problem tmp;
    const Problem& pb = Of(c, &tmp);
    Controller given;
    if (c.Given(&given))
      return Finish(pb, given, c.tau_bar_s,
                    AnalyzeBesselLegendreMinGamma(CloseLoops(pb.set.vertices, given), c.tau_bar_s, c.O(), c.stop,
                                                  c.gamma_floor));
    if (c.warm && (c.warm->K.size() || c.warm->controller.type != ControllerType::kState)) {
      // A continuation (the frontier): the last point's controller starts the gain search.
      TrueNormStart w;
      w.label = "warm";
      w.K = c.warm->K;
      if (c.warm->controller.type == pb.controller.type &&
          (c.warm->controller.type != ControllerType::kState || c.warm->controller.K.size()))
        w.controller = c.warm->controller;
      if (w.Of().IsValid(pb.nominal(), nullptr) && w.Of().type == pb.controller.type) {
        const std::vector<TrueNormStart> warm = {w};
        return DesignTrueNormMinGamma(pb, c.tau_bar_s, c.O(), c.stop, &warm);
      }
    }
    return DesignTrueNormMinGamma(pb, c.tau_bar_s, c.O(), c.stop);
  }

  SearchSummary MaxTauBar(const Problem& problem, double gamma, const SearchOptions& o,
                          const StopToken& stop) const override {
    if (!o.fixed_gain && !o.fixed_controller) return TrueNormMaxTauBar(problem, gamma, o, stop);
    // A given controller: the greedy cover of pieces, the certificate's own way to certify [0, τ̄].
    const Controller c = o.fixed_controller ? *o.fixed_controller : Controller::State(*o.fixed_gain);
    SearchRun run(o, SearchQuantity::kTauBar, gamma, stop);
    const CoverResult cover = CoverMaxTauBar(CloseLoops(problem.set.vertices, c), gamma, o, kNaN, &run);
    SearchSummary s = CoverSummary(cover, run);
    if (s.design) *s.design = Finish(problem, c, s.design->tau_bar_s, *s.design);
    return s;
  }

  SearchSummary MinGammaSearch(const Problem& problem, double tau_bar_s, const SearchOptions& o,
                               const StopToken& stop) const override {
    // The hierarchy's min γ is itself a certified bisection (bessel_legendre_analysis.h): one
    // probe, recorded by the engine.
    SearchRun run(o, SearchQuantity::kGamma, tau_bar_s, stop);
    const DesignOptions d = run.ProbeOptions(o.design);
    MethodCall c;
    c.plant = &problem.nominal();
    c.problem = &problem;
    c.tau_bar_s = tau_bar_s;
    c.gain = o.fixed_gain ? &*o.fixed_gain : nullptr;
    c.controller = o.fixed_controller ? &*o.fixed_controller : nullptr;
    c.options = &d;
    c.stop = stop;
    Controller given;
    if (c.Given(&given)) c.gamma_floor = NormFloor(problem, given, tau_bar_s);
    const auto t0 = SearchRun::Clock::now();
    auto r = std::make_shared<DesignResult>(MinGamma(c));
    ProbeOutcome out;
    out.certified = r->certified;
    out.margin = std::isfinite(r->margin.relative) ? r->margin.relative : -1.0;
    out.solves = r->summary.solves;
    out.newton_steps = r->summary.newton_steps;
    out.design = r;
    run.Record(r->gamma, "min gamma", out, std::chrono::duration<double>(SearchRun::Clock::now() - t0).count());
    BracketSearchSummary b;
    b.has_certified = r->certified;
    b.best_certified = r->certified ? r->gamma : 0.0;
    // Below the pieces' own minimum the hierarchy (this order, these pieces) certifies nothing.
    b.has_bound = std::isfinite(r->summary.solver_min_gamma);
    b.not_found_beyond = b.has_bound ? r->summary.solver_min_gamma : 0.0;
    b.termination = r->certified ? BracketTermination::kConverged : BracketTermination::kNoCertifiedPoint;
    b.message = r->certified ? "min gamma of the hierarchy (" + std::to_string(r->pieces()) + " pieces, order " +
                                   std::to_string(r->order) + ")"
                             : r->certificate_message.empty() ? "no gain was certified"
                                                               : "not certified: " + r->certificate_message;
    if (stop.StopRequested()) b.termination = BracketTermination::kTimeLimit;
    SearchSummary s = run.Finish(b, info().name);
    s.design = *r;
    return s;
  }

  DesignResult FrontierPoint(const MethodCall& c, int* solves) const override {
    MethodCall call = c;
    Controller given;
    if (c.Given(&given)) {
      // The delay-free point is taken at a tiny τ̄ without a floor; elsewhere the true norm is one.
      Problem tmp;
      if (c.tau_bar_s > 1e-6) call.gamma_floor = NormFloor(Of(c, &tmp), given, c.tau_bar_s);
      DesignResult r = MinGamma(call);
      *solves += r.summary.solves;
      return r;
    }
    DesignResult r = MinGamma(call);
    *solves += r.summary.solves;
    if (!r.certified && c.warm && !c.stop.StopRequested()) {
      // The last point's gain alone did not certify here: the full set of starts.
      call.warm = nullptr;
      DesignResult full = MinGamma(call);
      *solves += full.summary.solves;
      full.summary.solves += r.summary.solves;
      r = std::move(full);
    }
    return r;
  }

  CertificateReport Check(const StoredDesign& d, const CertificateOptions& co) const override {
    // The hierarchy of order N over the stored pieces, rebuilt from piece<i>.P/S/R alone.
    if (!d.order || *d.order < 0)
      throw StoredDesignError("order", "a bessel_legendre design needs its order (an integer >= 0)");
    if (!d.breakpoints_s || d.breakpoints_s->size() < 2)
      throw StoredDesignError("breakpoints_s", "a bessel_legendre design needs its piece breakpoints (an array of >= 2 delays)");
    if (!d.tau_bar_s) throw StoredDesignError("tau_bar_s", "a bessel_legendre design needs tau_bar_s");
    const double tau_bar = *d.tau_bar_s;
    const std::vector<double>& b = *d.breakpoints_s;
    const bool has_io = HasDisturbanceBlock(d.plant) || HasOutputBlock(d.plant);
    // The closed loops the certificate is of: the controller's (state feedback by K unless the
    // design names another controller) at the plant, or at every vertex of its set.
    const Controller c = d.controller ? *d.controller : Controller::State(d.K);
    const std::vector<Plant> plants = d.vertices.empty() ? std::vector<Plant>{d.plant} : d.vertices;
    CertificateReport rep;
    try {
      rep = CheckBesselLegendre(CloseLoops(plants, c), has_io ? d.gamma : 1.0, *d.order, b, d.matrices, co);
    } catch (const std::invalid_argument& e) {
      throw StoredDesignError("certificate", e.what());
    }
    // The claim: the pieces must cover [0, τ̄].
    if (std::abs(b.back() - tau_bar) > 1e-12 * std::max(1.0, tau_bar) || b.front() != 0.0) {
      rep.certified = false;
      rep.message += (rep.message.empty() ? "" : "; ") + std::string("the pieces do not cover [0, tau_bar]");
    }
    return rep;
  }
};

}  // namespace

const Method& BesselLegendreMethodInstance() {
  static const BesselLegendreMethod kMethod;
  return kMethod;
}

}  // namespace tausynth::synth

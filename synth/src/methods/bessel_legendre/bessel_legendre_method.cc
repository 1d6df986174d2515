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

// The gain's true worst-case norm on [0, τ̄]: no certificate can go below it (a floor of the
// min-γ bisection), 0 when it is not finite.
double NormFloor(const Plant& plant, const Eigen::MatrixXd& K, double tau_bar_s) {
  const double f = EvaluateTrueNorm(plant, K, kNaN, tau_bar_s, 5).max_norm;
  return std::isfinite(f) ? f : 0.0;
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
      return i;
    }();
    return kInfo;
  }

  DesignResult MaxMargin(const MethodCall& c) const override {
    if (c.gain) return AnalyzeBesselLegendre(c.P(), *c.gain, c.gamma, c.tau_bar_s, c.O(), c.stop);
    return DesignTrueNorm(c.P(), c.gamma, c.tau_bar_s, c.O(), c.stop);
  }

  DesignResult MinGamma(const MethodCall& c) const override {
    if (c.gain) return AnalyzeBesselLegendreMinGamma(c.P(), *c.gain, c.tau_bar_s, c.O(), c.stop, c.gamma_floor);
    if (c.warm && c.warm->K.size() && c.warm->K.allFinite()) {
      // A continuation (the frontier): the last point's gain starts the gain search.
      const std::vector<TrueNormStart> warm = {{"warm", c.warm->K}};
      return DesignTrueNormMinGamma(c.P(), c.tau_bar_s, c.O(), c.stop, &warm);
    }
    return DesignTrueNormMinGamma(c.P(), c.tau_bar_s, c.O(), c.stop);
  }

  SearchSummary MaxTauBar(const Plant& plant, double gamma, const SearchOptions& o,
                          const StopToken& stop) const override {
    if (!o.fixed_gain) return TrueNormMaxTauBar(plant, gamma, o, stop);
    // A given gain: the greedy cover of pieces, the certificate's own way to certify [0, τ̄].
    SearchRun run(o, SearchQuantity::kTauBar, gamma, stop);
    const CoverResult cover = CoverMaxTauBar(plant, *o.fixed_gain, gamma, o, kNaN, &run);
    return CoverSummary(cover, run);
  }

  SearchSummary MinGammaSearch(const Plant& plant, double tau_bar_s, const SearchOptions& o,
                               const StopToken& stop) const override {
    // The hierarchy's min γ is itself a certified bisection (bessel_legendre_analysis.h): one
    // probe, recorded by the engine.
    SearchRun run(o, SearchQuantity::kGamma, tau_bar_s, stop);
    const DesignOptions d = run.ProbeOptions(o.design);
    MethodCall c;
    c.plant = &plant;
    c.tau_bar_s = tau_bar_s;
    c.gain = o.fixed_gain ? &*o.fixed_gain : nullptr;
    c.options = &d;
    c.stop = stop;
    if (c.gain) c.gamma_floor = NormFloor(plant, *c.gain, tau_bar_s);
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
                             : "not certified: " + r->certificate_message;
    if (stop.StopRequested()) b.termination = BracketTermination::kTimeLimit;
    SearchSummary s = run.Finish(b, info().name);
    s.design = *r;
    return s;
  }

  DesignResult FrontierPoint(const MethodCall& c, int* solves) const override {
    MethodCall call = c;
    if (c.gain) {
      // The delay-free point is taken at a tiny τ̄ without a floor; elsewhere the true norm is one.
      if (c.tau_bar_s > 1e-6) call.gamma_floor = NormFloor(c.P(), *c.gain, c.tau_bar_s);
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
    CertificateReport rep;
    try {
      rep = CheckBesselLegendre(d.plant, d.K, has_io ? d.gamma : 1.0, *d.order, b, d.matrices, co);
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

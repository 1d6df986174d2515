#pragma once
// A method is a strategy object behind one interface (DESIGN.md): it builds its problem on the
// modelling layer, gives its starts, checks its certificate from stored matrices, names its
// matrices and says what a design may claim. One registry (registry.cc) maps a method's name to
// it; the entry points (design.cc), the one search engine (search/), the frontier and the check
// of stored designs dispatch through the registry and never switch on a method's name.
//
// Adding a method: a folder under methods/ with a class implementing Method, and one line in
// registry.cc.
//
// The methods of today:
//  - "theorem1": Theorem 1 of the paper (Eqs. 7, 8 ⇔ 27, 19) with K free, bilinear;
//  - "brl": the delay-free state-feedback bounded real lemma (the paper's Controller II);
//  - "fixed_gain": Theorem 1 with K given, an LMI (the certifier of "theorem1" for a given gain);
//  - "bessel_legendre": the Bessel–Legendre hierarchy with K given (piecewise over [0, τ̄]); with K
//    free it pairs a gain search on the true delayed-loop norm with that certificate.
//
// Layering (no call loops): the entry points call a Method; a Method calls the search engine
// and other Methods' internal entry (never the public entry points); the search engine calls
// only the Prober it is given.

#include <string>

#include <Eigen/Dense>

#include "tausynth/synth/design.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/stored_design.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// One call of a method at a point.
struct MethodCall {
  const Plant* plant = nullptr;      // the nominal plant (the problem's first vertex)
  const Problem* problem = nullptr;  // the set and the controller's shape (may be null: plant alone,
                                     // state feedback)
  double gamma = std::numeric_limits<double>::quiet_NaN();      // max margin: the γ; min γ: unused
  double tau_bar_s = std::numeric_limits<double>::quiet_NaN();  // s
  const Eigen::MatrixXd* gain = nullptr;  // a given state-feedback gain (certify it), or null
  const Controller* controller = nullptr;  // a given controller of any type (certify it), or null
  const DesignOptions* options = nullptr;
  StopToken stop;                      // the call's deadline and cancellation
  const DesignResult* warm = nullptr;  // a previous result to start from (may be null)
  // Min γ: a γ known not to be certifiable (e.g. the gain's true worst-case norm), or 0.
  double gamma_floor = 0.0;

  const Plant& P() const { return *plant; }
  // The given controller: *controller, or state feedback by *gain; false if none was given.
  bool Given(Controller* c) const;
  const DesignOptions& O() const { return *options; }
};

class Method {
 public:
  virtual ~Method() = default;
  virtual const MethodInfo& info() const = 0;

  // Max margin at (γ, τ̄): a design (gain null) or the certificate of a given gain.
  virtual DesignResult MaxMargin(const MethodCall& call) const = 0;
  // The smallest certified γ at τ̄.
  virtual DesignResult MinGamma(const MethodCall& call) const = 0;

  // The largest certified τ̄ at γ and the smallest certified γ at τ̄ (search.h). The defaults
  // bracket the quantity with MaxMargin probes (search/design_search.cc), continued from the
  // nearest certified design, with full multi-start rounds for non-convex methods.
  virtual SearchSummary MaxTauBar(const Problem& problem, double gamma, const SearchOptions& options,
                                  const StopToken& stop) const;
  virtual SearchSummary MinGammaSearch(const Problem& problem, double tau_bar_s, const SearchOptions& options,
                                       const StopToken& stop) const;
  // One point of the frontier at τ̄ > 0 from the last certified point (may be null). Default:
  // CertifiedMinGamma, then γ backed off a little by MaxMargin while not certified (up to 3 times).
  virtual DesignResult FrontierPoint(const MethodCall& call, int* solves) const;

  // The smallest certified γ at τ̄ as every entry point reports it (`design --min-gamma`, `search
  // --min-gamma`, the frontier): MinGamma for a convex method or a given controller (its
  // optimum); for a non-convex method the search's answer, MinGamma from call.warm as the first
  // estimate and then the certified bracket of MaxMargin probes (design_search.cc), since the
  // min-γ solve alone stops where its own starts stall. The summary counts every probe.
  DesignResult CertifiedMinGamma(const MethodCall& call) const;

  // The certificate of a stored design, from its matrices alone, with this method's claim
  // rules. Throws StoredDesignError (naming the field) for a design whose fields cannot make
  // this method's certificate.
  virtual CertificateReport Check(const StoredDesign& design, const CertificateOptions& options) const = 0;
};

// The method of a name; throws std::invalid_argument listing the names for an unknown one.
const Method& FindMethod(const std::string& name);
// The method that certifies a given gain for the method `name` (its info().given_gain_method).
const Method& FindGivenGainMethod(const std::string& name);

}  // namespace tausynth::synth

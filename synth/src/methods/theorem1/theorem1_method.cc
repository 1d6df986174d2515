// "theorem1": Theorem 1 of the paper (Eqs. 7, 8 ⇔ 27, 19) with K free, in the variables of (27),
// (19) (theorem1_condition.cc), bilinear in ({K}, {P, Z}). A given gain is certified by
// "fixed_gain", the same inequalities with K fixed.

#include <stdexcept>

#include "methods/lmi_driver.h"
#include "methods/method.h"
#include "methods/theorem1/theorem1_formulation.h"
#include "methods/theorem1/theorem1_min_gamma.h"

namespace tausynth::synth {
namespace {

class Theorem1Method final : public Method {
 public:
  const MethodInfo& info() const override {
    static const MethodInfo kInfo = [] {
      MethodInfo i;
      i.name = "theorem1";
      i.summary = "the paper's Theorem 1 (Eqs. 7, 8 <=> 27, 19): stability and H-inf norm < gamma for every constant "
                  "delay in [0, tau_bar], K designed inside the bilinear condition";
      i.designs_gain = true;
      i.given_gain_method = "fixed_gain";
      i.delay_free_method = "brl";
      i.matrices = {"P", "X", "Y", "Z", "Q", "L", "R", "W", "M", "N", "V"};
      i.needs = "bilinear";
      return i;
    }();
    return kInfo;
  }

  DesignResult MaxMargin(const MethodCall& c) const override {
    if (c.gain) throw std::invalid_argument("theorem1 designs K: a given gain is certified by fixed_gain");
    ConditionSpec spec;
    spec.gamma = c.P().IsPureStability() ? 1.0 : c.gamma;
    spec.gamma_ref = spec.gamma;
    spec.tau = c.tau_bar_s;
    DesignSummary total;
    return SolveLmi(formulation_, c.P(), spec, c.O(), c.warm, c.stop, DesignClock::now(), &total);
  }

  DesignResult MinGamma(const MethodCall& c) const override {
    if (c.gain) throw std::invalid_argument("theorem1 designs K: a given gain is certified by fixed_gain");
    return Theorem1MinGamma(c.P(), c.tau_bar_s, c.O(), c.warm, c.stop);
  }

  CertificateReport Check(const StoredDesign& d, const CertificateOptions& co) const override {
    return CheckStoredTheorem1(d, co);
  }

 private:
  Theorem1Formulation formulation_;
};

}  // namespace

const Method& Theorem1MethodInstance() {
  static const Theorem1Method kMethod;
  return kMethod;
}

}  // namespace tausynth::synth

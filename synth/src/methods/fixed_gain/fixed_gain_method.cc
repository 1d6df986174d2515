// "fixed_gain": Theorem 1's (27), (19) with the gain K given, an LMI in (P, X, Y, Z, Q): which
// (τ̄, γ) does Theorem 1 certify for a given gain, such as a published one (NOTES.md item 9)?

#include <stdexcept>

#include "methods/lmi_driver.h"
#include "methods/method.h"
#include "methods/theorem1/theorem1_formulation.h"

namespace tausynth::synth {
namespace {

class FixedGainMethod final : public Method {
 public:
  const MethodInfo& info() const override {
    static const MethodInfo kInfo = [] {
      MethodInfo i;
      i.name = "fixed_gain";
      i.summary = "Theorem 1 (Eqs. 27, 19) with a given gain K: an LMI, so a bracket in tau_bar or gamma is a true one";
      i.given_gain_method = "fixed_gain";
      i.convex = true;
      i.matrices = {"P", "X", "Y", "Z", "Q", "L", "R", "W", "M", "N", "V"};
      i.needs = "convex LMI";
      return i;
    }();
    return kInfo;
  }

  DesignResult MaxMargin(const MethodCall& c) const override {
    ConditionSpec spec;
    spec.gamma = c.P().IsPureStability() ? 1.0 : c.gamma;
    spec.gamma_ref = spec.gamma;
    spec.tau = c.tau_bar_s;
    spec.K_fixed = Gain(c);
    DesignSummary total;
    return SolveLmi(formulation_, c.P(), spec, c.O(), c.warm, c.stop, DesignClock::now(), &total);
  }

  DesignResult MinGamma(const MethodCall& c) const override {
    ConditionSpec spec;
    spec.tau = c.tau_bar_s;
    spec.K_fixed = Gain(c);
    return MinGammaLmi(formulation_, c.P(), spec, c.O(), c.warm, c.stop);
  }

  CertificateReport Check(const StoredDesign& d, const CertificateOptions& co) const override {
    return CheckStoredTheorem1(d, co);
  }

 private:
  static const Eigen::MatrixXd& Gain(const MethodCall& c) {
    if (!c.gain) throw std::invalid_argument("fixed_gain certifies a given gain: none was given");
    return *c.gain;
  }
  FixedGainFormulation formulation_;
};

}  // namespace

const Method& FixedGainMethodInstance() {
  static const FixedGainMethod kMethod;
  return kMethod;
}

}  // namespace tausynth::synth

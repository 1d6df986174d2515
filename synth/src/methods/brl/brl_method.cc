// "brl": the delay-free state-feedback bounded real lemma (the paper's Controller II), in
// (L, V) with K = V L⁻¹ (brl_condition.cc). It certifies τ = 0 only: a design claims τ̄ = 0.

#include <cmath>
#include <stdexcept>

#include "methods/brl/brl_formulation.h"
#include "methods/lmi_driver.h"
#include "methods/method.h"

namespace tausynth::synth {
namespace {

class BrlMethod final : public Method {
 public:
  const MethodInfo& info() const override {
    static const MethodInfo kInfo = [] {
      MethodInfo i;
      i.name = "brl";
      i.summary = "the delay-free state-feedback bounded real lemma (the paper's Controller II); certifies tau = 0 only";
      i.designs_gain = true;
      i.delay_dependent = false;
      i.convex = true;
      i.delay_free_method = "brl";
      i.matrices = {"L", "V", "P"};
      i.needs = "convex LMI";
      return i;
    }();
    return kInfo;
  }

  DesignResult MaxMargin(const MethodCall& c) const override {
    if (c.gain) throw std::invalid_argument("brl: no certificate for a given gain (use fixed_gain or bessel_legendre)");
    ConditionSpec spec;
    spec.gamma = c.P().IsPureStability() ? 1.0 : c.gamma;
    spec.gamma_ref = spec.gamma;
    spec.tau = 0.0;
    DesignSummary total;
    return SolveLmi(formulation_, c.P(), spec, c.O(), c.warm, c.stop, DesignClock::now(), &total);
  }

  DesignResult MinGamma(const MethodCall& c) const override {
    if (c.gain) throw std::invalid_argument("brl: no certificate for a given gain (use fixed_gain or bessel_legendre)");
    ConditionSpec spec;
    spec.tau = 0.0;
    return MinGammaLmi(formulation_, c.P(), spec, c.O(), c.warm, c.stop);
  }

  SearchSummary MaxTauBar(const Problem&, double, const SearchOptions&, const StopToken&) const override {
    throw std::invalid_argument("brl is delay-free: it certifies tau_bar = 0 only (a tau_bar search needs theorem1 "
                                "or bessel_legendre)");
  }
  SearchSummary MinGammaSearch(const Problem&, double, const SearchOptions&, const StopToken&) const override {
    throw std::invalid_argument("brl is delay-free: its smallest gamma is at tau_bar = 0 (the frontier's first point)");
  }

  CertificateReport Check(const StoredDesign& d, const CertificateOptions& co) const override {
    for (const char* k : {"L", "V"})
      if (!d.matrices.count(k)) throw StoredDesignError("certificate", std::string("a brl certificate needs ") + k);
    CertificateReport rep;
    try {
      rep = CheckBrl(d.plant, d.K, d.gamma, d.matrices, co);
    } catch (const std::invalid_argument& e) {
      throw StoredDesignError("certificate", e.what());
    }
    // A BRL certificate proves nothing about delays: the design must claim τ̄ = 0.
    if (d.tau_bar_s && *d.tau_bar_s != 0.0) {
      rep.certified = false;
      rep.message += std::string(rep.message.empty() ? "" : "; ") +
                     "a brl certificate is delay-free: it proves nothing for tau_bar_s > 0";
    }
    return rep;
  }

 private:
  BrlFormulation formulation_;
};

}  // namespace

const Method& BrlMethodInstance() {
  static const BrlMethod kMethod;
  return kMethod;
}

}  // namespace tausynth::synth

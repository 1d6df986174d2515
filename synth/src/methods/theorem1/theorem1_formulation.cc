// Theorem 1's formulations for the multi-start driver (theorem1_formulation.h).

#include "methods/theorem1/theorem1_formulation.h"

#include <cmath>

#include "methods/brl/brl_formulation.h"
#include "methods/lmi_driver.h"
#include "methods/theorem1/theorem1_condition.h"
#include "methods/theorem1/theorem1_starts.h"
#include "tausynth/synth/certificate.h"
#include "tausynth/synth/stored_design.h"

namespace tausynth::synth {
namespace {

// given_gain: the gain was given (Theorem 1's condition is then convex, and a negative margin says
// the point is infeasible for it); else it was designed, and a start may have missed a gain.
void CertifyTheorem1(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o, bool given_gain,
                     DesignResult* r) {
  AddTheorem1LForm(r->K, &r->certificate);
  const CertificateReport rep = CheckTheorem1(plant, r->K, r->gamma, spec.tau, r->certificate, o);
  r->checks = rep.checks;
  r->gain_consistency = rep.gain_consistency;
  r->certified = rep.certified;
  r->certificate_message = rep.message;
  if (!r->certified && std::isfinite(r->margin.raw) && r->margin.raw <= 0.0)
    r->certificate_message =
        "margin " + std::to_string(r->margin.raw) + " <= 0 (" +
        (given_gain ? std::string("infeasible at this point for the given gain")
                    : std::string("no feasible point found from these starts: Theorem 1 is bilinear in K, and "
                                  "`search --max-tau-bar`, which continues from a smaller tau_bar, can find a gain "
                                  "the starts miss")) +
        "); " + rep.message;
}

}  // namespace

const std::string& Theorem1Formulation::name() const {
  static const std::string kName = "theorem1";
  return kName;
}

std::unique_ptr<LmiCondition> Theorem1Formulation::Build(const Plant& balanced, const ConditionSpec& spec) const {
  return std::make_unique<Theorem1Condition>(balanced, spec);
}

std::vector<Start> Theorem1Formulation::EarlyStarts(const LmiCondition& cond, const PlantScaling& sc,
                                                    const DesignOptions& o, const DesignResult* warm) const {
  return EarlyTheorem1Starts(cond, sc, o, warm);
}

std::vector<Start> Theorem1Formulation::LateStarts(const LmiCondition& cond, const PlantScaling& sc,
                                                   const Plant& plant, const DesignOptions& o, const StopToken& stop,
                                                   DesignSummary* total) const {
  // The BRL gain at the same γ seeds the late starts: solved here, only when the cheap starts
  // failed.
  Eigen::MatrixXd brl_gain;
  if (o.brl_seed) {
    DesignOptions ob = o;
    ob.brl_seed = false;
    ob.random_starts = 0;
    ob.seed_gains.clear();
    ob.on_start = nullptr;  // its starts are the seed's, not this design's
    ConditionSpec bs;
    const ConditionSpec& spec = cond.spec();
    bs.gamma = std::isfinite(spec.gamma) ? spec.gamma : spec.gamma_ref;
    bs.gamma_ref = bs.gamma;
    DesignSummary brl_total;
    const DesignResult brl = SolveLmi(BrlFormulation(), plant, bs, ob, nullptr, stop, DesignClock::now(), &brl_total);
    total->Accumulate(brl_total);
    if (brl_total.termination == SolveTermination::kTimeLimit || brl_total.termination == SolveTermination::kUserStop)
      total->termination = brl_total.termination;
    if (brl.K.size() && brl.K.allFinite() && brl.certificate.count("L")) brl_gain = sc.GainToScaled(brl.K);
  }
  return LateTheorem1Starts(cond, o, brl_gain);
}

bool Theorem1Formulation::StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                                          Start* s) const {
  return Theorem1StartFromResult(r, sc, cond, s);
}

void Theorem1Formulation::Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
                                  DesignResult* r) const {
  CertifyTheorem1(plant, spec, o, false, r);
}

const std::string& FixedGainFormulation::name() const {
  static const std::string kName = "fixed_gain";
  return kName;
}

std::unique_ptr<LmiCondition> FixedGainFormulation::Build(const Plant& balanced, const ConditionSpec& spec) const {
  return std::make_unique<Theorem1Condition>(balanced, spec);
}

std::vector<Start> FixedGainFormulation::EarlyStarts(const LmiCondition& cond, const PlantScaling& sc,
                                                     const DesignOptions& o, const DesignResult* warm) const {
  return FixedGainStarts(cond, sc, o, warm);
}

bool FixedGainFormulation::StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                                           Start* s) const {
  return Theorem1StartFromResult(r, sc, cond, s);
}

void FixedGainFormulation::Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
                                   DesignResult* r) const {
  CertifyTheorem1(plant, spec, o, true, r);
}

CertificateReport CheckStoredTheorem1(const StoredDesign& d, const CertificateOptions& co) {
  if (!d.tau_bar_s || !(*d.tau_bar_s > 0.0))
    throw StoredDesignError("tau_bar_s", "a " + d.method + " design needs tau_bar_s > 0 (a delay-free design is brl)");
  try {
    return CheckTheorem1(d.plant, d.K, d.gamma, *d.tau_bar_s, d.matrices, co);  // (27), (19)
  } catch (const std::invalid_argument& e) {
    throw StoredDesignError("certificate", e.what());
  }
}

}  // namespace tausynth::synth

#pragma once
// The BRL as an LmiFormulation (lmi_condition.h): the multi-start driver's view of the method.

#include "methods/lmi_condition.h"

namespace tausynth::synth {

class BrlFormulation final : public LmiFormulation {
 public:
  const std::string& name() const override;
  bool convex() const override { return true; }
  double ClaimedTauBar(const ConditionSpec&) const override { return 0.0; }
  std::unique_ptr<LmiCondition> Build(const Plant& balanced, const ConditionSpec& spec) const override;
  // The warm start, L = c I with V = 0, and the random ones.
  std::vector<Start> EarlyStarts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                 const DesignResult* warm) const override;
  bool StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                       Start* s) const override;
  // P = L⁻¹ added, then CheckBrl.
  void Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
               DesignResult* r) const override;
};

}  // namespace tausynth::synth

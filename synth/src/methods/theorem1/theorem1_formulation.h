#pragma once
// Theorem 1 in the variables of (27), (19) as LmiFormulations (lmi_condition.h): with K free
// ("theorem1", bilinear) and with K given ("fixed_gain", an LMI). Both are certified by (27),
// −(19), −P, −Z, −Q with the gain itself (certificate.h, CheckTheorem1).

#include "methods/lmi_condition.h"
#include "tausynth/synth/stored_design.h"

namespace tausynth::synth {

class Theorem1Formulation final : public LmiFormulation {
 public:
  const std::string& name() const override;
  bool convex() const override { return false; }
  std::unique_ptr<LmiCondition> Build(const Plant& balanced, const ConditionSpec& spec) const override;
  // The warm start, then the seed gains.
  std::vector<Start> EarlyStarts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                 const DesignResult* warm) const override;
  // The BRL design at the same γ (options.brl_seed; its solves added to *total) and the random
  // starts around its gain.
  std::vector<Start> LateStarts(const LmiCondition& cond, const PlantScaling& sc, const Plant& plant,
                                const DesignOptions& o, const StopToken& stop, DesignSummary* total) const override;
  bool StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                       Start* s) const override;
  void Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
               DesignResult* r) const override;
};

class FixedGainFormulation final : public LmiFormulation {
 public:
  const std::string& name() const override;
  bool convex() const override { return true; }
  std::unique_ptr<LmiCondition> Build(const Plant& balanced, const ConditionSpec& spec) const override;
  // The warm start, the gain's closed-loop Lyapunov start, the random ones.
  std::vector<Start> EarlyStarts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                 const DesignResult* warm) const override;
  bool StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                       Start* s) const override;
  void Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
               DesignResult* r) const override;
};

// A stored Theorem 1 certificate (either formulation): (27), (19) with the stored gain.
CertificateReport CheckStoredTheorem1(const StoredDesign& d, const CertificateOptions& co);

}  // namespace tausynth::synth

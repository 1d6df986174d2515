#pragma once
// The state-feedback bounded real lemma (the paper's Controller II, delay ignored) in (L, V)
// with K = V L⁻¹, as an LmiProblem in balanced coordinates (an LMI).

#include "methods/lmi_condition.h"

namespace tausynth::synth {

class BrlCondition final : public LmiCondition {
 public:
  // sp: the plant in balanced coordinates. Throws std::invalid_argument for min γ on a plant
  // without an H∞ channel.
  BrlCondition(const Plant& sp, const ConditionSpec& spec);

  const LmiProblem& lmi() const override { return lmi_; }
  const Plant& plant() const override { return plant_; }
  const ConditionSpec& spec() const override { return spec_; }
  bool homogeneous() const override { return homogeneous_; }

  Eigen::VectorXd StartVector(const Start& s) const override;
  double StartMargin(const Start& s) const override;
  Start AsStart(const Eigen::VectorXd& x) const override;
  double Gamma(const Eigen::VectorXd& x) const override;
  Eigen::MatrixXd Gain(const Eigen::VectorXd& x) const override;

 private:
  void Build();
  void SetVariables(const Start& s, Eigen::VectorXd* x) const;

  Plant plant_;
  ConditionSpec spec_;
  LmiProblem lmi_;
  int n_ = 0, m_ = 0;
  bool has_w_ = false, has_z_ = false, homogeneous_ = false;
  MatrixVariable L_, V_, g_;
};

}  // namespace tausynth::synth

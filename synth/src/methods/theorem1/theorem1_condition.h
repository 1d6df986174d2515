#pragma once
// Theorem 1 of the paper in the variables of (27), (19) as an LmiProblem in balanced
// coordinates: (P, X, Y, Z, Q, K) with K free (bilinear in ({K}, {P, Z}): the alternation's two
// groups), or with K given (spec.K_fixed: an LMI, the fixed-gain analysis).

#include <memory>

#include "methods/lmi_condition.h"

namespace tausynth::synth {

class Theorem1Condition final : public LmiCondition {
 public:
  // sp: the plant in balanced coordinates; spec.tau > 0. Throws std::invalid_argument for min γ
  // on a plant without an H∞ channel.
  Theorem1Condition(const Plant& sp, const ConditionSpec& spec);

  const LmiProblem& lmi() const override { return lmi_; }
  const Plant& plant() const override { return plant_; }
  const ConditionSpec& spec() const override { return spec_; }
  bool homogeneous() const override { return homogeneous_; }
  bool gain_fixed() const { return spec_.K_fixed.size() > 0; }

  Eigen::VectorXd StartVector(const Start& s) const override;
  double StartMargin(const Start& s) const override;
  Start AsStart(const Eigen::VectorXd& x) const override;
  double Gamma(const Eigen::VectorXd& x) const override;
  Eigen::MatrixXd Gain(const Eigen::VectorXd& x) const override;

 private:
  void Build();  // Eqs. (27), (19) and the definiteness of P, Z, Q
  void SetVariables(const Start& s, bool normalise, Eigen::VectorXd* x) const;
  PolyMatrix Gamma2Block(int p) const;

  Plant plant_;
  ConditionSpec spec_;
  LmiProblem lmi_;
  int n_ = 0, m_ = 0;
  bool has_w_ = false, has_z_ = false, homogeneous_ = false;
  MatrixVariable P_, X_, Y_, Z_, Q_, K_, g_;
};

}  // namespace tausynth::synth

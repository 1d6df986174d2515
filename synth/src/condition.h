#pragma once
// The modelling of the three conditions as LmiProblems, in balanced coordinates
// (plant_scaling.h): Theorem 1 in the variables of (27), (19) with K free, the same with K fixed
// (the fixed-gain analysis, an LMI), and the state-feedback bounded real lemma. A Start is a
// point of a condition in matrix form; a Condition maps it to and from the problem's vector.

#include <limits>
#include <string>

#include <Eigen/Dense>

#include "tausynth/synth/design.h"
#include "tausynth/synth/lmi_problem.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

// What the LmiProblem is built for.
struct ConditionSpec {
  Method method = Method::kTheorem1;
  bool min_gamma = false;
  double gamma = std::numeric_limits<double>::quiet_NaN();  // fixed γ (max-margin mode)
  double gamma_ref = 1.0;  // block scaling of the disturbance row: 1/γ_ref
  double tau = 0.0;        // τ̄ (Theorem 1, fixed gain)
  Eigen::MatrixXd K_fixed;  // kFixedGain only, balanced coordinates
  // How the positive-definite Lyapunov variable (P of Theorem 1, L of the BRL) is represented:
  // true = C Cᵀ with diag(C) ≥ δ (the Ipopt NLP); false = free symmetric with −P ≺ 0 as one of
  // the inequalities, so that the conditions are affine (LMIs with K fixed) or bilinear in
  // ({K}, {P, Z}) for the barrier and alternation backends.
  bool cholesky = false;
  double cholesky_delta = 1e-7;
  double min_gamma_margin = 1e-5;  // t ≥ t_min in min mode
};

// A point of a condition in balanced coordinates. Empty matrices are filled by defaults.
struct Start {
  std::string label;
  Eigen::MatrixXd K, P, X, Y, Z, Q;  // Theorem 1 / fixed gain
  Eigen::MatrixXd L, V;              // BRL
  double gamma = std::numeric_limits<double>::quiet_NaN();  // min-γ mode
};

class Condition {
 public:
  // sp: the plant in balanced coordinates. Throws std::invalid_argument for min γ on a plant
  // without an H∞ channel.
  Condition(const Plant& sp, const ConditionSpec& spec);

  const LmiProblem& lmi() const { return lmi_; }
  const Plant& plant() const { return plant_; }
  const ConditionSpec& spec() const { return spec_; }
  // No w and no z block: pure stability, homogeneous inequalities (normalised by a trace bound).
  bool homogeneous() const { return homogeneous_; }

  // The problem's vector of a start, its margin completed (LmiProblem::CompleteStart).
  Eigen::VectorXd StartVector(const Start& s) const;
  // min_k −λ_max(G_k) at the start: its margin before any solve.
  double StartMargin(const Start& s) const;
  // Back from a vector.
  Start AsStart(const Eigen::VectorXd& x) const;
  double Gamma(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd Gain(const Eigen::VectorXd& x) const;

 private:
  void BuildBrl();       // brl_condition.cc
  void BuildTheorem1();  // theorem1_condition.cc
  void SetVariables(const Start& s, bool normalise, Eigen::VectorXd* x) const;
  PolyMatrix Gamma2Block(int p) const;

  Plant plant_;
  ConditionSpec spec_;
  LmiProblem lmi_;
  int n_ = 0, m_ = 0;
  bool has_w_ = false, has_z_ = false, homogeneous_ = false;
  MatrixVariable P_, X_, Y_, Z_, Q_, K_, L_, V_, g_;
};

}  // namespace tausynth::synth

#pragma once
// A condition modelled as one LmiProblem in balanced coordinates (modelling/plant_scaling.h),
// and what the multi-start driver (lmi_driver.h) needs of the method it belongs to: its
// problem, its starts, the names and coordinates of its matrices, and its certificate. Theorem 1
// (K free or fixed, methods/theorem1/) and the BRL (methods/brl/) are LmiFormulations; the
// Bessel–Legendre pieces have their own solver (methods/bessel_legendre/).

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "modelling/lmi_problem.h"
#include "modelling/plant_scaling.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/plant.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// What the LmiProblem is built for.
struct ConditionSpec {
  bool min_gamma = false;
  double gamma = std::numeric_limits<double>::quiet_NaN();  // fixed γ (max-margin mode)
  double gamma_ref = 1.0;   // block scaling of the disturbance row: 1/γ_ref
  double tau = 0.0;         // τ̄ (0 for a delay-free condition)
  Eigen::MatrixXd K_fixed;  // a given gain, balanced coordinates (empty: K is a variable)
  double min_gamma_margin = 1e-5;  // t ≥ t_min in min mode
};

// A point of a condition in matrix form, balanced coordinates: the condition's matrices by name
// ("K", "P", "X", …; "L", "V"). Missing matrices are filled by the condition's defaults.
struct Start {
  std::string label;
  bool warm = false;  // a previous result's point (a continuation): backends that can, trust it
  MatrixMap m;
  double gamma = std::numeric_limits<double>::quiet_NaN();  // min-γ mode

  const Eigen::MatrixXd& Get(const std::string& name) const;  // empty matrix when absent
};

// One condition's LmiProblem and the map between its vector and its matrices.
class LmiCondition {
 public:
  virtual ~LmiCondition() = default;
  virtual const LmiProblem& lmi() const = 0;
  virtual const Plant& plant() const = 0;  // balanced coordinates
  virtual const ConditionSpec& spec() const = 0;
  // No w and no z block: pure stability, homogeneous inequalities (normalised by a trace bound).
  virtual bool homogeneous() const = 0;

  // The problem's vector of a start, its margin completed (LmiProblem::CompleteStart).
  virtual Eigen::VectorXd StartVector(const Start& s) const = 0;
  // min_k −λ_max(G_k) at the start: its margin before any solve.
  virtual double StartMargin(const Start& s) const = 0;
  // Back from a vector (with "K" always set).
  virtual Start AsStart(const Eigen::VectorXd& x) const = 0;
  virtual double Gamma(const Eigen::VectorXd& x) const = 0;
  virtual Eigen::MatrixXd Gain(const Eigen::VectorXd& x) const = 0;
};

// A method whose condition is one LmiProblem: what the driver asks of it.
class LmiFormulation {
 public:
  virtual ~LmiFormulation() = default;
  // The registered method's name (DesignResult::method).
  virtual const std::string& name() const = 0;
  // Convex (every block affine): one optimum, so the first certified start suffices and an
  // ill-conditioned Lyapunov matrix is worth a retry in its own coordinates.
  virtual bool convex() const = 0;
  // The τ̄ a result claims for a spec (0 for a delay-free condition).
  virtual double ClaimedTauBar(const ConditionSpec& spec) const { return spec.tau; }
  // The problem for spec on the balanced plant. Throws std::invalid_argument for a spec it cannot
  // take (min γ without an H∞ channel).
  virtual std::unique_ptr<LmiCondition> Build(const Plant& balanced, const ConditionSpec& spec) const = 0;
  // The starts tried first: the warm start (a previous result, may be null), then the method's own.
  virtual std::vector<Start> EarlyStarts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                         const DesignResult* warm) const = 0;
  // The starts spent only when the early ones give no certificate (may solve other conditions:
  // their solves are added to *total). Default: none.
  virtual std::vector<Start> LateStarts(const LmiCondition& cond, const PlantScaling& sc, const Plant& plant,
                                        const DesignOptions& o, const StopToken& stop, DesignSummary* total) const;
  // The start a previous result (original coordinates, any method) gives; false if none.
  virtual bool StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond,
                               Start* s) const = 0;
  // Certifies r (K, γ and its certificate's matrices, original coordinates) for spec: completes
  // the derived matrices, sets checks, gain_consistency, certified and certificate_message.
  virtual void Certify(const Plant& plant, const ConditionSpec& spec, const CertificateOptions& o,
                       DesignResult* r) const = 0;
};

// −(γ/γ_ref)² I of size p, or −γ²/γ_ref² I with γ² the variable g in min mode: the disturbance
// row congruence-scaled by 1/γ_ref, so that the blocks of the LMIs are of one size.
PolyMatrix ScaledGamma2Block(const ConditionSpec& spec, const MatrixVariable& g, int p);

}  // namespace tausynth::synth

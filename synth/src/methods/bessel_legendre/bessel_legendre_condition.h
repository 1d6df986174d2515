#pragma once
// One piece [τ_lo, τ_hi] of the Bessel–Legendre condition of order N for a fixed gain
// (bessel_legendre_certificate.h) as an LmiProblem in balanced coordinates (plant_scaling.h):
// Φ(τ_lo) ≺ 0, Φ(τ_hi) ≺ 0, −P ≺ 0, −S ≺ 0, −R ≺ 0 in (P, S, R), sharing the margin. Every block
// is affine in (P, S, R) (and γ² in min mode): an LMI, solved by the barrier backend; the Ipopt
// backend takes the same problem as its slack-factor NLP (P free symmetric there too).

#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "modelling/lmi_problem.h"
#include "tausynth/synth/controller.h"
#include "tausynth/synth/plant.h"

namespace tausynth::synth {

struct BesselLegendreSpec {
  int order = 3;
  double tau_lo = 0.0;  // s, ≥ 0
  double tau_hi = 0.0;  // s, > tau_lo
  Eigen::MatrixXd K;    // balanced coordinates (one loop; for a set, the loops of the constructor)
  bool min_gamma = false;
  double gamma = std::numeric_limits<double>::quiet_NaN();  // max-margin mode
  double gamma_ref = 1.0;  // the disturbance row is congruence-scaled by 1/γ_ref
  double min_gamma_margin = 1e-5;
};

// A point of the piece, balanced coordinates.
struct BesselLegendrePoint {
  Eigen::MatrixXd P, S, R;
  double gamma = std::numeric_limits<double>::quiet_NaN();
};

class BesselLegendreCondition {
 public:
  // sp: the plant in balanced coordinates, with spec.K. Throws std::invalid_argument for a bad spec.
  BesselLegendreCondition(const Plant& sp, const BesselLegendreSpec& spec);
  // A set of closed loops (balanced, one state dimension) with one common functional: Φ at
  // every loop, in the Schur form (bessel_legendre_certificate.h) when there is more than one;
  // spec.K is ignored.
  BesselLegendreCondition(const std::vector<ClosedLoop>& loops, const BesselLegendreSpec& spec);

  const LmiProblem& lmi() const { return lmi_; }
  const BesselLegendreSpec& spec() const { return spec_; }
  const Plant& plant() const { return plant_; }
  bool homogeneous() const { return homogeneous_; }

  Eigen::VectorXd StartVector(const BesselLegendrePoint& s) const;
  double StartMargin(const BesselLegendrePoint& s) const;
  BesselLegendrePoint AsPoint(const Eigen::VectorXd& x) const;
  double Gamma(const Eigen::VectorXd& x) const;
  // A start: P = c blkdiag(P1, 0.1 (2j+1)²/τ_hi² P1 …), S = c P1 / 2, R = c r P1 / τ_hi with
  // P1 the Lyapunov shape of the delay-free loop, (c, r) by the best starting margin over a grid.
  BesselLegendrePoint DefaultStart() const { return default_start_; }

 private:
  void Build();
  PolyMatrix Phi(double tau, const ClosedLoop& loop) const;
  BesselLegendrePoint MakeDefaultStart() const;
  void SetVariables(const BesselLegendrePoint& s, Eigen::VectorXd* x) const;

  std::vector<ClosedLoop> loops_;
  Plant plant_;  // the first loop's plant
  BesselLegendreSpec spec_;
  LmiProblem lmi_;
  int n_ = 0, p_ = 0, q_ = 0;
  bool homogeneous_ = false;
  MatrixVariable P_, S_, R_, g_;
  BesselLegendrePoint default_start_;
};

}  // namespace tausynth::synth

#pragma once
// The solves behind bessel_legendre.h and the Bessel–Legendre searches: one piece at a time
// (max margin at γ, or min γ), certified on its own, and the union of pieces assembled into one
// DesignResult and certified again as a whole.

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "methods/bessel_legendre/bessel_legendre_condition.h"
#include "modelling/plant_scaling.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::synth {

// One piece [lo, hi], solved and checked.
struct BesselLegendrePiece {
  double lo = 0.0, hi = 0.0;
  bool valid = false;      // the backend returned a finite point
  bool certified = false;  // CheckBesselLegendre passed on this piece alone
  double gamma = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd P, S, R;     // original coordinates
  BesselLegendrePoint scaled;  // the balanced point (warm starts)
  Margin margin;
  DesignSummary summary;  // of this piece's solves (counts, the returned solve's status)
  std::string message;    // why not certified
};

class BesselLegendreSolver {
 public:
  // Balances the plant (options.balance). Every solve stops with `stop`. Throws
  // std::invalid_argument for invalid arguments.
  BesselLegendreSolver(const Plant& plant, const Eigen::MatrixXd& K, const DesignOptions& options,
                       StopToken stop = {});
  // A set of closed loops (controller.h, plant_set.h) with one functional common to all, balanced
  // by the first loop's plant.
  BesselLegendreSolver(const std::vector<ClosedLoop>& loops, const DesignOptions& options, StopToken stop = {});

  // Max margin at γ on [lo, hi]; warm (may be null) a previous piece whose balanced point starts
  // the solve.
  BesselLegendrePiece MaxMargin(double lo, double hi, double gamma, const BesselLegendrePiece* warm = nullptr) const;
  // Min γ on [lo, hi]: a max-margin solve at a γ with a positive margin (gamma_start, ×10 until
  // it is), then min γ² with the margin ≥ t_min. The returned piece is the min-γ point (its γ the
  // smallest reached), usually not certified (a point on the margin floor).
  BesselLegendrePiece MinGamma(double lo, double hi, double gamma_start) const;

  // The union of the pieces (in order, contiguous) as one result at γ, certified as a whole.
  DesignResult Assemble(const std::vector<BesselLegendrePiece>& pieces, double gamma) const;

  const Plant& plant() const { return plant_; }  // the first loop's
  const Eigen::MatrixXd& gain() const { return K_; }
  const std::vector<ClosedLoop>& loops() const { return loops_; }
  const DesignOptions& options() const { return o_; }
  int order() const { return o_.order; }
  const StopToken& stop() const { return stop_; }

 private:
  BesselLegendreSpec Spec(double lo, double hi) const;
  BesselLegendrePiece Finish(const BesselLegendreCondition& cond, const Eigen::VectorXd& x, const BackendSummary& bs,
                             double gamma) const;
  BackendSummary Run(const BesselLegendreCondition& cond, const Eigen::VectorXd& x0, Eigen::VectorXd* x) const;

  std::vector<ClosedLoop> loops_, scaled_;
  Plant plant_, sp_;
  Eigen::MatrixXd K_, Kt_;
  DesignOptions o_;
  StopToken stop_;
  PlantScaling sc_;
};

// The pieces' counts added up into *s (solves, Newton steps, Ipopt iterations).
void AccumulatePieces(const std::vector<BesselLegendrePiece>& pieces, DesignSummary* s);

}  // namespace tausynth::synth

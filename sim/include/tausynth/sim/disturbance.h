#pragma once
/// \file disturbance.h
/// The disturbance w(t) that drives the simulator (simulator.h): a function of time, or samples
/// on a uniform grid such as one period of the random road of Eq. (32).

#include <functional>

#include <Eigen/Dense>

namespace tausynth::sim {

/// A disturbance w(t) ∈ R^p, either a function of time or samples on a uniform grid.
class Disturbance {
 public:
  /// Writes w(t) into w[0..p−1].
  using Function = std::function<void(double t_s, double* w)>;

  /// w = 0 (free response of a zero state stays zero; useful for timing).
  static Disturbance Zero(int p);
  /// Any function of time. Throws std::invalid_argument if p < 1 or f is empty.
  static Disturbance FromFunction(int p, Function f);
  /// A scalar function (p = 1).
  static Disturbance FromScalarFunction(std::function<double(double t_s)> f);
  /// Samples: column j is w(j · spacing_s), j = 0..S−1 (p = samples.rows()). The simulator needs
  /// w at every step and half step, so dt/2 must be a whole multiple of spacing_s. If periodic,
  /// w(t + S · spacing_s) = w(t); otherwise the samples must cover [0, duration].
  /// Throws std::invalid_argument if the matrix is empty, not finite, or spacing_s <= 0.
  static Disturbance FromSamples(Eigen::MatrixXd samples, double spacing_s, bool periodic);

  int p() const { return p_; }
  bool is_sampled() const { return kind_ == Kind::kSamples; }
  bool is_periodic() const { return periodic_; }
  double spacing_s() const { return spacing_s_; }
  const Eigen::MatrixXd& samples() const { return samples_; }
  /// w(t) into w[0..p−1]. Samples: exact on the grid, 4-point Lagrange between points; periodic
  /// samples wrap, others use the nearest four samples at the ends.
  void Eval(double t_s, double* w) const;

 private:
  enum class Kind { kZero, kFunction, kSamples };
  Kind kind_ = Kind::kZero;
  int p_ = 0;
  Function f_;
  Eigen::MatrixXd samples_;
  double spacing_s_ = 0.0;
  bool periodic_ = false;
};

}  // namespace tausynth::sim

#pragma once
/// \file metrics.h
/// Per-output metrics of a time response: the mean square over the run, its square root (the
/// RMS of Eqs. 33–35: J = (1/T) ∫_0^T y(t)² dt, RMS = sqrt(J)), and the peak |y|.
///
/// The integral is the trapezoidal rule on equally spaced samples. For the periodic steady state
/// of a band-limited signal sampled above twice its highest frequency the trapezoidal rule is
/// exact, so the only discretisation error comes from the start-up transient.

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::sim {

/// Metrics of q outputs over [t_start, t_start + duration_s].
struct OutputMetrics {
  std::vector<std::string> names;  ///< q output names (may be empty)
  Eigen::VectorXd mean_square;     ///< (1/T) ∫ y² dt, in (unit of y)²
  Eigen::VectorXd rms;             ///< sqrt(mean_square), unit of y
  Eigen::VectorXd peak_abs;        ///< max |y| over the samples, unit of y
  double duration_s = 0.0;         ///< T of the average; 0 for a single sample (then J = y²)
  long samples = 0;                ///< number of samples accumulated

  int q() const { return static_cast<int>(mean_square.size()); }
  /// Row of output `name`, or −1.
  int Index(const std::string& name) const;
};

/// Streaming accumulation of OutputMetrics over equally spaced samples, without storing them.
class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(int q = 0) { Reset(q); }
  /// Forget everything; prepare for q outputs. Precondition q >= 0.
  void Reset(int q);
  int q() const { return static_cast<int>(sum_sq_.size()); }
  long samples() const { return count_; }
  /// Add one sample y[0..q−1]. The samples are taken to be dt apart.
  void Add(const double* y) {
    const int q = static_cast<int>(sum_sq_.size());
    for (int i = 0; i < q; ++i) {
      const double s = y[i] * y[i];
      sum_sq_[i] += s;
      last_sq_[i] = s;
      const double a = y[i] < 0 ? -y[i] : y[i];
      if (a > peak_[i]) peak_[i] = a;
    }
    if (count_ == 0) first_sq_ = last_sq_;
    ++count_;
  }
  /// Metrics for samples dt_s apart (trapezoidal rule). Precondition dt_s > 0.
  OutputMetrics Finish(double dt_s, const std::vector<std::string>& names = {}) const;

 private:
  std::vector<double> sum_sq_, first_sq_, last_sq_, peak_;
  long count_ = 0;
};

/// Metrics of a stored response y (q x K, column k at t_start + k dt_s). Throws
/// std::invalid_argument if dt_s <= 0 or names is neither empty nor of size q.
OutputMetrics ComputeMetrics(const Eigen::MatrixXd& y, double dt_s,
                             const std::vector<std::string>& names = {});

}  // namespace tausynth::sim

#include "tausynth/sim/metrics.h"

#include <cmath>
#include <stdexcept>

namespace tausynth::sim {

int OutputMetrics::Index(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

void MetricsAccumulator::Reset(int q) {
  if (q < 0) throw std::invalid_argument("MetricsAccumulator: q must be >= 0");
  sum_sq_.assign(q, 0.0);
  first_sq_.assign(q, 0.0);
  last_sq_.assign(q, 0.0);
  peak_.assign(q, 0.0);
  count_ = 0;
}

OutputMetrics MetricsAccumulator::Finish(double dt_s, const std::vector<std::string>& names) const {
  if (!(dt_s > 0.0)) throw std::invalid_argument("MetricsAccumulator::Finish: dt_s must be > 0");
  const int q = this->q();
  if (!names.empty() && static_cast<int>(names.size()) != q)
    throw std::invalid_argument("MetricsAccumulator::Finish: names must be empty or have q entries");
  OutputMetrics m;
  m.names = names;
  m.samples = count_;
  m.mean_square = Eigen::VectorXd::Zero(q);
  m.peak_abs = Eigen::VectorXd::Zero(q);
  m.duration_s = count_ > 1 ? static_cast<double>(count_ - 1) * dt_s : 0.0;
  for (int i = 0; i < q; ++i) {
    m.peak_abs(i) = peak_[i];
    if (count_ == 1) {
      m.mean_square(i) = sum_sq_[i];
    } else if (count_ > 1) {
      // Eqs. (33)–(35): (1/T) ∫_0^T y² dt, trapezoidal rule.
      const double integral = dt_s * (sum_sq_[i] - 0.5 * (first_sq_[i] + last_sq_[i]));
      m.mean_square(i) = std::max(0.0, integral / m.duration_s);
    }
  }
  m.rms = m.mean_square.cwiseSqrt();
  return m;
}

OutputMetrics ComputeMetrics(const Eigen::MatrixXd& y, double dt_s, const std::vector<std::string>& names) {
  if (!(dt_s > 0.0)) throw std::invalid_argument("ComputeMetrics: dt_s must be > 0");
  if (!names.empty() && static_cast<long>(names.size()) != y.rows())
    throw std::invalid_argument("ComputeMetrics: names must be empty or have one entry per row of y");
  MetricsAccumulator acc(static_cast<int>(y.rows()));
  Eigen::VectorXd col(y.rows());
  for (long k = 0; k < y.cols(); ++k) {
    col = y.col(k);
    acc.Add(col.data());
  }
  return acc.Finish(dt_s, names);
}

}  // namespace tausynth::sim

#include "tausynth/sim/disturbance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace tausynth::sim {

Disturbance Disturbance::Zero(int p) {
  if (p < 1) throw std::invalid_argument("Disturbance::Zero: p must be >= 1");
  Disturbance d;
  d.kind_ = Kind::kZero;
  d.p_ = p;
  return d;
}

Disturbance Disturbance::FromFunction(int p, Function f) {
  if (p < 1) throw std::invalid_argument("Disturbance::FromFunction: p must be >= 1");
  if (!f) throw std::invalid_argument("Disturbance::FromFunction: f is empty");
  Disturbance d;
  d.kind_ = Kind::kFunction;
  d.p_ = p;
  d.f_ = std::move(f);
  return d;
}

Disturbance Disturbance::FromScalarFunction(std::function<double(double)> f) {
  if (!f) throw std::invalid_argument("Disturbance::FromScalarFunction: f is empty");
  return FromFunction(1, [f = std::move(f)](double t, double* w) { w[0] = f(t); });
}

Disturbance Disturbance::FromSamples(Eigen::MatrixXd samples, double spacing_s, bool periodic) {
  if (samples.rows() < 1 || samples.cols() < 1)
    throw std::invalid_argument("Disturbance::FromSamples: samples must be non-empty (p x S)");
  if (!samples.allFinite()) throw std::invalid_argument("Disturbance::FromSamples: samples must be finite");
  if (!(spacing_s > 0.0) || !std::isfinite(spacing_s))
    throw std::invalid_argument("Disturbance::FromSamples: spacing_s must be finite and > 0");
  Disturbance d;
  d.kind_ = Kind::kSamples;
  d.p_ = static_cast<int>(samples.rows());
  d.samples_ = std::move(samples);
  d.spacing_s_ = spacing_s;
  d.periodic_ = periodic;
  return d;
}

void Disturbance::Eval(double t, double* w) const {
  switch (kind_) {
    case Kind::kZero:
      for (int i = 0; i < p_; ++i) w[i] = 0.0;
      return;
    case Kind::kFunction:
      f_(t, w);
      return;
    case Kind::kSamples:
      break;
  }
  const long S = static_cast<long>(samples_.cols());
  const double pos = t / spacing_s_;
  const double r = std::round(pos);
  auto wrap = [&](long j) {
    if (periodic_) {
      j %= S;
      return j < 0 ? j + S : j;
    }
    return std::clamp(j, 0L, S - 1);
  };
  if (std::abs(pos - r) <= 1e-9 * std::max(1.0, std::abs(pos))) {
    const long j = wrap(static_cast<long>(r));
    for (int i = 0; i < p_; ++i) w[i] = samples_(i, j);
    return;
  }
  if (!periodic_ && S < 4) {  // too few points for a cubic: linear
    const long j0 = std::clamp(static_cast<long>(std::floor(pos)), 0L, std::max(0L, S - 2));
    const long j1 = std::min(j0 + 1, S - 1);
    const double u = std::clamp(pos - static_cast<double>(j0), 0.0, 1.0);
    for (int i = 0; i < p_; ++i) w[i] = (1 - u) * samples_(i, j0) + u * samples_(i, j1);
    return;
  }
  // 4-point Lagrange on j0..j0+3 with pos between j0+1 and j0+2 (shifted inwards at the ends of
  // a non-periodic record).
  long j0 = static_cast<long>(std::floor(pos)) - 1;
  if (!periodic_) j0 = std::clamp(j0, 0L, S - 4);
  const double u = pos - static_cast<double>(j0 + 1);
  const double L0 = -u * (u - 1) * (u - 2) / 6.0;
  const double L1 = (u + 1) * (u - 1) * (u - 2) / 2.0;
  const double L2 = -(u + 1) * u * (u - 2) / 2.0;
  const double L3 = (u + 1) * u * (u - 1) / 6.0;
  const long a = wrap(j0), b = wrap(j0 + 1), c = wrap(j0 + 2), d = wrap(j0 + 3);
  for (int i = 0; i < p_; ++i)
    w[i] = L0 * samples_(i, a) + L1 * samples_(i, b) + L2 * samples_(i, c) + L3 * samples_(i, d);
}

}  // namespace tausynth::sim

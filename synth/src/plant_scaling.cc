#include "tausynth/synth/plant_scaling.h"

#include <cmath>

namespace tausynth::synth {
namespace {
double Pow2(double v) { return std::exp2(std::round(std::log2(v))); }
}  // namespace

PlantScaling PlantScaling::Identity(int n, int m) {
  return PlantScaling{Eigen::VectorXd::Ones(n), Eigen::VectorXd::Ones(m)};
}

PlantScaling PlantScaling::Balance(const Plant& plant, int iterations) {
  ThrowIfInvalid(plant);
  const int n = plant.n(), m = plant.m();
  PlantScaling s = Identity(n, m);
  for (int it = 0; it < iterations; ++it) {
    const Plant p = s.ToScaled(plant);
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      double r = 0.0, c = 0.0;
      for (int j = 0; j < n; ++j)
        if (j != i) {
          r += p.A(i, j) * p.A(i, j);
          c += p.A(j, i) * p.A(j, i);
        }
      if (p.B1.size()) r += p.B1.row(i).squaredNorm();
      r += p.B2.row(i).squaredNorm();
      if (p.C1.size()) c += p.C1.col(i).squaredNorm();
      if (r > 0.0 && c > 0.0) {
        // Row i scales with 1/T_i, column i with T_i: equal norms at T_i ← T_i sqrt(r/c).
        const double f = std::sqrt(std::sqrt(r / c));
        if (f > 1.5 || f < 1.0 / 1.5) {
          s.state[i] *= f;
          changed = true;
        }
      }
    }
    if (!changed) break;
  }
  // Input scales: column j of [B̃2; D̃12] to the size of a typical entry of Ã.
  const Plant p = s.ToScaled(plant);
  double a = p.A.cwiseAbs().sum() / std::max<double>(1, (p.A.array() != 0.0).count());
  if (!(a > 0.0)) a = 1.0;
  for (int j = 0; j < m; ++j) {
    double c = p.B2.col(j).squaredNorm();
    if (p.D12.size()) c += p.D12.col(j).squaredNorm();
    c = std::sqrt(c);
    if (c > 0.0) s.input[j] = a / c;
  }
  for (int i = 0; i < n; ++i) s.state[i] = Pow2(s.state[i]);
  for (int j = 0; j < m; ++j) s.input[j] = Pow2(s.input[j]);
  return s;
}

Plant PlantScaling::ToScaled(const Plant& pl) const {
  const Eigen::VectorXd Ti = state.cwiseInverse();
  Plant r;
  r.A = Ti.asDiagonal() * pl.A * state.asDiagonal();
  r.B1 = pl.B1.size() ? Eigen::MatrixXd(Ti.asDiagonal() * pl.B1) : pl.B1;
  r.B2 = Ti.asDiagonal() * pl.B2 * input.asDiagonal();
  r.C1 = pl.C1.size() ? Eigen::MatrixXd(pl.C1 * state.asDiagonal()) : pl.C1;
  r.D12 = pl.D12.size() ? Eigen::MatrixXd(pl.D12 * input.asDiagonal()) : pl.D12;
  return r;
}

Eigen::MatrixXd PlantScaling::GainToScaled(const Eigen::MatrixXd& K) const {
  return input.cwiseInverse().asDiagonal() * K * state.asDiagonal();
}
Eigen::MatrixXd PlantScaling::GainToOriginal(const Eigen::MatrixXd& Kt) const {
  return input.asDiagonal() * Kt * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::FormToScaled(const Eigen::MatrixXd& P) const {
  return state.asDiagonal() * P * state.asDiagonal();
}
Eigen::MatrixXd PlantScaling::FormToOriginal(const Eigen::MatrixXd& Pt) const {
  return state.cwiseInverse().asDiagonal() * Pt * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::InverseFormToScaled(const Eigen::MatrixXd& L) const {
  return state.cwiseInverse().asDiagonal() * L * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::InverseFormToOriginal(const Eigen::MatrixXd& Lt) const {
  return state.asDiagonal() * Lt * state.asDiagonal();
}
Eigen::MatrixXd PlantScaling::VToScaled(const Eigen::MatrixXd& V) const {
  return input.cwiseInverse().asDiagonal() * V * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::VToOriginal(const Eigen::MatrixXd& Vt) const {
  return input.asDiagonal() * Vt * state.asDiagonal();
}

}  // namespace tausynth::synth

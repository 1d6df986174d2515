#include "modelling/plant_scaling.h"
#include "tausynth/sim/spectra.h"

#include <cmath>

namespace tausynth::synth {
namespace {
double Pow2(double v) { return std::exp2(std::round(std::log2(v))); }
}  // namespace

PlantScaling PlantScaling::Identity(int n, int m) {
  PlantScaling s;
  s.state = Eigen::VectorXd::Ones(n);
  s.input = Eigen::VectorXd::Ones(m);
  return s;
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

bool PlantScaling::LyapunovCoordinates(const Eigen::MatrixXd& L, const Eigen::VectorXd& inputs, PlantScaling* out) {
  const Eigen::Index n = L.rows();
  if (n == 0 || L.cols() != n || !L.allFinite()) return false;
  const Eigen::MatrixXd Ls = 0.5 * (L + L.transpose());
  PlantScaling s;
  s.state = Eigen::VectorXd::Ones(n);
  s.input = inputs;
  Eigen::LLT<Eigen::MatrixXd> llt(Ls);
  if (llt.info() == Eigen::Success) s.transform = llt.matrixL();
  if (s.transform.size() && s.transform.diagonal().minCoeff() > 0.0) {
    s.transform_inverse = s.transform.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
  } else {
    // Not numerically definite (a point near the boundary, λ_min of −10⁻¹⁰ λ_max): its
    // eigenvectors scaled by |λ|^{1/2}, floored at 10⁻¹⁴ λ_max.
    const sim::SymmetricEigen es = sim::SymmetricEigendecomposition(Ls);
    if (!es.ok) return false;
    const double top = es.values.cwiseAbs().maxCoeff();
    if (!(top > 0.0)) return false;
    const Eigen::VectorXd r = es.values.cwiseAbs().cwiseMax(1e-14 * top).cwiseSqrt();
    s.transform = es.vectors * r.asDiagonal();
    s.transform_inverse = r.cwiseInverse().asDiagonal() * es.vectors.transpose();
  }
  if (!s.transform.allFinite() || !s.transform_inverse.allFinite()) return false;
  *out = std::move(s);
  return true;
}

Plant PlantScaling::ToScaled(const Plant& pl) const {
  if (!IsDiagonal()) {
    const Eigen::MatrixXd& T = transform;
    const Eigen::MatrixXd& Ti = transform_inverse;
    Plant r;
    r.A = Ti * pl.A * T;
    r.B1 = pl.B1.size() ? Eigen::MatrixXd(Ti * pl.B1) : pl.B1;
    r.B2 = Ti * pl.B2 * input.asDiagonal();
    r.C1 = pl.C1.size() ? Eigen::MatrixXd(pl.C1 * T) : pl.C1;
    r.D12 = pl.D12.size() ? Eigen::MatrixXd(pl.D12 * input.asDiagonal()) : pl.D12;
    r.C2 = pl.C2.size() ? Eigen::MatrixXd(pl.C2 * T) : pl.C2;
    return r;
  }
  const Eigen::VectorXd Ti = state.cwiseInverse();
  Plant r;
  r.A = Ti.asDiagonal() * pl.A * state.asDiagonal();
  r.B1 = pl.B1.size() ? Eigen::MatrixXd(Ti.asDiagonal() * pl.B1) : pl.B1;
  r.B2 = Ti.asDiagonal() * pl.B2 * input.asDiagonal();
  r.C1 = pl.C1.size() ? Eigen::MatrixXd(pl.C1 * state.asDiagonal()) : pl.C1;
  r.D12 = pl.D12.size() ? Eigen::MatrixXd(pl.D12 * input.asDiagonal()) : pl.D12;
  r.C2 = pl.C2.size() ? Eigen::MatrixXd(pl.C2 * state.asDiagonal()) : pl.C2;
  return r;
}

Eigen::MatrixXd PlantScaling::GainToScaled(const Eigen::MatrixXd& K) const {
  if (!IsDiagonal()) return input.cwiseInverse().asDiagonal() * K * transform;
  return input.cwiseInverse().asDiagonal() * K * state.asDiagonal();
}
Eigen::MatrixXd PlantScaling::GainToOriginal(const Eigen::MatrixXd& Kt) const {
  if (!IsDiagonal()) return input.asDiagonal() * Kt * transform_inverse;
  return input.asDiagonal() * Kt * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::FormToScaled(const Eigen::MatrixXd& P) const {
  if (!IsDiagonal()) return transform.transpose() * P * transform;
  return state.asDiagonal() * P * state.asDiagonal();
}
Eigen::MatrixXd PlantScaling::FormToOriginal(const Eigen::MatrixXd& Pt) const {
  if (!IsDiagonal()) return transform_inverse.transpose() * Pt * transform_inverse;
  return state.cwiseInverse().asDiagonal() * Pt * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::InverseFormToScaled(const Eigen::MatrixXd& L) const {
  if (!IsDiagonal()) return transform_inverse * L * transform_inverse.transpose();
  return state.cwiseInverse().asDiagonal() * L * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::InverseFormToOriginal(const Eigen::MatrixXd& Lt) const {
  if (!IsDiagonal()) return transform * Lt * transform.transpose();
  return state.asDiagonal() * Lt * state.asDiagonal();
}
Eigen::MatrixXd PlantScaling::VToScaled(const Eigen::MatrixXd& V) const {
  if (!IsDiagonal()) return input.cwiseInverse().asDiagonal() * V * transform_inverse.transpose();
  return input.cwiseInverse().asDiagonal() * V * state.cwiseInverse().asDiagonal();
}
Eigen::MatrixXd PlantScaling::VToOriginal(const Eigen::MatrixXd& Vt) const {
  if (!IsDiagonal()) return input.asDiagonal() * Vt * transform.transpose();
  return input.asDiagonal() * Vt * state.asDiagonal();
}

}  // namespace tausynth::synth

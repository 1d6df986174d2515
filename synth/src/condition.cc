#include "condition.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "tausynth/synth/certificate.h"

namespace tausynth::synth {

using Eigen::MatrixXd;

Condition::Condition(const Plant& sp, const ConditionSpec& spec)
    : plant_(sp), spec_(spec), lmi_(spec.cholesky_delta) {
  n_ = sp.n();
  m_ = sp.m();
  has_w_ = HasDisturbanceBlock(sp);
  has_z_ = HasOutputBlock(sp);
  homogeneous_ = !has_w_ && !has_z_;
  VariableSet& v = lmi_.variables();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (spec.min_gamma) g_ = v.AddScalar("gamma2", 0.0, kInf);
  if (spec.method == Method::kBrl) {
    L_ = spec.cholesky ? v.AddPositiveDefinite("L", n_) : v.AddSymmetric("L", n_);
    V_ = v.AddFull("V", m_, n_);
    BuildBrl();
  } else {
    P_ = spec.cholesky ? v.AddPositiveDefinite("P", n_) : v.AddSymmetric("P", n_);
    X_ = v.AddSymmetric("X", n_);
    Y_ = v.AddFull("Y", n_, n_);
    // Z and Q are free symmetric in every parameterisation; their definiteness is the
    // inequalities −Z ≺ 0, −Q ≺ 0 (sharing the margin). As Cholesky products Z = D Dᵀ they let
    // Ipopt stall at D → 0, a spurious stationary point of the parameterisation
    // (∂(D Dᵀ)/∂D = 0 at D = 0), which the max-margin iterates of (27) were seen to reach.
    Z_ = v.AddSymmetric("Z", n_);
    Q_ = v.AddSymmetric("Q", n_);
    if (spec.method == Method::kTheorem1) K_ = v.AddFull("K", m_, n_);
    BuildTheorem1();
    // (27) is bilinear only through P B2 K and Kᵀ B2ᵀ Z: affine in the rest with K fixed, or
    // with P and Z fixed.
    if (spec.method == Method::kTheorem1 && !spec.cholesky) lmi_.SetAlternationGroups({K_}, {P_, Z_});
  }
  if (spec.min_gamma) {
    if (homogeneous_) throw std::invalid_argument("min gamma: the plant has no H-infinity channel");
    lmi_.Minimize(Polynomial::Variable(g_.offset), spec.min_gamma_margin);
  } else {
    lmi_.MaximizeMargin();
  }
  lmi_.Finalize();
}

PolyMatrix Condition::Gamma2Block(int p) const {
  // −γ² I / γ_ref² (the disturbance row scaled by 1/γ_ref).
  if (spec_.min_gamma) {
    PolyMatrix G(p, p);
    for (int i = 0; i < p; ++i) G(i, i) = Polynomial::Variable(g_.offset, -1.0 / (spec_.gamma_ref * spec_.gamma_ref));
    return G;
  }
  return PolyMatrix::Identity(p, -spec_.gamma * spec_.gamma / (spec_.gamma_ref * spec_.gamma_ref));
}

void Condition::SetVariables(const Start& s, bool normalise, Eigen::VectorXd* x) const {
  const VariableSet& v = lmi_.variables();
  if (spec_.min_gamma)
    (*x)[g_.offset] = std::isfinite(s.gamma) ? s.gamma * s.gamma : spec_.gamma_ref * spec_.gamma_ref;
  if (spec_.method == Method::kBrl) {
    v.SetValue(L_, s.L.size() ? s.L : MatrixXd::Identity(n_, n_), x);
    v.SetValue(V_, s.V.size() ? s.V : MatrixXd::Zero(m_, n_), x);
    return;
  }
  // Homogeneous inequalities: scale the (linear) Lyapunov variables into the trace bound.
  double f = 1.0;
  if (normalise && homogeneous_) {
    const double tr = s.P.trace() + s.Z.trace() + s.Q.trace();
    if (tr > 0.0 && std::isfinite(tr)) f = 1.5 * n_ / tr;
  }
  v.SetValue(P_, f * s.P, x);
  v.SetValue(X_, f * s.X, x);
  v.SetValue(Y_, f * s.Y, x);
  v.SetValue(Z_, f * s.Z, x);
  v.SetValue(Q_, f * s.Q, x);
  if (spec_.method == Method::kTheorem1) v.SetValue(K_, s.K, x);
}

Eigen::VectorXd Condition::StartVector(const Start& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, true, &x);
  lmi_.CompleteStart(&x);
  return x;
}

double Condition::StartMargin(const Start& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, false, &x);
  return lmi_.BlockMargin(x);
}

double Condition::Gamma(const Eigen::VectorXd& x) const {
  return spec_.min_gamma ? std::sqrt(std::max(0.0, x[g_.offset])) : spec_.gamma;
}

MatrixXd Condition::Gain(const Eigen::VectorXd& x) const {
  const VariableSet& v = lmi_.variables();
  if (spec_.method == Method::kTheorem1) return v.Value(K_, x);
  if (spec_.method == Method::kFixedGain) return spec_.K_fixed;
  const MatrixXd L = v.Value(L_, x);
  return v.Value(V_, x) * L.llt().solve(MatrixXd::Identity(n_, n_));
}

Start Condition::AsStart(const Eigen::VectorXd& x) const {
  const VariableSet& v = lmi_.variables();
  Start s;
  s.gamma = Gamma(x);
  s.K = Gain(x);
  if (spec_.method == Method::kBrl) {
    s.L = v.Value(L_, x);
    s.V = v.Value(V_, x);
  } else {
    s.P = v.Value(P_, x);
    s.X = v.Value(X_, x);
    s.Y = v.Value(Y_, x);
    s.Z = v.Value(Z_, x);
    s.Q = v.Value(Q_, x);
  }
  return s;
}

}  // namespace tausynth::synth

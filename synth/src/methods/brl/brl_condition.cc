// The state-feedback bounded real lemma (the paper's Controller II, delay ignored), in (L, V)
// with K = V L⁻¹:
//   [A L + L Aᵀ + B2 V + Vᵀ B2ᵀ, B1, (C1 L + D12 V)ᵀ; *, −γ² I, 0; *, *, −I] ≺ 0,  L ≻ 0.

#include "methods/brl/brl_condition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tausynth/synth/certificate.h"

namespace tausynth::synth {

using Eigen::MatrixXd;

BrlCondition::BrlCondition(const Plant& sp, const ConditionSpec& spec) : plant_(sp), spec_(spec) {
  n_ = sp.n();
  m_ = sp.m();
  has_w_ = HasDisturbanceBlock(sp);
  has_z_ = HasOutputBlock(sp);
  homogeneous_ = !has_w_ && !has_z_;
  VariableSet& v = lmi_.variables();
  if (spec.min_gamma) g_ = v.AddScalar("gamma2", 0.0, std::numeric_limits<double>::infinity());
  L_ = v.AddSymmetric("L", n_);
  V_ = v.AddFull("V", m_, n_);
  Build();
  lmi_.DeclarePositiveDefinite(L_);
  // Measured: the slack-factor NLP of the BRL converges in ~30 Ipopt iterations with free slack
  // diagonals and ~10× more with them bounded (backend_options.h).
  lmi_.PreferFreeSlackDiagonals();
  if (spec.min_gamma) {
    if (homogeneous_) throw std::invalid_argument("min gamma: the plant has no H-infinity channel");
    lmi_.Minimize(Polynomial::Variable(g_.offset), spec.min_gamma_margin);
  } else {
    lmi_.MaximizeMargin();
  }
  lmi_.Finalize();
}

void BrlCondition::SetVariables(const Start& s, Eigen::VectorXd* x) const {
  const VariableSet& v = lmi_.variables();
  if (spec_.min_gamma)
    (*x)[g_.offset] = std::isfinite(s.gamma) ? s.gamma * s.gamma : spec_.gamma_ref * spec_.gamma_ref;
  v.SetValue(L_, s.Get("L").size() ? s.Get("L") : MatrixXd::Identity(n_, n_), x);
  v.SetValue(V_, s.Get("V").size() ? s.Get("V") : MatrixXd::Zero(m_, n_), x);
}

Eigen::VectorXd BrlCondition::StartVector(const Start& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, &x);
  lmi_.CompleteStart(&x);
  return x;
}

double BrlCondition::StartMargin(const Start& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, &x);
  return lmi_.BlockMargin(x);
}

double BrlCondition::Gamma(const Eigen::VectorXd& x) const {
  return spec_.min_gamma ? std::sqrt(std::max(0.0, x[g_.offset])) : spec_.gamma;
}

MatrixXd BrlCondition::Gain(const Eigen::VectorXd& x) const {
  const VariableSet& v = lmi_.variables();
  const MatrixXd L = v.Value(L_, x);
  return v.Value(V_, x) * L.llt().solve(MatrixXd::Identity(n_, n_));
}

Start BrlCondition::AsStart(const Eigen::VectorXd& x) const {
  const VariableSet& v = lmi_.variables();
  Start s;
  s.gamma = Gamma(x);
  s.m["K"] = Gain(x);
  s.m["L"] = v.Value(L_, x);
  s.m["V"] = v.Value(V_, x);
  return s;
}

void BrlCondition::Build() {
  const VariableSet& v = lmi_.variables();
  const Plant& pl = plant_;
  const int p = has_w_ ? pl.p() : 0, q = has_z_ ? pl.q() : 0;
  const PolyMatrix L = v.Expression(L_), V = v.Expression(V_);
  SymmetricBlockBuilder b({n_, p, q});
  const PolyMatrix AL = pl.A * L + pl.B2 * V;
  b.Add(0, 0, AL + AL.Transpose());
  if (p > 0) {
    // The disturbance row congruence-scaled by 1/γ_ref, so that block (2,2) reads −(γ/γ_ref)² I.
    b.Add(0, 1, PolyMatrix::Constant(pl.B1 / spec_.gamma_ref));
    b.Add(1, 1, ScaledGamma2Block(spec_, g_, p));
  }
  if (q > 0) {
    b.Add(0, 2, (pl.C1 * L + pl.D12 * V).Transpose());
    b.Add(2, 2, PolyMatrix::Identity(q, -1.0));
  }
  lmi_.AddInequality("BRL", b.Build());
  // −L ≺ 0 shares the margin: maximising t alone drives L towards singular (and K = V L⁻¹ to
  // infinity), since nothing else bounds the conditioning of L. With L ⪰ t I the margin
  // measures every inequality the certificate checks.
  lmi_.AddInequality("-L", -L);
  if (homogeneous_) {
    // trace L ≤ n keeps the homogeneous problem bounded.
    Polynomial tr;
    for (int i = 0; i < n_; ++i) tr += L(i, i);
    lmi_.AddScalarConstraint("trace", tr, -std::numeric_limits<double>::infinity(), n_);
  }
}

}  // namespace tausynth::synth

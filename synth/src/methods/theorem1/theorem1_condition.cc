// Theorem 1 of the paper in the variables of (27), (19): (P, X, Y, Z, Q, K), or with K fixed
// (the fixed-gain analysis). We solve (27), (19), not (7), (8) in (L, R, W, M, N, V). Both are
// exact, but (8) needs L R⁻¹ L, i.e. an extra Z with R Z = I (n² more bilinear equalities) and
// then L Z L, of degree 6 in the Cholesky factors. In (27) the only non-convex products are
// P B2 K and Kᵀ B2ᵀ Z (bilinear in ({K}, {P, Z}); degree 3 with P = C Cᵀ), there are fewer
// variables and constraints, and with K fixed the same problem is the fixed-gain LMI. The (7),
// (8) matrices are recovered afterwards (certificate.h, AddTheorem1LForm) and checked too.

#include "methods/theorem1/theorem1_condition.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tausynth/synth/certificate.h"

namespace tausynth::synth {

using Eigen::MatrixXd;

Theorem1Condition::Theorem1Condition(const Plant& sp, const ConditionSpec& spec)
    : plant_(sp), spec_(spec) {
  n_ = sp.n();
  m_ = sp.m();
  has_w_ = HasDisturbanceBlock(sp);
  has_z_ = HasOutputBlock(sp);
  homogeneous_ = !has_w_ && !has_z_;
  if (!(spec.tau > 0.0)) throw std::invalid_argument("Theorem 1 needs tau_bar > 0");
  if (gain_fixed() && (spec.K_fixed.rows() != m_ || spec.K_fixed.cols() != n_))
    throw std::invalid_argument("Theorem 1: the fixed gain must be m x n");
  VariableSet& v = lmi_.variables();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (spec.min_gamma) g_ = v.AddScalar("gamma2", 0.0, kInf);
  P_ = v.AddSymmetric("P", n_);
  X_ = v.AddSymmetric("X", n_);
  Y_ = v.AddFull("Y", n_, n_);
  // Z and Q stay free symmetric whatever the backend's formulation; their definiteness is the
  // inequalities −Z ≺ 0, −Q ≺ 0 (sharing the margin). As Cholesky products Z = D Dᵀ they let
  // Ipopt stall at D → 0, a spurious stationary point of the parameterisation
  // (∂(D Dᵀ)/∂D = 0 at D = 0), which the max-margin iterates of (27) were seen to reach. P is
  // declared positive definite: the Ipopt backend solves it as a Cholesky factor.
  Z_ = v.AddSymmetric("Z", n_);
  Q_ = v.AddSymmetric("Q", n_);
  if (!gain_fixed()) K_ = v.AddFull("K", m_, n_);
  Build();
  lmi_.DeclarePositiveDefinite(P_);
  // (27) is bilinear only through P B2 K and Kᵀ B2ᵀ Z: affine in the rest with K fixed, or
  // with P and Z fixed.
  if (!gain_fixed()) lmi_.SetAlternationGroups({K_}, {P_, Z_});
  if (spec.min_gamma) {
    if (homogeneous_) throw std::invalid_argument("min gamma: the plant has no H-infinity channel");
    lmi_.Minimize(Polynomial::Variable(g_.offset), spec.min_gamma_margin);
  } else {
    lmi_.MaximizeMargin();
  }
  lmi_.Finalize();
}

PolyMatrix Theorem1Condition::Gamma2Block(int p) const { return ScaledGamma2Block(spec_, g_, p); }

void Theorem1Condition::SetVariables(const Start& s, bool normalise, Eigen::VectorXd* x) const {
  const VariableSet& v = lmi_.variables();
  if (spec_.min_gamma)
    (*x)[g_.offset] = std::isfinite(s.gamma) ? s.gamma * s.gamma : spec_.gamma_ref * spec_.gamma_ref;
  // Homogeneous inequalities: scale the (linear) Lyapunov variables into the trace bound.
  double f = 1.0;
  if (normalise && homogeneous_) {
    const double tr = s.Get("P").trace() + s.Get("Z").trace() + s.Get("Q").trace();
    if (tr > 0.0 && std::isfinite(tr)) f = 1.5 * n_ / tr;
  }
  v.SetValue(P_, f * s.Get("P"), x);
  v.SetValue(X_, f * s.Get("X"), x);
  v.SetValue(Y_, f * s.Get("Y"), x);
  v.SetValue(Z_, f * s.Get("Z"), x);
  v.SetValue(Q_, f * s.Get("Q"), x);
  if (!gain_fixed()) v.SetValue(K_, s.Get("K"), x);
}

Eigen::VectorXd Theorem1Condition::StartVector(const Start& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, true, &x);
  lmi_.CompleteStart(&x);
  return x;
}

double Theorem1Condition::StartMargin(const Start& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, false, &x);
  return lmi_.BlockMargin(x);
}

double Theorem1Condition::Gamma(const Eigen::VectorXd& x) const {
  return spec_.min_gamma ? std::sqrt(std::max(0.0, x[g_.offset])) : spec_.gamma;
}

MatrixXd Theorem1Condition::Gain(const Eigen::VectorXd& x) const {
  return gain_fixed() ? spec_.K_fixed : lmi_.variables().Value(K_, x);
}

Start Theorem1Condition::AsStart(const Eigen::VectorXd& x) const {
  const VariableSet& v = lmi_.variables();
  Start s;
  s.gamma = Gamma(x);
  s.m["K"] = Gain(x);
  s.m["P"] = v.Value(P_, x);
  s.m["X"] = v.Value(X_, x);
  s.m["Y"] = v.Value(Y_, x);
  s.m["Z"] = v.Value(Z_, x);
  s.m["Q"] = v.Value(Q_, x);
  return s;
}

void Theorem1Condition::Build() {
  const VariableSet& v = lmi_.variables();
  const Plant& pl = plant_;
  const int p = has_w_ ? pl.p() : 0, q = has_z_ ? pl.q() : 0;
  const double tau = spec_.tau, st = std::sqrt(tau);
  const PolyMatrix P = v.Expression(P_), Z = v.Expression(Z_);
  const PolyMatrix X = v.Expression(X_), Y = v.Expression(Y_), Q = v.Expression(Q_);
  const PolyMatrix K = gain_fixed() ? PolyMatrix::Constant(spec_.K_fixed) : v.Expression(K_);
  const PolyMatrix B2K = pl.B2 * K;
  const Eigen::MatrixXd At = pl.A.transpose();
  // Eq. (27) congruence-scaled by diag(I, I, I/γ_ref, I/√τ̄, I): the (4,4) block τ̄ Z becomes Z
  // and the (3,3) block −γ² I becomes −(γ/γ_ref)² I, so that the blocks are of one size.
  SymmetricBlockBuilder b({n_, n_, p, n_, q});
  b.Add(0, 0, At * P + P * pl.A + tau * X + Y + Y.Transpose() + Q);  // (1,1)
  b.Add(0, 1, P * B2K - Y);                                          // (1,2)
  b.Add(0, 3, st * (At * Z));                                        // (1,4): τ̄ Aᵀ Z / √τ̄
  b.Add(1, 1, -Q);                                                   // (2,2)
  b.Add(1, 3, st * (B2K.Transpose() * Z));                           // (2,4)
  b.Add(3, 3, -Z);                                                   // (4,4): −τ̄ Z / τ̄
  if (p > 0) {
    b.Add(0, 2, (1.0 / spec_.gamma_ref) * (P * pl.B1));              // (1,3)
    b.Add(2, 2, Gamma2Block(p));                                     // (3,3)
    b.Add(2, 3, (st / spec_.gamma_ref) * (PolyMatrix::Constant(pl.B1.transpose()) * Z));  // (3,4)
  }
  if (q > 0) {
    b.Add(0, 4, PolyMatrix::Constant(pl.C1.transpose()));            // (1,5)
    b.Add(1, 4, (pl.D12 * K).Transpose());                           // (2,5)
    b.Add(4, 4, PolyMatrix::Identity(q, -1.0));                      // (5,5)
  }
  lmi_.AddInequality("(27)", b.Build());
  // −(19) ≺ 0: (19) is stated ≥ 0 in the paper; asking for it strictly loses nothing
  // (certificate.h, "Strictness").
  SymmetricBlockBuilder c({n_, n_});
  c.Add(0, 0, -X);
  c.Add(0, 1, -Y);
  c.Add(1, 1, -Z);
  lmi_.AddInequality("-(19)", c.Build());
  // The definiteness of P, Z, Q shares the margin too (see BrlCondition).
  lmi_.AddInequality("-P", -P);
  lmi_.AddInequality("-Z", -Z);
  lmi_.AddInequality("-Q", -Q);
  if (homogeneous_) {
    // Pure stability: the inequalities are homogeneous in (P, X, Y, Z, Q), normalised by
    // trace P + trace Z + trace Q ≤ 3n so that the margin stays finite and comparable.
    Polynomial tr;
    for (int i = 0; i < n_; ++i) {
      tr += P(i, i);
      tr += Z(i, i);
      tr += Q(i, i);
    }
    lmi_.AddScalarConstraint("trace", tr, -std::numeric_limits<double>::infinity(), 3.0 * n_);
  }
}

}  // namespace tausynth::synth

// The state-feedback bounded real lemma (the paper's Controller II, delay ignored), in (L, V)
// with K = V L⁻¹:
//   [A L + L Aᵀ + B2 V + Vᵀ B2ᵀ, B1, (C1 L + D12 V)ᵀ; *, −γ² I, 0; *, *, −I] ≺ 0,  L ≻ 0.

#include "condition.h"

#include <limits>

namespace tausynth::synth {

void Condition::BuildBrl() {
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
    b.Add(1, 1, Gamma2Block(p));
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

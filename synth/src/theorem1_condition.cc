// Theorem 1 of the paper in the variables of (27), (19): (P, X, Y, Z, Q, K), or with K fixed
// (the fixed-gain analysis). We solve (27), (19), not (7), (8) in (L, R, W, M, N, V). Both are
// exact, but (8) needs L R⁻¹ L, i.e. an extra Z with R Z = I (n² more bilinear equalities) and
// then L Z L, of degree 6 in the Cholesky factors. In (27) the only non-convex products are
// P B2 K and Kᵀ B2ᵀ Z (bilinear in ({K}, {P, Z}); degree 3 with P = C Cᵀ), there are fewer
// variables and constraints, and with K fixed the same problem is the fixed-gain LMI. The (7),
// (8) matrices are recovered afterwards (certificate.h, AddTheorem1LForm) and checked too.

#include "condition.h"

#include <cmath>
#include <limits>

namespace tausynth::synth {

void Condition::BuildTheorem1() {
  const VariableSet& v = lmi_.variables();
  const Plant& pl = plant_;
  const int p = has_w_ ? pl.p() : 0, q = has_z_ ? pl.q() : 0;
  const double tau = spec_.tau, st = std::sqrt(tau);
  const PolyMatrix P = v.Expression(P_), Z = v.Expression(Z_);
  const PolyMatrix X = v.Expression(X_), Y = v.Expression(Y_), Q = v.Expression(Q_);
  const PolyMatrix K = spec_.method == Method::kTheorem1 ? v.Expression(K_) : PolyMatrix::Constant(spec_.K_fixed);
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
  // The definiteness of P, Z, Q shares the margin too (see BuildBrl).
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

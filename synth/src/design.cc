#include "tausynth/synth/design.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <stdexcept>

#include "tausynth/synth/lmi_barrier.h"
#include "tausynth/synth/lmi_problem.h"
#include "tausynth/synth/plant_scaling.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }
MatrixXd Eye(int n) { return MatrixXd::Identity(n, n); }

// What the NLP solves for.
struct Spec {
  Method method = Method::kTheorem1;
  bool min_gamma = false;
  double gamma = kNaN;      // fixed γ (max-margin mode)
  double gamma_ref = 1.0;   // block scaling of the disturbance row: 1/γ_ref
  double tau = 0.0;
  MatrixXd K_fixed;         // scaled, kFixedGain only
  // Theorem 1 "K step" of the alternating method: P and Z fixed (scaled), so that (27), (19)
  // are affine in (K, X, Y, Q). Empty otherwise.
  MatrixXd P_fixed, Z_fixed;
};

// A start in balanced coordinates. Empty matrices are filled by defaults.
struct Start {
  std::string label;
  MatrixXd K, P, X, Y, Z, Q;  // Theorem 1 / fixed gain
  MatrixXd L, V;              // BRL
  double gamma = kNaN;        // min-γ mode
};

// The NLP of one condition in balanced coordinates, built once per call.
class ConditionProblem {
 public:
  ConditionProblem(const Plant& sp, const Spec& spec, const DesignOptions& o)
      : plant_(sp), spec_(spec), lmi_(o.cholesky_delta) {
    n_ = sp.n();
    m_ = sp.m();
    has_w_ = HasDisturbanceBlock(sp);
    has_z_ = HasOutputBlock(sp);
    homogeneous_ = !has_w_ && !has_z_;
    VariableSet& v = lmi_.variables();
    if (spec.min_gamma) g_ = v.AddScalar("gamma2", 0.0, kInf);
    if (spec.method == Method::kBrl) {
      // Measured: the BRL converges in ~30 iterations with free slack diagonals and needs ~10x
      // more with diag(S) ≥ 0; Theorem 1 is the other way round (free diagonals stall at t = 0).
      lmi_.set_slack_diagonal_lower(-kInf);
      // Affine in (L, V, γ²) with L free symmetric (−L ≺ 0 below): convex, solved by the barrier.
      L_ = o.convex_by_barrier ? v.AddSymmetric("L", n_) : v.AddPositiveDefinite("L", n_);
      V_ = v.AddFull("V", m_, n_);
      BuildBrl();
    } else {
      // With K fixed every block is affine when P is a free symmetric matrix (its definiteness
      // is the inequality −P ≺ 0): the convex problem is then solved by the barrier method
      // (lmi_barrier.h). With K free, P = C Cᵀ.
      pz_fixed_ = spec.method == Method::kTheorem1 && spec.P_fixed.size() > 0;
      if (!pz_fixed_)
        P_ = spec.method == Method::kFixedGain ? v.AddSymmetric("P", n_) : v.AddPositiveDefinite("P", n_);
      X_ = v.AddSymmetric("X", n_);
      Y_ = v.AddFull("Y", n_, n_);
      // Z and Q are free symmetric; their definiteness is the inequalities −Z ≺ 0, −Q ≺ 0
      // (sharing the margin). As Cholesky products Z = D Dᵀ they let Ipopt stall at D → 0,
      // a spurious stationary point of the parameterisation (∂(D Dᵀ)/∂D = 0 at D = 0), which
      // the max-margin iterates of (27) were seen to reach (Z → 0, t → 0).
      if (!pz_fixed_) Z_ = v.AddSymmetric("Z", n_);
      Q_ = v.AddSymmetric("Q", n_);
      if (spec.method == Method::kTheorem1) K_ = v.AddFull("K", m_, n_);
      BuildTheorem1();
    }
    if (spec.min_gamma) {
      if (homogeneous_) throw std::invalid_argument("min gamma: the plant has no H-infinity channel");
      lmi_.Minimize(Polynomial::Variable(g_.offset), o.min_gamma_margin);
    } else {
      lmi_.MaximizeMargin();
    }
    lmi_.Transcribe();
  }

  const LmiProblem& lmi() const { return lmi_; }
  const Plant& plant() const { return plant_; }

  Eigen::VectorXd StartVector(const Start& s) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
    const VariableSet& v = lmi_.variables();
    if (spec_.min_gamma) x[g_.offset] = std::isfinite(s.gamma) ? s.gamma * s.gamma : spec_.gamma_ref * spec_.gamma_ref;
    if (spec_.method == Method::kBrl) {
      v.SetValue(L_, s.L.size() ? s.L : Eye(n_), &x);
      v.SetValue(V_, s.V.size() ? s.V : MatrixXd::Zero(m_, n_), &x);
    } else {
      // Homogeneous inequalities: scale the (linear) Lyapunov variables into the trace bound.
      double f = 1.0;
      if (homogeneous_) {
        const double tr = s.P.trace() + s.Z.trace() + s.Q.trace();
        if (tr > 0.0 && std::isfinite(tr)) f = 1.5 * n_ / tr;
      }
      if (pz_fixed_) f = 1.0;
      if (!pz_fixed_) v.SetValue(P_, f * s.P, &x);
      v.SetValue(X_, f * s.X, &x);
      v.SetValue(Y_, f * s.Y, &x);
      if (!pz_fixed_) v.SetValue(Z_, f * s.Z, &x);
      v.SetValue(Q_, f * s.Q, &x);
      if (spec_.method == Method::kTheorem1) v.SetValue(K_, s.K, &x);
    }
    lmi_.CompleteStart(&x);
    return x;
  }

  // min_k −λ_max(G_k) at the start: its margin before any solve.
  double StartMargin(const Start& s) const {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
    const VariableSet& v = lmi_.variables();
    if (spec_.min_gamma) x[g_.offset] = std::isfinite(s.gamma) ? s.gamma * s.gamma : spec_.gamma_ref * spec_.gamma_ref;
    if (spec_.method == Method::kBrl) {
      v.SetValue(L_, s.L, &x);
      v.SetValue(V_, s.V, &x);
    } else {
      if (!pz_fixed_) v.SetValue(P_, s.P, &x);
      v.SetValue(X_, s.X, &x);
      v.SetValue(Y_, s.Y, &x);
      if (!pz_fixed_) v.SetValue(Z_, s.Z, &x);
      v.SetValue(Q_, s.Q, &x);
      if (spec_.method == Method::kTheorem1) v.SetValue(K_, s.K, &x);
    }
    double t = kInf;
    for (int k = 0; k < lmi_.num_inequalities(); ++k) {
      Eigen::SelfAdjointEigenSolver<MatrixXd> es(lmi_.InequalityValue(k, x), Eigen::EigenvaluesOnly);
      t = std::min(t, -es.eigenvalues().maxCoeff());
    }
    return t;
  }

  // Matrices at x, in balanced coordinates.
  MatrixXd Get(const MatrixVariable& var, const Eigen::VectorXd& x) const {
    return lmi_.variables().Value(var, x);
  }
  double Gamma(const Eigen::VectorXd& x) const {
    return spec_.min_gamma ? std::sqrt(std::max(0.0, x[g_.offset])) : spec_.gamma;
  }
  MatrixXd Gain(const Eigen::VectorXd& x) const {
    if (spec_.method == Method::kTheorem1) return Get(K_, x);
    if (spec_.method == Method::kFixedGain) return spec_.K_fixed;
    const MatrixXd L = Get(L_, x);
    return Get(V_, x) * L.llt().solve(Eye(n_));
  }
  Start AsStart(const Eigen::VectorXd& x) const {
    Start s;
    s.gamma = Gamma(x);
    s.K = Gain(x);
    if (spec_.method == Method::kBrl) {
      s.L = Get(L_, x);
      s.V = Get(V_, x);
    } else {
      s.P = pz_fixed_ ? spec_.P_fixed : Get(P_, x);
      s.X = Get(X_, x);
      s.Y = Get(Y_, x);
      s.Z = pz_fixed_ ? spec_.Z_fixed : Get(Z_, x);
      s.Q = Get(Q_, x);
    }
    return s;
  }
  bool homogeneous() const { return homogeneous_; }

 private:
  PolyMatrix Gamma2Block(int p) const {
    // −γ² I / γ_ref² (the disturbance row scaled by 1/γ_ref).
    if (spec_.min_gamma) {
      PolyMatrix G(p, p);
      for (int i = 0; i < p; ++i) G(i, i) = Polynomial::Variable(g_.offset, -1.0 / (spec_.gamma_ref * spec_.gamma_ref));
      return G;
    }
    return PolyMatrix::Identity(p, -spec_.gamma * spec_.gamma / (spec_.gamma_ref * spec_.gamma_ref));
  }

  void BuildBrl() {
    const VariableSet& v = lmi_.variables();
    const Plant& pl = plant_;
    const int p = has_w_ ? pl.p() : 0, q = has_z_ ? pl.q() : 0;
    const PolyMatrix L = v.Expression(L_), V = v.Expression(V_);
    SymmetricBlockBuilder b({n_, p, q});
    const PolyMatrix AL = pl.A * L + pl.B2 * V;
    b.Add(0, 0, AL + AL.Transpose());
    if (p > 0) {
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
      // trace L = ‖C_L‖_F² ≤ n keeps the homogeneous problem bounded.
      Polynomial tr;
      for (int i = 0; i < n_; ++i) tr += L(i, i);
      lmi_.AddScalarConstraint("trace", tr, -kInf, n_);
    }
  }

  void BuildTheorem1() {
    const VariableSet& v = lmi_.variables();
    const Plant& pl = plant_;
    const int p = has_w_ ? pl.p() : 0, q = has_z_ ? pl.q() : 0;
    const double tau = spec_.tau, st = std::sqrt(tau);
    const PolyMatrix P = pz_fixed_ ? PolyMatrix::Constant(spec_.P_fixed) : v.Expression(P_);
    const PolyMatrix Z = pz_fixed_ ? PolyMatrix::Constant(spec_.Z_fixed) : v.Expression(Z_);
    const PolyMatrix X = v.Expression(X_), Y = v.Expression(Y_), Q = v.Expression(Q_);
    const PolyMatrix K = spec_.method == Method::kTheorem1 ? v.Expression(K_)
                                                           : PolyMatrix::Constant(spec_.K_fixed);
    const PolyMatrix B2K = pl.B2 * K;
    const MatrixXd At = pl.A.transpose();
    // Eq. (27) congruence-scaled by diag(I, I, I/γ_ref, I/√τ̄, I).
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
    // −(19) ≺ 0.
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
      Polynomial tr;
      for (int i = 0; i < n_; ++i) {
        tr += P(i, i);
        tr += Z(i, i);
        tr += Q(i, i);
      }
      lmi_.AddScalarConstraint("trace", tr, -kInf, 3.0 * n_);
    }
  }

  Plant plant_;
  Spec spec_;
  LmiProblem lmi_;
  int n_ = 0, m_ = 0;
  bool has_w_ = false, has_z_ = false, homogeneous_ = false, pz_fixed_ = false;
  MatrixVariable P_, X_, Y_, Z_, Q_, K_, L_, V_, g_;
};


// A Theorem 1 start from a gain (balanced coordinates) and a Lyapunov shape P (normalised to
// max |entry| 1), with P, Y, Q scaled by c and Z = c r P.
Start Theorem1StartFromShape(const Plant& sp, const MatrixXd& K, const MatrixXd& P1, double tau,
                             double c, double r, const std::string& label) {
  const int n = sp.n();
  Start s;
  s.label = label;
  s.K = K;
  const MatrixXd B2K = sp.B2 * K;
  s.P = c * P1;
  // Y = P B2 K zeroes block (1,2) and leaves (A + B2K)ᵀ P + P (A + B2K) in (1,1).
  s.Y = s.P * B2K;
  s.Z = (c * r) * P1;
  const double unit = c * P1.trace() / n;
  // (19) needs X ⪰ Y Z⁻¹ Yᵀ.
  s.X = Sym(s.Y * s.Z.llt().solve(s.Y.transpose())) + 1e-3 * unit * Eye(n);
  // (2,2) needs Q above the Schur terms of the ẋ and z blocks.
  s.Q = 1.5 * Sym(tau * B2K.transpose() * s.Z * B2K) + 1e-2 * unit * Eye(n);
  if (HasOutputBlock(sp)) s.Q += 1.5 * Sym((sp.D12 * K).transpose() * (sp.D12 * K));
  return s;
}

// The Lyapunov shape for a gain: the solution of (A+B2K)ᵀ P + P (A+B2K) = −I if A + B2K is
// Hurwitz, else I; or the given P.
MatrixXd LyapunovShape(const Plant& sp, const MatrixXd& K, const MatrixXd& P_in) {
  const int n = sp.n();
  MatrixXd P = P_in;
  if (P.size() == 0) {
    const MatrixXd Acl = sp.A + sp.B2 * K;
    Eigen::EigenSolver<MatrixXd> es(Acl, false);
    // The closed-loop observability Gramian plus I: it makes the output block's Schur term
    // (C1 + D12 K)ᵀ(C1 + D12 K) cancel, so that the start's (1,1) block is about −I.
    // In (27) the output enters as C1ᵀC1 in (1,1) and (D12 K)ᵀ(D12 K) in (2,2), which Q
    // (+Q in (1,1), −Q in (2,2)) carries over: hence W = I + C1ᵀC1 + 2 (D12 K)ᵀ(D12 K).
    MatrixXd W = Eye(n);
    if (HasOutputBlock(sp)) {
      const MatrixXd DK = sp.D12 * K;
      W += sp.C1.transpose() * sp.C1 + 2.0 * DK.transpose() * DK;
    }
    if (es.eigenvalues().real().maxCoeff() < 0.0) P = SolveLyapunov(Acl, W);
    if (P.size() == 0 || !P.allFinite() || Eigen::LLT<MatrixXd>(P).info() != Eigen::Success) P = Eye(n);
  }
  return Sym(P);
}

// Picks the scales (c, r) of a Theorem 1 start that give the best starting margin: the LMIs
// are not homogeneous (C1ᵀ, −I, −γ²), so the size of the Lyapunov variables matters and a
// start of the wrong size begins with a hugely negative margin.
template <class MarginFn>
Start Theorem1Start(const Plant& sp, const MatrixXd& K, const MatrixXd& P_in, double tau,
                    const std::string& label, MarginFn&& margin) {
  const MatrixXd P1 = LyapunovShape(sp, K, P_in);
  double best = -kInf, bc = 1.0, br = 1.0;
  for (int ic = -6; ic <= 6; ++ic)
    for (int ir = -3; ir <= 3; ++ir) {
      const double c = std::pow(10.0, 0.5 * ic), r = std::pow(10.0, 1.0 * ir);
      const double t = margin(Theorem1StartFromShape(sp, K, P1, tau, c, r, label));
      if (t > best) {
        best = t;
        bc = c;
        br = r;
      }
    }
  return Theorem1StartFromShape(sp, K, P1, tau, bc, br, label);
}

// Converts a previous result (original coordinates) into a start for the given method.
template <class MarginFn>
bool StartFromResult(const DesignResult& r, const PlantScaling& sc, const Plant& sp, Method method,
                     double tau, MarginFn&& margin, Start* s) {
  const int n = sp.n(), m = sp.m();
  if (r.K.rows() != m || r.K.cols() != n) return false;
  s->label = "warm";
  s->gamma = r.gamma;
  const MatrixXd Kt = sc.GainToScaled(r.K);
  const auto& c = r.certificate;
  auto has = [&](const char* k) { return c.count(k) && c.at(k).rows() == n; };
  if (method == Method::kBrl) {
    if (has("L") && c.count("V")) {
      s->L = sc.InverseFormToScaled(c.at("L"));
      s->V = sc.VToScaled(c.at("V"));
    } else if (has("P")) {
      s->L = sc.InverseFormToScaled(c.at("P").inverse());
      s->V = Kt * s->L;
    } else {
      return false;
    }
    return true;
  }
  if (has("P") && has("X") && has("Y") && has("Z") && has("Q")) {
    s->K = Kt;
    s->P = sc.FormToScaled(c.at("P"));
    s->X = sc.FormToScaled(c.at("X"));
    s->Y = sc.FormToScaled(c.at("Y"));
    s->Z = sc.FormToScaled(c.at("Z"));
    s->Q = sc.FormToScaled(c.at("Q"));
    return true;
  }
  MatrixXd P;
  if (has("L")) P = sc.FormToScaled(c.at("L").inverse());
  const double g = s->gamma;
  *s = Theorem1Start(sp, Kt, P, tau, "warm", margin);
  s->gamma = g;
  return true;
}

struct Attempt {
  DesignResult result;
  Eigen::VectorXd x;
  Start as_start;
  bool valid = false;
};

// The result of the alternating convex method.
struct ConvexPoint {
  Start s;
  double t = -kInf;  // margin at s
  bool ok = false;   // s is a (strictly feasible in min mode) point of the barrier
  int steps = 0;     // Newton steps
  int solves = 0;    // barrier solves
  std::string message;
};

// Theorem 1 by alternating convex problems, each solved to its global optimum by the barrier
// method: with K fixed, (27), (19) are affine in (P, X, Y, Z, Q); with P and Z fixed, in
// (K, X, Y, Q). Each step starts from the previous point, so the objective (the margin t, or γ²
// in min mode) improves monotonically; every iterate is exactly feasible, so the result is a
// consistent start for the NLP. This replaces the slack-factor NLP's spurious stationary points
// by a method whose only weakness is slow progress near a BMI's (local) optimum.
ConvexPoint Alternate(const Plant& sp, const Spec& spec, const Start& s0, const DesignOptions& o) {
  ConvexPoint best;
  Start cur = s0;
  const bool minm = spec.min_gamma;
  auto objective = [&](const ConvexPoint& p) { return minm ? p.s.gamma : -p.t; };
  // The intermediate steps need not be solved to the final accuracy: each is a start of the next.
  LmiBarrierOptions ob = o.barrier;
  ob.gap_tolerance = std::max(ob.gap_tolerance, o.alternating_gap_tolerance);
  double first = 0.0;  // |objective| after the first round
  const double tol = minm ? o.alternating_gamma_tolerance : o.alternating_tolerance;
  for (int round = 0; round < o.alternating_rounds; ++round) {
    const double before = best.ok ? objective(best) : kInf;
    for (int step = 0; step < 2; ++step) {
      Spec sub = spec;
      if (step == 0) {
        sub.method = Method::kFixedGain;
        sub.K_fixed = cur.K;
      } else {
        sub.P_fixed = cur.P;
        sub.Z_fixed = cur.Z;
      }
      const ConditionProblem cp(sp, sub, o);
      const Eigen::VectorXd x0 = cp.StartVector(cur);
      Eigen::VectorXd x;
      // After the first step the start is the previous optimum: resume the central path near
      // it (a small backoff of the margin, the barrier weight fitted to the point).
      LmiBarrierOptions os = ob;
      if (round > 0 || step > 0) {
        os.start_backoff = o.alternating_backoff;
        os.fit_initial_weight = true;
      }
      // Each step must be solved well inside the improvement the stopping test looks for.
      if (best.ok)
        os.gap_tolerance = std::max(o.barrier.gap_tolerance,
                                    std::min(ob.gap_tolerance, 0.1 * tol * std::abs(objective(best))));
      const LmiBarrierSummary bs = SolveLmiBarrier(cp.lmi(), x0, os, &x);
      best.steps += bs.newton_steps;
      best.solves += 1;
      if (bs.termination == NlpTermination::kLocallyInfeasible ||
          bs.termination == NlpTermination::kNumericalFailure || !x.allFinite()) {
        best.message = bs.message;
        return best;
      }
      ConvexPoint p;
      p.s = cp.AsStart(x);
      if (step == 0) p.s.K = cur.K;
      p.t = cp.lmi().Margin(x);
      p.ok = true;
      if (!best.ok || objective(p) <= objective(best)) {
        const int steps = best.steps, solves = best.solves;
        best = p;
        best.steps = steps;
        best.solves = solves;
      }
      cur = best.s;
    }
    const double after = objective(best);
    // Relative to the objective itself: near the edge of feasibility the margin is orders of
    // magnitude below 1 and still improving by a large fraction each round. The floor (relative
    // to the first round's objective) ends the rounds when t passes through 0.
    if (round == 0) first = std::abs(after);
    if (!(before - after > tol * (std::abs(after) + 1e-3 * first))) break;
  }
  best.s.label = s0.label;
  return best;
}

// Solves one start and certifies the result in the original coordinates.
Attempt SolveStart(const ConditionProblem& cp, const Spec& spec, const Start& start,
                   const Plant& plant, const PlantScaling& sc, const DesignOptions& o,
                   bool warm) {
  Attempt a;
  const Eigen::VectorXd x0 = cp.StartVector(start);
  NlpSummary ns;
  int newton_steps = 0;
  bool nlp_path = false;
  if (spec.method == Method::kFixedGain || (spec.method == Method::kBrl && o.convex_by_barrier)) {
    // Convex: the barrier method finds the global optimum (no spurious stationary points).
    LmiBarrierSummary bs = SolveLmiBarrier(cp.lmi(), x0, o.barrier, &a.x);
    newton_steps = bs.newton_steps;
    // The certificate tests the Jacobi-scaled eigenvalues λ_max(D G D), D = diag|G_ii|^{−1/2}.
    // When the blocks differ in size by orders of magnitude a positive margin t can still be
    // below that test's resolution: re-solve for the margin weighted by |diag G_k| at this point.
    // Re-weighted up to a few times (the weights move with the point); kept while it helps.
    auto jacobi = [&](const Eigen::VectorXd& x, std::vector<Eigen::VectorXd>* w) {
      double worst = -kInf;
      w->clear();
      for (int k = 0; k < cp.lmi().num_inequalities(); ++k) {
        const MatrixXd G = cp.lmi().InequalityValue(k, x);
        Eigen::VectorXd d = G.diagonal().cwiseAbs();
        d = d.cwiseMax(1e-300 + 1e-12 * d.maxCoeff());
        const Eigen::VectorXd is = d.cwiseSqrt().cwiseInverse();
        Eigen::SelfAdjointEigenSolver<MatrixXd> es(is.asDiagonal() * G * is.asDiagonal(), Eigen::EigenvaluesOnly);
        worst = std::max(worst, es.eigenvalues().maxCoeff());
        w->push_back(d);
      }
      return worst;
    };
    if (!spec.min_gamma && bs.IsUsable() && cp.lmi().Margin(a.x) > 0.0) {
      std::vector<Eigen::VectorXd> w;
      double worst = jacobi(a.x, &w);
      for (int round = 0; round < 4 && worst > -1e3 * o.certificate.eps_scaled; ++round) {
        Eigen::VectorXd x2;
        const LmiBarrierSummary b2 = SolveLmiBarrier(cp.lmi(), a.x, o.barrier, &x2, &w);
        newton_steps += b2.newton_steps;
        if (!(b2.IsUsable() && x2.allFinite() && cp.lmi().Margin(x2) > 0.0)) break;
        std::vector<Eigen::VectorXd> w2;
        const double worst2 = jacobi(x2, &w2);
        if (!(worst2 < worst)) break;
        a.x = x2;
        w = std::move(w2);
        worst = worst2;
        if (round == 0) bs.message += "; Jacobi-weighted margin";
      }
    }
    ns.termination = bs.termination;
    ns.message = "barrier: " + bs.message;
  } else if (spec.method == Method::kTheorem1 && o.alternating_rounds > 0 && start.K.size()) {
    const ConvexPoint cvx = Alternate(cp.plant(), spec, start, o);
    newton_steps = cvx.steps;
    if (cvx.ok) {
      a.x = cp.StartVector(cvx.s);
      cp.lmi().SetMarginAndSlacks(cvx.t, &a.x);
      ns.termination = NlpTermination::kConverged;
      ns.message = "alternating barrier (" + std::to_string(cvx.solves) + " convex solves)";
    } else {
      ns.termination = NlpTermination::kLocallyInfeasible;
      ns.message = "alternating barrier: " + cvx.message;
      a.x = x0;
    }
  } else {
    nlp_path = true;
    IpoptOptions io = o.ipopt;
    io.warm_start = io.warm_start || warm;
    ns = SolveWithIpopt(cp.lmi().nlp(), x0, io, &a.x);
  }
  DesignResult& r = a.result;
  r.summary.barrier_newton_steps = newton_steps;
  r.method = spec.method;
  r.tau_bar_s = spec.method == Method::kBrl ? 0.0 : spec.tau;
  r.summary.termination = ns.termination;
  r.summary.message = ns.message;
  r.summary.ipopt_iterations = ns.iterations;
  r.summary.total_ipopt_iterations = ns.iterations;
  r.summary.solves = 1;
  r.summary.ipopt_status = ToString(ns.details.solver_return);
  r.summary.details = ns.details;
  r.summary.start = start.label;
  if (!a.x.allFinite()) return a;
  a.valid = true;
  a.as_start = cp.AsStart(a.x);
  a.as_start.label = start.label;
  r.gamma = cp.Gamma(a.x);
  r.K = sc.GainToOriginal(cp.Gain(a.x));
  r.margin.raw = cp.lmi().Margin(a.x);
  // Ipopt's t is a margin only where the equalities G_k + tI + S_k S_kᵀ = 0 hold; a point that
  // violates them (iteration limit, restoration failure) gets the margin its blocks have.
  if (nlp_path) r.margin.raw = std::min(r.margin.raw, cp.lmi().BlockMargin(a.x));
  const double scale = cp.lmi().BlockScale(a.x);
  r.margin.relative = scale > 0.0 ? r.margin.raw / scale : r.margin.raw;
  CertificateReport rep;
  if (spec.method == Method::kBrl) {
    r.certificate["L"] = Sym(sc.InverseFormToOriginal(a.as_start.L));
    r.certificate["V"] = sc.VToOriginal(a.as_start.V);
    r.certificate["P"] = Sym(r.certificate["L"].inverse());
    rep = CheckBrl(plant, r.K, r.gamma, r.certificate, o.certificate);
  } else {
    r.certificate["P"] = Sym(sc.FormToOriginal(a.as_start.P));
    r.certificate["X"] = Sym(sc.FormToOriginal(a.as_start.X));
    r.certificate["Y"] = sc.FormToOriginal(a.as_start.Y);
    r.certificate["Z"] = Sym(sc.FormToOriginal(a.as_start.Z));
    r.certificate["Q"] = Sym(sc.FormToOriginal(a.as_start.Q));
    AddTheorem1LForm(r.K, &r.certificate);
    rep = CheckTheorem1(plant, r.K, r.gamma, spec.tau, r.certificate, o.certificate);
  }
  r.checks = rep.checks;
  r.gain_consistency = rep.gain_consistency;
  r.certified = rep.certified;
  r.certificate_message = rep.message;
  if (!r.certified && std::isfinite(r.margin.raw) && r.margin.raw <= 0.0)
    r.certificate_message = "margin " + std::to_string(r.margin.raw) + " <= 0 (infeasible at this point); " + rep.message;
  return a;
}

// Better: certified beats not; then smaller γ (min-γ mode) or larger relative margin.
bool Better(const Attempt& a, const Attempt& b, bool min_gamma) {
  if (!b.valid) return a.valid;
  if (!a.valid) return false;
  if (a.result.certified != b.result.certified) return a.result.certified;
  if (min_gamma && a.result.certified) return a.result.gamma < b.result.gamma;
  const double ma = std::isfinite(a.result.margin.relative) ? a.result.margin.relative : -kInf;
  const double mb = std::isfinite(b.result.margin.relative) ? b.result.margin.relative : -kInf;
  return ma > mb;
}

void CheckCommon(const Plant& plant, const DesignOptions& o) {
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
}

MatrixXd RandomSpd(int n, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = N(*rng);
  return Sym(G * G.transpose()) / n + 0.5 * Eye(n);
}

// The core loop over starts. Returns the best attempt; accumulates counts in *total.
Attempt RunStarts(const ConditionProblem& cp, const Spec& spec, const std::vector<Start>& starts,
                  const Plant& plant, const PlantScaling& sc, const DesignOptions& o,
                  DesignSummary* total) {
  Attempt best;
  for (const auto& s : starts) {
    Attempt a = SolveStart(cp, spec, s, plant, sc, o, s.label == "warm");
    total->solves += 1;
    total->total_ipopt_iterations += a.result.summary.ipopt_iterations;
    total->barrier_newton_steps += a.result.summary.barrier_newton_steps;
    if (Better(a, best, spec.min_gamma) || !best.valid) {
      if (!best.valid || Better(a, best, spec.min_gamma)) best = std::move(a);
    }
    if (best.valid && best.result.certified && o.stop_at_first_certified) break;
  }
  return best;
}

DesignResult Finalize(Attempt best, const DesignSummary& total, Clock::time_point t0,
                      const Spec& spec) {
  DesignResult r = std::move(best.result);
  if (!best.valid) {
    r.method = spec.method;
    r.tau_bar_s = spec.tau;
    r.gamma = spec.gamma;
    r.certified = false;
    if (r.summary.message.empty()) r.summary.message = "no start produced a point";
  }
  r.summary.solves = total.solves;
  r.summary.total_ipopt_iterations = total.total_ipopt_iterations;
  r.summary.barrier_newton_steps = total.barrier_newton_steps;
  r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  if (!r.certified) {
    r.summary.message += r.certificate_message.empty() ? "" : "; not certified: " + r.certificate_message;
  }
  return r;
}

// Theorem 1 / fixed-gain starts in balanced coordinates.
std::vector<Start> Theorem1Starts(const ConditionProblem& cp, const Plant& plant, const Plant& sp,
                                  const PlantScaling& sc, const Spec& spec,
                                  const DesignOptions& o, const DesignResult* warm,
                                  DesignSummary* total, bool late) {
  // Two batches, so that the BRL seed is only designed when the cheap starts fail: the early
  // one (warm start, seed gains; every start of the fixed-gain analysis) and the late one (BRL
  // seed, random starts).
  std::vector<Start> starts;
  auto margin = [&](const Start& s) { return cp.StartMargin(s); };
  const int n = sp.n(), m = sp.m();
  Start w;
  if (!late && warm && StartFromResult(*warm, sc, sp, spec.method, spec.tau, margin, &w)) starts.push_back(w);
  if (spec.method == Method::kFixedGain) {
    if (late) return starts;
    starts.push_back(Theorem1Start(sp, spec.K_fixed, MatrixXd(), spec.tau, "lyapunov", margin));
    std::mt19937_64 rng(o.random_seed);
    for (int k = 0; k < o.random_starts; ++k)
      starts.push_back(Theorem1Start(sp, spec.K_fixed, RandomSpd(n, &rng), spec.tau,
                                     "random " + std::to_string(k), margin));
    return starts;
  }
  for (size_t k = 0; k < (late ? 0 : o.seed_gains.size()); ++k) {
    const MatrixXd& K = o.seed_gains[k];
    if (K.rows() != m || K.cols() != n)
      throw std::invalid_argument("options.seed_gains[" + std::to_string(k) + "] must be m x n");
    starts.push_back(Theorem1Start(sp, sc.GainToScaled(K), MatrixXd(), spec.tau,
                                   "seed " + std::to_string(k), margin));
  }
  if (!late) return starts;
  MatrixXd Kbrl;
  if (o.brl_seed) {
    DesignOptions ob = o;
    ob.brl_seed = false;
    ob.random_starts = 0;
    ob.seed_gains.clear();
    const double gamma = std::isfinite(spec.gamma) ? spec.gamma : spec.gamma_ref;
    const DesignResult brl = Design(plant, Method::kBrl, gamma, 0.0, ob, nullptr);
    total->solves += brl.summary.solves;
    total->total_ipopt_iterations += brl.summary.total_ipopt_iterations;
    if (brl.K.size() && brl.K.allFinite() && brl.certificate.count("L")) {
      Kbrl = sc.GainToScaled(brl.K);
      // The Lyapunov shape of the BRL gain, not L⁻¹: the max-margin L can be ill-conditioned.
      starts.push_back(Theorem1Start(sp, Kbrl, MatrixXd(), spec.tau, "brl", margin));
    }
  }
  std::mt19937_64 rng(o.random_seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < o.random_starts; ++k) {
    MatrixXd K(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) K(i, j) = Kbrl.size() ? Kbrl(i, j) * (1.0 + 0.3 * N(rng)) : N(rng);
    starts.push_back(Theorem1Start(sp, K, RandomSpd(n, &rng), spec.tau, "random " + std::to_string(k), margin));
  }
  return starts;
}

std::vector<Start> BrlStarts(const ConditionProblem& cp, const Plant& sp, const PlantScaling& sc,
                             const DesignOptions& o, const DesignResult* warm) {
  std::vector<Start> starts;
  auto margin = [&](const Start& s) { return cp.StartMargin(s); };
  Start w;
  if (warm && StartFromResult(*warm, sc, sp, Method::kBrl, 0.0, margin, &w)) starts.push_back(w);
  const int n = sp.n(), m = sp.m();
  // L = c L1, V = c V1 with the c of the best starting margin.
  auto scaled = [&](const MatrixXd& L1, const MatrixXd& V1, const std::string& label) {
    double best = -kInf, bc = 1.0;
    Start s;
    s.label = label;
    for (int ic = -6; ic <= 8; ++ic) {
      const double c = std::pow(10.0, 0.5 * ic);
      s.L = c * L1;
      s.V = c * V1;
      const double t = margin(s);
      if (t > best) {
        best = t;
        bc = c;
      }
    }
    s.L = bc * L1;
    s.V = bc * V1;
    return s;
  };
  starts.push_back(scaled(Eye(n), MatrixXd::Zero(m, n), "identity"));
  std::mt19937_64 rng(o.random_seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < o.random_starts; ++k) {
    MatrixXd V(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) V(i, j) = N(rng);
    starts.push_back(scaled(RandomSpd(n, &rng), V, "random " + std::to_string(k)));
  }
  return starts;
}

DesignResult Solve(const Plant& plant, Spec spec, const DesignOptions& o, const DesignResult* warm,
                   Clock::time_point t0, DesignSummary* total) {
  const PlantScaling sc = o.balance ? PlantScaling::Balance(plant) : PlantScaling::Identity(plant.n(), plant.m());
  const Plant sp = sc.ToScaled(plant);
  if (spec.K_fixed.size()) spec.K_fixed = sc.GainToScaled(spec.K_fixed);
  const ConditionProblem cp(sp, spec, o);
  std::vector<Start> starts = spec.method == Method::kBrl
                                  ? BrlStarts(cp, sp, sc, o, warm)
                                  : Theorem1Starts(cp, plant, sp, sc, spec, o, warm, total, false);
  // A convex problem has one optimum: the first start is enough (every start is feasible in
  // max-margin mode, and in min mode the first one is the feasible warm start).
  const bool convex = spec.method == Method::kFixedGain || (spec.method == Method::kBrl && o.convex_by_barrier);
  if (convex && starts.size() > 1) starts.resize(1);
  Attempt best = RunStarts(cp, spec, starts, plant, sc, o, total);
  if (spec.method != Method::kBrl && !convex && !(best.valid && best.result.certified && o.stop_at_first_certified)) {
    const std::vector<Start> more = Theorem1Starts(cp, plant, sp, sc, spec, o, warm, total, true);
    Attempt b2 = RunStarts(cp, spec, more, plant, sc, o, total);
    if (Better(b2, best, spec.min_gamma)) best = std::move(b2);
  }
  return Finalize(std::move(best), *total, t0, spec);
}

void CheckGamma(double gamma) {
  if (!(gamma > 0.0) || !std::isfinite(gamma)) throw std::invalid_argument("gamma must be > 0 and finite");
}
void CheckTau(double tau) {
  if (!(tau > 0.0) || !std::isfinite(tau)) throw std::invalid_argument("tau_bar_s must be > 0 and finite");
}

// Min-γ: a max-margin phase at a γ with a positive margin, then minimise γ² from there.
DesignResult MinGamma(const Plant& plant, Spec spec, const DesignOptions& o,
                      const DesignResult* warm) {
  const auto t0 = Clock::now();
  DesignSummary total;
  if (plant.IsPureStability()) throw std::invalid_argument("min gamma: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  double gamma = o.min_gamma_start > 0.0 ? o.min_gamma_start
                 : (warm && std::isfinite(warm->gamma) && warm->gamma > 0.0) ? warm->gamma * 1.05
                                                                             : 10.0;
  DesignResult phase1;
  for (int k = 0; k < 5; ++k) {
    Spec s1 = spec;
    s1.min_gamma = false;
    s1.gamma = gamma;
    s1.gamma_ref = gamma;
    DesignSummary t1;
    phase1 = Solve(plant, s1, o, k == 0 ? warm : nullptr, t0, &t1);
    total.solves += t1.solves;
    total.total_ipopt_iterations += t1.total_ipopt_iterations;
    total.barrier_newton_steps += phase1.summary.barrier_newton_steps;
    if (std::isfinite(phase1.margin.raw) && phase1.margin.raw > 0.0) break;
    gamma *= 10.0;
  }
  spec.min_gamma = true;
  spec.gamma = kNaN;
  DesignOptions o2 = o;
  o2.brl_seed = false;
  o2.random_starts = 0;
  o2.seed_gains.clear();
  // The margin floor must leave the first phase's point strictly feasible, and it must be small
  // against the margins the problem can reach at all: some plants (large γ, small L) have
  // margins ~1e-5 even well above the optimal γ. The point on the floor is re-centred below.
  if (std::isfinite(phase1.margin.raw) && phase1.margin.raw > 0.0)
    o2.min_gamma_margin = std::min(o.min_gamma_margin, 1e-3 * phase1.margin.raw);
  // Minimise γ², then again with the disturbance row rescaled by the γ found (γ_ref = γ), so
  // that the margin floor t_min is relative to the final γ² and not to the first phase's.
  DesignResult r = phase1;
  DesignResult last = phase1;
  double ref = gamma;
  for (int pass = 0; pass < 3; ++pass) {
    spec.gamma_ref = ref;
    DesignSummary t2;
    DesignResult cand = Solve(plant, spec, o2, &last, t0, &t2);
    total.solves += t2.solves;
    total.total_ipopt_iterations += t2.total_ipopt_iterations;
    total.barrier_newton_steps += cand.summary.barrier_newton_steps;
    if (cand.certified && (!r.certified || cand.gamma <= r.gamma)) r = cand;
    if (!std::isfinite(cand.gamma) || !(cand.gamma > 0.0)) break;
    const bool settled = std::abs(cand.gamma - ref) < 1e-3 * ref;
    last = cand;
    ref = cand.gamma;
    if (settled && cand.certified) break;
  }
  // The min-γ point sits on the margin floor, where the (7), (8) form of the certificate can be
  // too tight: re-centre it by a max-margin solve at a slightly larger γ.
  if (std::isfinite(last.gamma) && last.gamma > 0.0 && !(r.certified && r.gamma <= last.gamma * 1.001)) {
    for (double up : {1e-3, 2e-3, 3e-3, 5e-3, 1e-2, 3e-2, 0.1, 0.3, 0.6, 1.0}) {
      const double g = last.gamma * (1.0 + up);
      if (r.certified && g >= r.gamma) break;
      Spec s3 = spec;
      s3.min_gamma = false;
      s3.gamma = g;
      s3.gamma_ref = g;
      DesignSummary t3;
      DesignResult c3 = Solve(plant, s3, o2, &last, t0, &t3);
      total.solves += t3.solves;
      total.total_ipopt_iterations += t3.total_ipopt_iterations;
      total.barrier_newton_steps += c3.summary.barrier_newton_steps;
      if (c3.certified) {
        r = c3;
        break;
      }
    }
  }
  if (!r.certified && phase1.certified) r = phase1;
  double reached = kNaN;  // the smallest γ of a min-γ pass whose point kept a positive margin
  for (const DesignResult* c : {&last, &r})
    if (std::isfinite(c->gamma) && c->gamma > 0.0 && std::isfinite(c->margin.raw) && c->margin.raw > 0.0 &&
        !(c->gamma >= reached))
      reached = c->gamma;
  r.summary.solver_min_gamma = reached;
  r.summary.solves = total.solves;
  r.summary.total_ipopt_iterations = total.total_ipopt_iterations;
  r.summary.barrier_newton_steps = total.barrier_newton_steps;
  r.summary.wall_time_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

}  // namespace

std::string ToString(Method m) {
  switch (m) {
    case Method::kTheorem1: return "theorem1";
    case Method::kBrl: return "brl";
    case Method::kFixedGain: return "fixed_gain";
  }
  return "theorem1";
}

Method MethodFromString(const std::string& s) {
  for (auto m : {Method::kTheorem1, Method::kBrl, Method::kFixedGain})
    if (ToString(m) == s) return m;
  throw std::invalid_argument("unknown method: " + s + " (theorem1, brl, fixed_gain)");
}

bool DesignOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  std::string sub;
  if (!ipopt.IsValid(&sub)) return fail("options." + sub);
  if (!certificate.IsValid(&sub)) return fail("options." + sub);
  if (!barrier.IsValid(&sub)) return fail("options.barrier." + sub);
  if (!(cholesky_delta > 0.0) || !std::isfinite(cholesky_delta)) return fail("options.cholesky_delta must be > 0");
  if (!(min_gamma_margin > 0.0) || !std::isfinite(min_gamma_margin)) return fail("options.min_gamma_margin must be > 0");
  if (!(min_gamma_start >= 0.0) || !std::isfinite(min_gamma_start)) return fail("options.min_gamma_start must be >= 0");
  if (random_starts < 0) return fail("options.random_starts must be >= 0");
  if (alternating_rounds < 0) return fail("options.alternating_rounds must be >= 0");
  if (!(alternating_gap_tolerance > 0.0) || !std::isfinite(alternating_gap_tolerance)) return fail("options.alternating_gap_tolerance must be > 0");
  if (!(alternating_tolerance > 0.0) || !std::isfinite(alternating_tolerance)) return fail("options.alternating_tolerance must be > 0");
  if (!(alternating_gamma_tolerance > 0.0) || !std::isfinite(alternating_gamma_tolerance)) return fail("options.alternating_gamma_tolerance must be > 0");
  if (!(alternating_backoff > 0.0) || !std::isfinite(alternating_backoff)) return fail("options.alternating_backoff must be > 0");
  for (const auto& K : seed_gains)
    if (!K.allFinite()) return fail("options.seed_gains has a non-finite entry");
  return true;
}

bool DesignSummary::IsUsable() const {
  return termination == NlpTermination::kConverged || termination == NlpTermination::kAcceptable;
}

std::string DesignSummary::BriefReport() const {
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s (%s), start %s, %d iterations (%d over %d solves), %.1f ms",
                ToString(termination).c_str(), ipopt_status.c_str(), start.c_str(), ipopt_iterations,
                total_ipopt_iterations, solves, 1e3 * wall_time_s);
  return buf;
}

DesignResult Design(const Plant& plant, Method method, double gamma, double tau_bar_s,
                    const DesignOptions& options, const DesignResult* warm_start) {
  const auto t0 = Clock::now();
  CheckCommon(plant, options);
  if (method == Method::kFixedGain) throw std::invalid_argument("Design: method fixed_gain needs AnalyzeFixedGain");
  if (!plant.IsPureStability()) CheckGamma(gamma);
  if (method == Method::kTheorem1) CheckTau(tau_bar_s);
  Spec spec;
  spec.method = method;
  spec.gamma = plant.IsPureStability() ? 1.0 : gamma;
  spec.gamma_ref = spec.gamma;
  spec.tau = method == Method::kTheorem1 ? tau_bar_s : 0.0;
  DesignSummary total;
  return Solve(plant, spec, options, warm_start, t0, &total);
}

DesignResult DesignMinGamma(const Plant& plant, Method method, double tau_bar_s,
                            const DesignOptions& options, const DesignResult* warm_start) {
  CheckCommon(plant, options);
  if (method == Method::kFixedGain) throw std::invalid_argument("DesignMinGamma: use AnalyzeFixedGainMinGamma");
  if (method == Method::kTheorem1) CheckTau(tau_bar_s);
  Spec spec;
  spec.method = method;
  spec.tau = method == Method::kTheorem1 ? tau_bar_s : 0.0;
  return MinGamma(plant, spec, options, warm_start);
}

DesignResult AnalyzeFixedGain(const Plant& plant, const MatrixXd& K, double gamma,
                              double tau_bar_s, const DesignOptions& options,
                              const DesignResult* warm_start) {
  const auto t0 = Clock::now();
  CheckCommon(plant, options);
  if (K.rows() != plant.m() || K.cols() != plant.n() || !K.allFinite())
    throw std::invalid_argument("K must be m x n and finite");
  if (!plant.IsPureStability()) CheckGamma(gamma);
  CheckTau(tau_bar_s);
  Spec spec;
  spec.method = Method::kFixedGain;
  spec.gamma = plant.IsPureStability() ? 1.0 : gamma;
  spec.gamma_ref = spec.gamma;
  spec.tau = tau_bar_s;
  spec.K_fixed = K;
  DesignSummary total;
  return Solve(plant, spec, options, warm_start, t0, &total);
}

DesignResult AnalyzeFixedGainMinGamma(const Plant& plant, const MatrixXd& K, double tau_bar_s,
                                      const DesignOptions& options,
                                      const DesignResult* warm_start) {
  CheckCommon(plant, options);
  if (K.rows() != plant.m() || K.cols() != plant.n() || !K.allFinite())
    throw std::invalid_argument("K must be m x n and finite");
  CheckTau(tau_bar_s);
  Spec spec;
  spec.method = Method::kFixedGain;
  spec.tau = tau_bar_s;
  spec.K_fixed = K;
  return MinGamma(plant, spec, options, warm_start);
}

MatrixXd SolveLyapunov(const MatrixXd& A, const MatrixXd& Q) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || Q.rows() != n || Q.cols() != n) throw std::invalid_argument("SolveLyapunov: sizes");
  // vec(Aᵀ P + P A) = (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P).
  MatrixXd M = MatrixXd::Zero(n * n, n * n);
  const MatrixXd At = A.transpose();
  for (int c = 0; c < n; ++c)      // column of P
    for (int r = 0; r < n; ++r) {  // row of P
      const int row = c * n + r;
      for (int k = 0; k < n; ++k) {
        M(row, c * n + k) += At(r, k);  // (Aᵀ P)(r, c) = Σ_k Aᵀ(r,k) P(k,c)
        M(row, k * n + r) += A(k, c);   // (P A)(r, c) = Σ_k P(r,k) A(k,c)
      }
    }
  Eigen::VectorXd q = -Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n);
  Eigen::FullPivLU<MatrixXd> lu(M);
  if (!lu.isInvertible()) return MatrixXd();
  Eigen::VectorXd p = lu.solve(q);
  MatrixXd P = Eigen::Map<MatrixXd>(p.data(), n, n);
  return Sym(P);
}

}  // namespace tausynth::synth

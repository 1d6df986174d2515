// One piece of the Bessel–Legendre condition (bessel_legendre_certificate.h for the derivation
// and why imposing the two ends of a piece covers it) as an LmiProblem.

#include "methods/bessel_legendre/bessel_legendre_condition.h"

#include <cmath>
#include <stdexcept>

#include "tausynth/synth/certificate.h"
#include "modelling/lyapunov.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

}  // namespace

BesselLegendreCondition::BesselLegendreCondition(const Plant& sp, const BesselLegendreSpec& spec)
    : loops_{{sp, spec.K}}, plant_(sp), spec_(spec) {
  Build();
}

BesselLegendreCondition::BesselLegendreCondition(const std::vector<ClosedLoop>& loops, const BesselLegendreSpec& spec)
    : loops_(loops), spec_(spec) {
  if (loops.empty()) throw std::invalid_argument("Bessel-Legendre: no closed loop");
  plant_ = loops.front().plant;
  spec_.K = loops.front().K;
  Build();
}

void BesselLegendreCondition::Build() {
  const Plant& sp = plant_;
  const BesselLegendreSpec& spec = spec_;
  if (spec.order < 0) throw std::invalid_argument("Bessel-Legendre: order must be >= 0");
  if (!(spec.tau_lo >= 0.0) || !(spec.tau_hi > spec.tau_lo) || !std::isfinite(spec.tau_hi))
    throw std::invalid_argument("Bessel-Legendre: a piece needs 0 <= tau_lo < tau_hi < inf");
  n_ = sp.n();
  for (const ClosedLoop& l : loops_)
    if (l.K.rows() != l.plant.m() || l.K.cols() != n_ || l.plant.n() != n_)
      throw std::invalid_argument("Bessel-Legendre: every loop must have n states and K m x n");
  p_ = HasDisturbanceBlock(sp) ? sp.p() : 0;
  q_ = HasOutputBlock(sp) ? sp.q() : 0;
  homogeneous_ = p_ == 0 && q_ == 0;
  if (spec.min_gamma && homogeneous_) throw std::invalid_argument("min gamma: the plant has no H-infinity channel");
  VariableSet& v = lmi_.variables();
  if (spec.min_gamma) g_ = v.AddScalar("gamma2", 0.0, kInf);
  const int np = (spec.order + 1) * n_;
  // P free symmetric with −P ≺ 0 in every backend's formulation (not declared positive
  // definite: as a Cholesky product, −P drops out of the margin and Ipopt was seen to end with P
  // singular after the Jacobi scaling of the certificate, quarter car, order 1 and 2).
  P_ = v.AddSymmetric("P", np);
  // S and R stay free symmetric with −S ≺ 0, −R ≺ 0 sharing the margin, as Z and Q of
  // Theorem 1 (condition.cc: Cholesky products let Ipopt stall at a zero factor).
  S_ = v.AddSymmetric("S", n_);
  R_ = v.AddSymmetric("R", n_);
  for (size_t l = 0; l < loops_.size(); ++l) {
    const std::string at = loops_.size() > 1 ? " at vertex " + std::to_string(l) : "";
    lmi_.AddInequality("Phi(tau_lo)" + at, Phi(spec.tau_lo, loops_[l]));
    lmi_.AddInequality("Phi(tau_hi)" + at, Phi(spec.tau_hi, loops_[l]));
  }
  lmi_.AddInequality("-P", -v.Expression(P_));
  lmi_.AddInequality("-S", -v.Expression(S_));
  lmi_.AddInequality("-R", -v.Expression(R_));
  // The start, from the blocks alone (before the margin variable exists).
  default_start_ = MakeDefaultStart();
  if (homogeneous_) {
    // Pure stability: every block is homogeneous in (P, S, R); trace P + trace S + trace R is
    // bounded so that the margin stays finite and comparable.
    Polynomial tr;
    const PolyMatrix P = v.Expression(P_), S = v.Expression(S_), R = v.Expression(R_);
    for (int i = 0; i < np; ++i) tr += P(i, i);
    for (int i = 0; i < n_; ++i) {
      tr += S(i, i);
      tr += R(i, i);
    }
    lmi_.AddScalarConstraint("trace", tr, -kInf, static_cast<double>(np + 2 * n_));
  }
  if (spec.min_gamma) {
    lmi_.Minimize(Polynomial::Variable(g_.offset), spec.min_gamma_margin);
  } else {
    lmi_.MaximizeMargin();
  }
  lmi_.Finalize();
}

PolyMatrix BesselLegendreCondition::Phi(double h, const ClosedLoop& loop) const {
  const Plant& plant = loop.plant;
  const bool schur = loops_.size() > 1;
  const VariableSet& v = lmi_.variables();
  const int N = spec_.order, n = n_, p = p_, q = q_;
  const int d = (N + 2) * n + p;
  auto E = [&](int block) {
    MatrixXd e = MatrixXd::Zero(n, d);
    e.block(0, block * n, n, n).setIdentity();
    return e;
  };
  const MatrixXd ex = E(0), exh = E(1);
  MatrixXd ew = MatrixXd::Zero(p, d);
  if (p > 0) ew.block(0, (N + 2) * n, p, p).setIdentity();
  const MatrixXd Ad = plant.B2 * loop.K;
  // The disturbance row congruence-scaled by 1/γ_ref: w = γ_ref w̃.
  MatrixXd F = plant.A * ex + Ad * exh;
  if (p > 0) F += (plant.B1 / spec_.gamma_ref) * ew;
  auto Gamma = [&](int k) {
    MatrixXd g = ex - (k % 2 == 0 ? 1.0 : -1.0) * exh;
    for (int j = k - 1; j >= 0; j -= 2) g -= 2.0 * (2 * j + 1) * E(2 + j);
    return g;
  };
  MatrixXd G = MatrixXd::Zero((N + 1) * n, d), H = MatrixXd::Zero((N + 1) * n, d);
  G.topRows(n) = ex;
  H.topRows(n) = F;
  for (int j = 0; j < N; ++j) {
    G.middleRows((j + 1) * n, n) = h * E(2 + j);
    H.middleRows((j + 1) * n, n) = Gamma(j);
  }
  // Φ's R terms as one constant matrix per side: h² Fᵀ R F − Σ (2k+1) Γ_kᵀ R Γ_k = Mᵀ (I ⊗ R) M
  // would need a block-diagonal R; the products below are cheap enough.
  const PolyMatrix P = v.Expression(P_), S = v.Expression(S_), R = v.Expression(R_);
  PolyMatrix GPH = MatrixXd(G.transpose()) * P * H;
  PolyMatrix Phi = GPH + GPH.Transpose();
  Phi += MatrixXd(ex.transpose()) * S * ex;
  Phi -= MatrixXd(exh.transpose()) * S * exh;
  // τ² Fᵀ R F, or for a set its Schur form: the block row [·, τ Fᵀ R; τ R F, −R], affine in the
  // loop's data (bessel_legendre_certificate.h).
  if (!schur) Phi += (h * h) * (MatrixXd(F.transpose()) * R * F);
  for (int k = 0; k <= N; ++k) {
    const MatrixXd g = Gamma(k);
    Phi -= (2.0 * k + 1.0) * (MatrixXd(g.transpose()) * R * g);
  }
  SymmetricBlockBuilder b({d, schur ? n : 0, q});
  b.Add(0, 0, Phi);
  if (p > 0) {
    PolyMatrix W(d, d);
    const int w0 = (N + 2) * n;
    for (int i = 0; i < p; ++i)
      W(w0 + i, w0 + i) = spec_.min_gamma
                              ? Polynomial::Variable(g_.offset, -1.0 / (spec_.gamma_ref * spec_.gamma_ref))
                              : Polynomial(-spec_.gamma * spec_.gamma / (spec_.gamma_ref * spec_.gamma_ref));
    b.Add(0, 0, W);
  }
  if (schur) {
    b.Add(0, 1, h * (MatrixXd(F.transpose()) * R));
    b.Add(1, 1, -R);
  }
  if (q > 0) {
    const MatrixXd Cz = plant.C1 * ex + plant.D12 * loop.K * exh;
    b.Add(0, 2, PolyMatrix::Constant(Cz.transpose()));
    b.Add(2, 2, PolyMatrix::Identity(q, -1.0));
  }
  return b.Build();
}

void BesselLegendreCondition::SetVariables(const BesselLegendrePoint& s, Eigen::VectorXd* x) const {
  const VariableSet& v = lmi_.variables();
  if (spec_.min_gamma)
    (*x)[g_.offset] = std::isfinite(s.gamma) ? s.gamma * s.gamma : spec_.gamma_ref * spec_.gamma_ref;
  v.SetValue(P_, s.P, x);
  v.SetValue(S_, s.S, x);
  v.SetValue(R_, s.R, x);
}

Eigen::VectorXd BesselLegendreCondition::StartVector(const BesselLegendrePoint& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  BesselLegendrePoint t = s;
  if (homogeneous_) {
    const double tr = s.P.trace() + s.S.trace() + s.R.trace();
    const double cap = static_cast<double>(s.P.rows() + 2 * n_);
    if (tr > 0.0 && std::isfinite(tr)) {
      const double f = 0.5 * cap / tr;
      t.P *= f;
      t.S *= f;
      t.R *= f;
    }
  }
  SetVariables(t, &x);
  lmi_.CompleteStart(&x);
  return x;
}

double BesselLegendreCondition::StartMargin(const BesselLegendrePoint& s) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lmi_.variables().size());
  SetVariables(s, &x);
  return lmi_.BlockMargin(x);
}

double BesselLegendreCondition::Gamma(const Eigen::VectorXd& x) const {
  return spec_.min_gamma ? std::sqrt(std::max(0.0, x[g_.offset])) : spec_.gamma;
}

BesselLegendrePoint BesselLegendreCondition::AsPoint(const Eigen::VectorXd& x) const {
  const VariableSet& v = lmi_.variables();
  BesselLegendrePoint s;
  s.P = Sym(v.Value(P_, x));
  s.S = Sym(v.Value(S_, x));
  s.R = Sym(v.Value(R_, x));
  s.gamma = Gamma(x);
  return s;
}

BesselLegendrePoint BesselLegendreCondition::MakeDefaultStart() const {
  const int n = n_, np = (spec_.order + 1) * n;
  const MatrixXd Acl = plant_.A + plant_.B2 * spec_.K;
  MatrixXd W = MatrixXd::Identity(n, n);
  if (q_ > 0) {
    const MatrixXd Cz = plant_.C1 + plant_.D12 * spec_.K;
    W += Cz.transpose() * Cz;
  }
  MatrixXd P1;
  if (sim::Eigenvalues(Acl).real().maxCoeff() < 0.0) P1 = SolveLyapunov(Acl, W);
  if (P1.size() == 0 || !P1.allFinite() || Eigen::LLT<MatrixXd>(Sym(P1)).info() != Eigen::Success)
    P1 = MatrixXd::Identity(n, n);
  P1 = Sym(P1) / Sym(P1).cwiseAbs().maxCoeff();
  const double h = std::max(spec_.tau_hi, 1e-12);
  auto make = [&](double c, double r) {
    BesselLegendrePoint s;
    s.gamma = spec_.gamma;
    s.P = MatrixXd::Zero(np, np);
    s.P.topLeftCorner(n, n) = c * P1;
    // ξ = [x; τΩ_0; …]: the Ω blocks of P in units of 1/τ², growing like (2j+1)² (the scale of
    // the max-margin points on the quarter car; a start far from it costs Newton steps).
    for (int j = 0; j < spec_.order; ++j)
      s.P.block((j + 1) * n, (j + 1) * n, n, n) = (0.1 * (2 * j + 1) * (2 * j + 1) * c / (h * h)) * P1;
    s.S = (0.5 * c) * P1;
    s.R = (c * r / h) * P1;
    return s;
  };
  double best = -kInf, bc = 1.0, br = 1.0;
  for (int ic = -6; ic <= 6; ++ic)
    for (int ir = -2; ir <= 2; ++ir) {
      const double c = std::pow(10.0, ic), r = std::pow(10.0, ir);
      const double t = StartMargin(make(c, r));
      if (t > best) {
        best = t;
        bc = c;
        br = r;
      }
    }
  return make(bc, br);
}

}  // namespace tausynth::synth

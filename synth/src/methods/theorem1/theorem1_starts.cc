#include "methods/theorem1/theorem1_starts.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "modelling/lyapunov.h"
#include "tausynth/synth/certificate.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }
MatrixXd Eye(int n) { return MatrixXd::Identity(n, n); }

// A Theorem 1 start from a gain and a Lyapunov shape P1 (normalised to max |entry| 1), with P,
// Y, Q scaled by c and Z = c r P1.
Start Theorem1StartFromShape(const Plant& sp, const MatrixXd& K, const MatrixXd& P1, double tau,
                             double c, double r, const std::string& label) {
  const int n = sp.n();
  Start s;
  s.label = label;
  s.m["K"] = K;
  const MatrixXd B2K = sp.B2 * K;
  const MatrixXd P = c * P1;
  // Y = P B2 K zeroes block (1,2) of (27) and leaves (A + B2K)ᵀ P + P (A + B2K) in (1,1).
  const MatrixXd Y = P * B2K;
  const MatrixXd Z = (c * r) * P1;
  const double unit = c * P1.trace() / n;
  s.m["P"] = P;
  s.m["Y"] = Y;
  s.m["Z"] = Z;
  // (19) needs X ⪰ Y Z⁻¹ Yᵀ.
  s.m["X"] = Sym(Y * Z.llt().solve(Y.transpose())) + 1e-3 * unit * Eye(n);
  // (2,2) needs Q above the Schur terms of the ẋ and z blocks.
  MatrixXd Q = 1.5 * Sym(tau * B2K.transpose() * Z * B2K) + 1e-2 * unit * Eye(n);
  if (HasOutputBlock(sp)) Q += 1.5 * Sym((sp.D12 * K).transpose() * (sp.D12 * K));
  s.m["Q"] = Q;
  return s;
}

// The Lyapunov shape for a gain: the solution of (A+B2K)ᵀ P + P (A+B2K) = −W if A + B2K is
// Hurwitz, else I; or the given P.
MatrixXd LyapunovShape(const Plant& sp, const MatrixXd& K, const MatrixXd& P_in) {
  const int n = sp.n();
  MatrixXd P = P_in;
  if (P.size() == 0) {
    const MatrixXd Acl = sp.A + sp.B2 * K;
    // The closed-loop observability Gramian plus I: it makes the output block's Schur term
    // (C1 + D12 K)ᵀ(C1 + D12 K) cancel, so that the start's (1,1) block is about −I.
    // In (27) the output enters as C1ᵀC1 in (1,1) and (D12 K)ᵀ(D12 K) in (2,2), which Q
    // (+Q in (1,1), −Q in (2,2)) carries over: hence W = I + C1ᵀC1 + 2 (D12 K)ᵀ(D12 K).
    MatrixXd W = Eye(n);
    if (HasOutputBlock(sp)) {
      const MatrixXd DK = sp.D12 * K;
      W += sp.C1.transpose() * sp.C1 + 2.0 * DK.transpose() * DK;
    }
    if (sim::Eigenvalues(Acl).real().maxCoeff() < 0.0) P = SolveLyapunov(Acl, W);
    if (P.size() == 0 || !P.allFinite() || Eigen::LLT<MatrixXd>(P).info() != Eigen::Success) P = Eye(n);
  }
  return Sym(P);
}

}  // namespace

MatrixXd RandomSpd(int n, std::mt19937_64* rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = N(*rng);
  return Sym(G * G.transpose()) / n + 0.5 * Eye(n);
}

Start Theorem1Start(const LmiCondition& cond, const MatrixXd& K, const MatrixXd& P_in, const std::string& label) {
  const Plant& sp = cond.plant();
  const double tau = cond.spec().tau;
  const MatrixXd P1 = LyapunovShape(sp, K, P_in);
  double best = -kInf, bc = 1.0, br = 1.0;
  for (int ic = -6; ic <= 6; ++ic)
    for (int ir = -3; ir <= 3; ++ir) {
      const double c = std::pow(10.0, 0.5 * ic), r = std::pow(10.0, 1.0 * ir);
      const double t = cond.StartMargin(Theorem1StartFromShape(sp, K, P1, tau, c, r, label));
      if (t > best) {
        best = t;
        bc = c;
        br = r;
      }
    }
  return Theorem1StartFromShape(sp, K, P1, tau, bc, br, label);
}

bool Theorem1StartFromResult(const DesignResult& r, const PlantScaling& sc, const LmiCondition& cond, Start* s) {
  const Plant& sp = cond.plant();
  const int n = sp.n(), m = sp.m();
  if (r.K.rows() != m || r.K.cols() != n) return false;
  s->label = "warm";
  s->warm = true;
  s->gamma = r.gamma;
  const MatrixXd Kt = sc.GainToScaled(r.K);
  const auto& c = r.certificate;
  auto has = [&](const char* k) { return c.count(k) && c.at(k).rows() == n; };
  if (has("P") && has("X") && has("Y") && has("Z") && has("Q")) {
    s->m.clear();
    s->m["K"] = Kt;
    for (const char* k : {"P", "X", "Y", "Z", "Q"}) s->m[k] = sc.FormToScaled(c.at(k));
    return true;
  }
  // A result of another condition (the BRL): its gain with the Lyapunov shape L⁻¹.
  MatrixXd P;
  if (has("L")) P = sc.FormToScaled(c.at("L").inverse());
  const double g = s->gamma;
  *s = Theorem1Start(cond, Kt, P, "warm");
  s->warm = true;
  s->gamma = g;
  return true;
}

std::vector<Start> FixedGainStarts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                   const DesignResult* warm) {
  std::vector<Start> starts;
  Start w;
  if (warm && Theorem1StartFromResult(*warm, sc, cond, &w)) starts.push_back(w);
  const MatrixXd& K = cond.spec().K_fixed;
  starts.push_back(Theorem1Start(cond, K, MatrixXd(), "lyapunov"));
  std::mt19937_64 rng(o.random_seed);
  for (int k = 0; k < o.random_starts; ++k)
    starts.push_back(Theorem1Start(cond, K, RandomSpd(cond.plant().n(), &rng), "random " + std::to_string(k)));
  return starts;
}

std::vector<Start> EarlyTheorem1Starts(const LmiCondition& cond, const PlantScaling& sc, const DesignOptions& o,
                                       const DesignResult* warm) {
  std::vector<Start> starts;
  const Plant& sp = cond.plant();
  const int n = sp.n(), m = sp.m();
  Start w;
  if (warm && Theorem1StartFromResult(*warm, sc, cond, &w)) starts.push_back(w);
  for (size_t k = 0; k < o.seed_gains.size(); ++k) {
    const MatrixXd& K = o.seed_gains[k];
    if (K.rows() != m || K.cols() != n)
      throw std::invalid_argument("options.seed_gains[" + std::to_string(k) + "] must be m x n");
    starts.push_back(Theorem1Start(cond, sc.GainToScaled(K), MatrixXd(), "seed " + std::to_string(k)));
  }
  return starts;
}

std::vector<Start> LateTheorem1Starts(const LmiCondition& cond, const DesignOptions& o, const MatrixXd& brl_gain) {
  std::vector<Start> starts;
  const int n = cond.plant().n(), m = cond.plant().m();
  // The Lyapunov shape of the BRL gain, not L⁻¹: the max-margin L can be ill-conditioned.
  if (brl_gain.size()) starts.push_back(Theorem1Start(cond, brl_gain, MatrixXd(), "brl"));
  std::mt19937_64 rng(o.random_seed);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int k = 0; k < o.random_starts; ++k) {
    MatrixXd K(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) K(i, j) = brl_gain.size() ? brl_gain(i, j) * (1.0 + 0.3 * N(rng)) : N(rng);
    starts.push_back(Theorem1Start(cond, K, RandomSpd(n, &rng), "random " + std::to_string(k)));
  }
  return starts;
}

}  // namespace tausynth::synth

// The Bessel–Legendre condition as dense matrices, from the plant, the gain and the stored
// matrices alone (bessel_legendre_certificate.h). Written independently of the modelling in
// bessel_legendre_condition.cc, which builds the same blocks as polynomials; a test compares
// the two.

#include "tausynth/synth/bessel_legendre_certificate.h"

#include "certificate/bounded_matrix.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;

const MatrixXd& Get(const MatrixMap& m, const std::string& name, int rows, int cols) {
  const auto it = m.find(name);
  if (it == m.end()) throw std::invalid_argument("certificate: matrix " + name + " is missing");
  if (it->second.rows() != rows || it->second.cols() != cols)
    throw std::invalid_argument("certificate: matrix " + name + " must be " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  return it->second;
}

std::string Ms(double s) {
  char b[48];
  std::snprintf(b, sizeof b, "%.6g ms", 1e3 * s);
  return b;
}

}  // namespace

std::string BesselLegendreMatrixName(int piece, const std::string& name) {
  return "piece" + std::to_string(piece) + "." + name;
}

namespace {

// Φ(τ) and the output block, assembled with the rounding bound of every entry
// (bounded_matrix.h). The selection matrices E, Γ_k are exact (integer entries).
BoundedMatrix BesselLegendreLmiBounded(const Plant& pl, const MatrixXd& K, double gamma, int N, double h,
                                       const MatrixXd& P_in, const MatrixXd& S_in, const MatrixXd& R_in,
                                       bool schur = false) {
  using B = BoundedMatrix;
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  if (N < 0) throw std::invalid_argument("Bessel-Legendre: order must be >= 0");
  if (!(h >= 0.0) || !std::isfinite(h)) throw std::invalid_argument("Bessel-Legendre: tau must be >= 0 and finite");
  if (K.rows() != nu || K.cols() != n) throw std::invalid_argument("certificate: K must be m x n");
  if (P_in.rows() != (N + 1) * n || P_in.cols() != (N + 1) * n)
    throw std::invalid_argument("certificate: P must be (N+1)n x (N+1)n");
  if (S_in.rows() != n || S_in.cols() != n || R_in.rows() != n || R_in.cols() != n)
    throw std::invalid_argument("certificate: S and R must be n x n");
  const B P = P_in, S = S_in, R = R_in;
  const int d = (N + 2) * n + p;  // ζ = [x; x(t−τ); Ω_0 … Ω_{N−1}; w]
  auto E = [&](int block) {
    MatrixXd e = MatrixXd::Zero(n, d);
    e.block(0, block * n, n, n).setIdentity();
    return e;
  };
  const MatrixXd ex = E(0), exh = E(1);
  MatrixXd ew = MatrixXd::Zero(p, d);
  if (p > 0) ew.block(0, (N + 2) * n, p, p).setIdentity();
  // F ζ = ẋ = A x + B2 K x(t−τ) + B1 w.
  const B Ad = B(pl.B2) * B(K);
  B F = B(pl.A) * B(ex) + Ad * B(exh);
  if (p > 0) F += B(pl.B1) * B(ew);
  // Γ_k ζ = ∫_{t−τ}^{t} ℓ_k(s) ẋ(s) ds = x − (−1)^k x(t−τ) − 2 Σ_{j<k, k−j odd} (2j+1) Ω_j
  // (integer entries, exact).
  auto Gamma = [&](int k) {
    MatrixXd g = ex - (k % 2 == 0 ? 1.0 : -1.0) * exh;
    for (int j = k - 1; j >= 0; j -= 2) g -= 2.0 * (2 * j + 1) * E(2 + j);
    return g;
  };
  B G = B::Zero((N + 1) * n, d), H = B::Zero((N + 1) * n, d);
  G.SetBlock(0, 0, B(ex));
  H.SetBlock(0, 0, F);
  for (int j = 0; j < N; ++j) {
    G.SetBlock((j + 1) * n, 0, h * B(E(2 + j)));  // ξ = [x; τ Ω_0; …]
    H.SetBlock((j + 1) * n, 0, B(Gamma(j)));      // d(τ Ω_j)/dt
  }
  const B GPH = G.transpose() * P * H;
  B Phi = GPH + GPH.transpose();
  Phi += B(MatrixXd(ex.transpose())) * S * B(ex) - B(MatrixXd(exh.transpose())) * S * B(exh);
  // τ² Fᵀ R F, or in the Schur form its own block row [·, τ Fᵀ R; τ R F, −R] (affine in F).
  if (!schur) Phi += (h * h) * (F.transpose() * R * F);
  for (int k = 0; k <= N; ++k) {
    const B g = Gamma(k);
    Phi -= (2.0 * k + 1.0) * (g.transpose() * R * g);
  }
  if (p > 0) Phi -= (gamma * gamma) * B(MatrixXd(ew.transpose() * ew));
  const int r = schur ? n : 0;
  B out = B::Zero(d + r + q, d + r + q);
  out.SetBlock(0, 0, Sym(Phi));
  if (schur) {
    const B RF = h * (R * F);
    out.SetBlock(d, 0, RF);
    out.SetBlock(0, d, RF.transpose());
    out.SetBlock(d, d, -R);
  }
  if (q > 0) {
    const B Cz = B(pl.C1) * B(ex) + (B(pl.D12) * B(K)) * B(exh);
    out.SetBlock(d + r, 0, Cz);
    out.SetBlock(0, d + r, Cz.transpose());
    out.SetBlock(d + r, d + r, -B::Identity(q));
  }
  return out;
}

}  // namespace

MatrixXd BesselLegendreLmi(const Plant& pl, const MatrixXd& K, double gamma, int N, double h, const MatrixXd& P,
                           const MatrixXd& S, const MatrixXd& R, bool schur) {
  return BesselLegendreLmiBounded(pl, K, gamma, N, h, P, S, R, schur).value();
}

CertificateReport CheckBesselLegendre(const Plant& plant, const MatrixXd& K, double gamma, int order,
                                      const std::vector<double>& bp, const MatrixMap& m,
                                      const CertificateOptions& o) {
  return CheckBesselLegendre(std::vector<ClosedLoop>{{plant, K}}, gamma, order, bp, m, o);
}

CertificateReport CheckBesselLegendre(const std::vector<ClosedLoop>& loops, double gamma, int order,
                                      const std::vector<double>& bp, const MatrixMap& m,
                                      const CertificateOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (loops.empty()) throw std::invalid_argument("CheckBesselLegendre: no closed loop");
  for (const ClosedLoop& l : loops) {
    ThrowIfInvalid(l.plant);
    if (l.plant.n() != loops.front().plant.n())
      throw std::invalid_argument("CheckBesselLegendre: the closed loops of a set must have one state dimension");
  }
  const Plant& plant = loops.front().plant;
  // One loop: the condition as stated; a set: the Schur form, affine in each loop's data, so
  // that the vertices' certificates cover their hull (plant_set.h).
  const bool set = loops.size() > 1;
  if (order < 0) throw std::invalid_argument("CheckBesselLegendre: order must be >= 0");
  if (bp.size() < 2 || !(bp.front() >= 0.0)) throw std::invalid_argument("CheckBesselLegendre: need >= 2 breakpoints, the first >= 0");
  for (size_t i = 0; i + 1 < bp.size(); ++i)
    if (!(bp[i + 1] > bp[i]) || !std::isfinite(bp[i + 1]))
      throw std::invalid_argument("CheckBesselLegendre: breakpoints must increase strictly and be finite");
  const int n = plant.n(), np = (order + 1) * n;
  CertificateReport r;
  r.gain_consistency = std::numeric_limits<double>::quiet_NaN();
  r.certified = true;
  for (size_t i = 0; i + 1 < bp.size(); ++i) {
    const int pi = static_cast<int>(i);
    const MatrixXd& P = Get(m, BesselLegendreMatrixName(pi, "P"), np, np);
    const MatrixXd& S = Get(m, BesselLegendreMatrixName(pi, "S"), n, n);
    const MatrixXd& R = Get(m, BesselLegendreMatrixName(pi, "R"), n, n);
    const std::string tag = "piece" + std::to_string(i);
    for (size_t v = 0; v < loops.size(); ++v)
      for (double h : {bp[i], bp[i + 1]})
        r.checks.push_back(CheckNegativeDefiniteBounded(
            tag + " Phi(" + Ms(h) + ")" + (set ? " at vertex " + std::to_string(v) : ""),
            BesselLegendreLmiBounded(loops[v].plant, loops[v].K, gamma, order, h, P, S, R, set), o));
    r.checks.push_back(CheckNegativeDefinite(tag + " -P", -P, o));
    r.checks.push_back(CheckNegativeDefinite(tag + " -S", -S, o));
    r.checks.push_back(CheckNegativeDefinite(tag + " -R", -R, o));
  }
  for (const auto& c : r.checks)
    if (!c.passed) {
      r.certified = false;
      r.message += (r.message.empty() ? "failed: " : ", ") + c.name;
    }
  return r;
}

}  // namespace tausynth::synth

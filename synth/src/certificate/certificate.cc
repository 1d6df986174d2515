#include "tausynth/synth/certificate.h"

#include "certificate/bounded_matrix.h"
#include "tausynth/sim/spectra.h"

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
    throw std::invalid_argument("certificate: matrix " + name + " must be " + std::to_string(rows) +
                                "x" + std::to_string(cols));
  return it->second;
}

// Dense symmetric block assembly from upper blocks (i ≤ j), lower = transpose, with the
// rounding bound of every block (bounded_matrix.h).
class Blocks {
 public:
  explicit Blocks(std::vector<int> sizes) : sizes_(std::move(sizes)), off_(sizes_.size() + 1, 0) {
    for (size_t b = 0; b < sizes_.size(); ++b) off_[b + 1] = off_[b] + sizes_[b];
    G_ = BoundedMatrix::Zero(off_.back(), off_.back());
  }
  void Set(int i, int j, const BoundedMatrix& B) {
    if (sizes_[i] == 0 || sizes_[j] == 0) return;
    G_.SetBlock(off_[i], off_[j], B);
    if (i != j) G_.SetBlock(off_[j], off_[i], B.transpose());
  }
  const BoundedMatrix& G() const { return G_; }

 private:
  std::vector<int> sizes_, off_;
  BoundedMatrix G_;
};

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// Inverse of a symmetric positive-definite matrix (falls back to LU if not PD).
MatrixXd SpdInverse(const MatrixXd& M) {
  const MatrixXd S = Sym(M);
  Eigen::LDLT<MatrixXd> ldlt(S);
  if (ldlt.info() == Eigen::Success) return Sym(ldlt.solve(MatrixXd::Identity(S.rows(), S.cols())));
  return Sym(S.fullPivLu().inverse());
}

BoundedMatrix I(int n) { return BoundedMatrix::Identity(n); }

}  // namespace

bool CertificateOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(eps_scaled > 0.0)) return fail("certificate.eps_scaled must be > 0");
  if (!(gain_consistency_tol > 0.0)) return fail("certificate.gain_consistency_tol must be > 0");
  return true;
}

CertificateCheck CheckNegativeDefinite(const std::string& name, const MatrixXd& G,
                                       const CertificateOptions& options) {
  return CheckNegativeDefiniteBounded(name, BoundedMatrix(G), options);
}

namespace {
// The two tests of one coordinate system: λ_max(D G D) and the floating-point proof.
void ScaledTests(const BoundedMatrix& G_in, const CertificateOptions& options, CertificateCheck* c) {
  const MatrixXd G = Sym(G_in.value());
  Eigen::VectorXd d(G.rows());
  for (int i = 0; i < G.rows(); ++i) d[i] = std::abs(G(i, i)) > 0.0 ? 1.0 / std::sqrt(std::abs(G(i, i))) : 1.0;
  const MatrixXd DGD = d.asDiagonal() * G * d.asDiagonal();
  c->max_eig_scaled = sim::SymmetricEigenvalues(Sym(DGD)).maxCoeff();
  c->proven = ProveNegativeDefinite(G_in, &c->rounding_bound);
  c->passed = c->max_eig_scaled < -options.eps_scaled && c->proven;
}
}  // namespace

CertificateCheck CheckNegativeDefiniteBounded(const std::string& name, const BoundedMatrix& G_in,
                                              const CertificateOptions& options, const MatrixXd* congruence) {
  CertificateCheck c;
  c.name = name;
  c.size = static_cast<int>(G_in.rows());
  if (G_in.rows() != G_in.cols() || G_in.rows() == 0 || !G_in.value().allFinite()) {
    c.max_eig_raw = c.max_eig_relative = c.max_eig_scaled = c.rounding_bound = std::numeric_limits<double>::infinity();
    c.passed = false;
    return c;
  }
  const MatrixXd G = Sym(G_in.value());
  c.max_eig_raw = sim::SymmetricEigenvalues(G).maxCoeff();
  const double amax = G.cwiseAbs().maxCoeff();
  c.max_eig_relative = amax > 0.0 ? c.max_eig_raw / amax : c.max_eig_raw;
  ScaledTests(G_in, options, &c);
  if (options.lyapunov_coordinates && congruence && congruence->size() > 0 && congruence->rows() == G.rows() &&
      congruence->cols() == G.cols() && congruence->allFinite()) {
    // Sᵀ G S with the bound of the product (S exact: it is whatever matrix was computed).
    const BoundedMatrix S(*congruence);
    CertificateCheck l = c;
    ScaledTests(Sym(S.transpose() * G_in * S), options, &l);
    if ((l.passed && !c.passed) || (l.passed == c.passed && l.max_eig_scaled < c.max_eig_scaled)) {
      c.max_eig_scaled = l.max_eig_scaled;
      c.proven = l.proven;
      c.rounding_bound = l.rounding_bound;
      c.passed = l.passed;
      c.coordinates = "lyapunov";
    }
  }
  return c;
}

namespace {
// T⁻ᵀ of a Cholesky factor, M = T Tᵀ: for an inverse form L (x = T x̃, T⁻¹ L T⁻ᵀ = I) it is the
// congruence of the L-form blocks; for a form P = C Cᵀ, C⁻ᵀ is the T with Tᵀ P T = I. Empty
// when M is not numerically positive definite (the state test alone then decides).
MatrixXd CholeskyInverseTranspose(const MatrixXd& M) {
  Eigen::LLT<MatrixXd> llt(Sym(M));
  if (llt.info() != Eigen::Success) return MatrixXd();
  const MatrixXd C = llt.matrixL();
  if (!(C.diagonal().minCoeff() > 0.0)) return MatrixXd();
  const MatrixXd Ci = C.triangularView<Eigen::Lower>().solve(MatrixXd::Identity(M.rows(), M.cols()));
  return Ci.allFinite() ? MatrixXd(Ci.transpose()) : MatrixXd();
}

// blkdiag over blocks of the given sizes: T on the state blocks, I on the others (empty T: empty).
MatrixXd BlockCongruence(const std::vector<int>& sizes, const std::vector<bool>& state, const MatrixXd& T) {
  if (T.size() == 0) return MatrixXd();
  int total = 0;
  for (int s : sizes) total += s;
  MatrixXd S = MatrixXd::Identity(total, total);
  int off = 0;
  for (size_t b = 0; b < sizes.size(); ++b) {
    if (state[b] && sizes[b] > 0) S.block(off, off, sizes[b], sizes[b]) = T;
    off += sizes[b];
  }
  return S;
}
}  // namespace

bool HasDisturbanceBlock(const Plant& plant) { return plant.B1.size() > 0 && !plant.B1.isZero(0.0); }
bool HasOutputBlock(const Plant& plant) {
  return (plant.C1.size() > 0 && !plant.C1.isZero(0.0)) ||
         (plant.D12.size() > 0 && !plant.D12.isZero(0.0));
}

namespace {

using B = BoundedMatrix;

// Eq. (27), assembled with its rounding bound.
B Lmi27Bounded(const Plant& pl, const MatrixXd& K, double gamma, double tau, const MatrixMap& m) {
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  if (K.rows() != nu || K.cols() != n) throw std::invalid_argument("certificate: K must be m x n");
  const B P = Get(m, "P", n, n), X = Get(m, "X", n, n), Y = Get(m, "Y", n, n);
  const B Z = Get(m, "Z", n, n), Q = Get(m, "Q", n, n);
  const B A = pl.A, At = MatrixXd(pl.A.transpose());
  const B B2K = B(pl.B2) * B(K);
  Blocks b({n, n, p, n, q});
  b.Set(0, 0, Sym(At * P + P * A + tau * X + Y + Y.transpose() + Q));  // Eq. (27), (1,1)
  b.Set(0, 1, P * B2K - Y);                                            // (1,2)
  b.Set(0, 3, tau * (At * Z));                                         // (1,4)
  b.Set(1, 1, -Q);                                                     // (2,2)
  b.Set(1, 3, tau * (B2K.transpose() * Z));                            // (2,4)
  b.Set(3, 3, -(tau * Z));                                             // (4,4)
  if (p > 0) {
    const B B1 = pl.B1;
    b.Set(0, 2, P * B1);                                   // (1,3)
    b.Set(2, 2, -(gamma * gamma) * I(p));                  // (3,3): the radius of s·I covers fl(γ²)
    b.Set(2, 3, tau * (B1.transpose() * Z));               // (3,4)
  }
  if (q > 0) {
    b.Set(0, 4, B(MatrixXd(pl.C1.transpose())));                     // (1,5)
    b.Set(1, 4, (B(pl.D12) * B(K)).transpose());           // (2,5)
    b.Set(4, 4, -I(q));                                    // (5,5)
  }
  return b.G();
}

B Lmi19Bounded(const MatrixMap& m) {
  const auto it = m.find("X");
  if (it == m.end()) throw std::invalid_argument("certificate: matrix X is missing");
  const int n = static_cast<int>(it->second.rows());
  Blocks b({n, n});
  b.Set(0, 0, Sym(B(Get(m, "X", n, n))));
  b.Set(0, 1, B(Get(m, "Y", n, n)));
  b.Set(1, 1, Sym(B(Get(m, "Z", n, n))));
  return b.G();
}

B Lmi7Bounded(const Plant& pl, double gamma, double tau, const MatrixMap& m) {
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  const B L = Get(m, "L", n, n), V = Get(m, "V", nu, n), W = Get(m, "W", n, n);
  const B M = Get(m, "M", n, n), N = Get(m, "N", n, n), R = Get(m, "R", n, n);
  const B A = pl.A, At = MatrixXd(pl.A.transpose()), B2 = pl.B2, B2t = MatrixXd(pl.B2.transpose());
  Blocks b({n, n, p, n, q});
  b.Set(0, 0, Sym(L * At + A * L + tau * M + N + N.transpose() + W));  // Eq. (7), (1,1)
  b.Set(0, 1, B2 * V - N);                                             // (1,2)
  b.Set(0, 3, tau * (L * At));                                         // (1,4)
  b.Set(1, 1, -W);                                                     // (2,2)
  b.Set(1, 3, tau * (V.transpose() * B2t));                            // (2,4)
  b.Set(3, 3, -(tau * R));                                             // (4,4)
  if (p > 0) {
    b.Set(0, 2, B(pl.B1));                                 // (1,3)
    b.Set(2, 2, -(gamma * gamma) * I(p));                  // (3,3)
    b.Set(2, 3, tau * B(MatrixXd(pl.B1.transpose())));               // (3,4)
  }
  if (q > 0) {
    b.Set(0, 4, L * B(MatrixXd(pl.C1.transpose())));                 // (1,5)
    b.Set(1, 4, V.transpose() * B(MatrixXd(pl.D12.transpose())));    // (2,5)
    b.Set(4, 4, -I(q));                                    // (5,5)
  }
  return b.G();
}

B Lmi8Bounded(const MatrixMap& m) {
  const auto it = m.find("L");
  if (it == m.end()) throw std::invalid_argument("certificate: matrix L is missing");
  const int n = static_cast<int>(it->second.rows());
  const B L = Get(m, "L", n, n);
  Blocks b({n, n});
  b.Set(0, 0, Sym(B(Get(m, "M", n, n))));
  b.Set(0, 1, B(Get(m, "N", n, n)));
  b.Set(1, 1, Sym(L * SpdInverseEnclosure(B(Get(m, "R", n, n))) * L));  // Eq. (8), L R⁻¹ L
  return b.G();
}

B BrlLmiBounded(const Plant& pl, double gamma, const MatrixMap& m) {
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  const B L = Get(m, "L", n, n), V = Get(m, "V", nu, n);
  Blocks b({n, p, q});
  const B AL = B(pl.A) * L + B(pl.B2) * V;
  b.Set(0, 0, Sym(AL + AL.transpose()));
  if (p > 0) {
    b.Set(0, 1, B(pl.B1));
    b.Set(1, 1, -(gamma * gamma) * I(p));
  }
  if (q > 0) {
    b.Set(0, 2, (B(pl.C1) * L + B(pl.D12) * V).transpose());
    b.Set(2, 2, -I(q));
  }
  return b.G();
}

}  // namespace

MatrixXd AnalysisLmi27(const Plant& pl, const MatrixXd& K, double gamma, double tau, const MatrixMap& m) {
  return Lmi27Bounded(pl, K, gamma, tau, m).value();
}
MatrixXd FreeWeightingLmi19(const MatrixMap& m) { return Lmi19Bounded(m).value(); }
MatrixXd SynthesisLmi7(const Plant& pl, double gamma, double tau, const MatrixMap& m) { return Lmi7Bounded(pl, gamma, tau, m).value(); }
MatrixXd SynthesisLmi8(const MatrixMap& m) { return Lmi8Bounded(m).value(); }
MatrixXd BrlLmi(const Plant& pl, double gamma, const MatrixMap& m) { return BrlLmiBounded(pl, gamma, m).value(); }

void AddTheorem1LForm(const MatrixXd& K, MatrixMap* m) {
  const MatrixXd& P = m->at("P");
  const MatrixXd L = SpdInverse(P);
  (*m)["L"] = L;
  (*m)["V"] = K * L;
  (*m)["M"] = Sym(L * m->at("X") * L);
  (*m)["N"] = L * m->at("Y") * L;
  (*m)["W"] = Sym(L * m->at("Q") * L);
  (*m)["R"] = SpdInverse(m->at("Z"));
}

namespace {
CertificateReport Finish(std::vector<CertificateCheck> checks, double consistency,
                         const CertificateOptions& o, bool consistency_required) {
  CertificateReport r;
  r.checks = std::move(checks);
  r.gain_consistency = consistency;
  r.certified = true;
  std::string diagnostics;
  for (const auto& c : r.checks)
    if (!c.passed) {
      if (c.required) {
        r.certified = false;
        r.message += (r.message.empty() ? "failed: " : ", ") + c.name;
      } else {
        diagnostics += (diagnostics.empty() ? "" : ", ") + c.name;
      }
    }
  // A required check that failed only for the margin asked for: G is proven negative definite
  // (floating-point proof) but λ_max(D G D) is not below −eps. Said, with the thinnest margin.
  double thin = -1.0;
  bool only_thin = !r.certified;
  for (const auto& c : r.checks)
    if (c.required && !c.passed) {
      const bool is_thin = c.proven && c.max_eig_scaled < 0.0;
      only_thin = only_thin && is_thin;
      if (is_thin && (thin < 0.0 || -c.max_eig_scaled < thin)) thin = -c.max_eig_scaled;
    }
  if (only_thin && thin > 0.0) {
    char b[200];
    std::snprintf(b, sizeof b, " (proven negative definite, but the Jacobi-scaled margin %.3g is below eps %.3g)", thin,
                  o.eps_scaled);
    r.message += b;
  }
  if (std::isfinite(consistency) && !(consistency <= o.gain_consistency_tol)) {
    if (consistency_required) {
      r.certified = false;
      r.message += (r.message.empty() ? "" : "; ") + std::string("K differs from V L^-1");
    } else {
      diagnostics += (diagnostics.empty() ? "" : ", ") + std::string("K = V L^-1");
    }
  }
  if (!diagnostics.empty())
    r.message += (r.message.empty() ? "" : "; ") + ("diagnostics not verified (not part of the proof): " + diagnostics);
  return r;
}

// ‖K − V L⁻¹‖ / max(1, ‖K‖), measured in the Lyapunov coordinates of L (x = C x̃, L = C Cᵀ):
// ‖K C − V C⁻ᵀ‖ / max(1, ‖K C‖), the error of the gain K̃ = K C of the coordinates in which L̃ = I
// (certificate.h). Both sides are computed without L⁻¹, so the figure does not lose cond(L)
// digits when L spans many decades (a weakly controllable mode). In the state coordinates
// when L is not numerically positive definite.
double Consistency(const MatrixXd& K, const MatrixMap& m) {
  const MatrixXd& L = m.at("L");
  const MatrixXd& V = m.at("V");
  Eigen::LLT<MatrixXd> llt(Sym(L));
  if (llt.info() == Eigen::Success && K.cols() == L.rows() && V.rows() == K.rows()) {
    const MatrixXd C = llt.matrixL();
    const MatrixXd KC = K * C;
    // V C⁻ᵀ = (C⁻¹ Vᵀ)ᵀ by a triangular solve.
    const MatrixXd VCt = C.triangularView<Eigen::Lower>().solve(MatrixXd(V.transpose())).transpose();
    if (KC.allFinite() && VCt.allFinite()) return (KC - VCt).norm() / std::max(1.0, KC.norm());
  }
  const MatrixXd KL = V * SpdInverse(L);
  return (K - KL).norm() / std::max(1.0, K.norm());
}
}  // namespace

CertificateReport CheckTheorem1(const Plant& plant, const MatrixXd& K, double gamma, double tau,
                                const MatrixMap& m, const CertificateOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  ThrowIfInvalid(plant);
  if (!(tau > 0.0)) throw std::invalid_argument("CheckTheorem1: tau_bar_s must be > 0");
  const int n = plant.n();
  std::vector<CertificateCheck> c;
  // The Lyapunov coordinates of P (Tᵀ P T = I): S = T on the state blocks of (27) (x, x(t − τ)
  // and the Z row) and of (19), I on w and z.
  const MatrixXd T = o.lyapunov_coordinates ? CholeskyInverseTranspose(Get(m, "P", n, n)) : MatrixXd();
  const int p = HasDisturbanceBlock(plant) ? plant.p() : 0, q = HasOutputBlock(plant) ? plant.q() : 0;
  const MatrixXd S27 = BlockCongruence({n, n, p, n, q}, {true, true, false, true, false}, T);
  const MatrixXd S19 = BlockCongruence({n, n}, {true, true}, T);
  c.push_back(CheckNegativeDefiniteBounded("(7)", Lmi7Bounded(plant, gamma, tau, m), o));
  c.push_back(CheckNegativeDefiniteBounded("-(8)", -Lmi8Bounded(m), o));
  c.push_back(CheckNegativeDefiniteBounded("(27)", Lmi27Bounded(plant, K, gamma, tau, m), o, &S27));
  c.push_back(CheckNegativeDefiniteBounded("-(19)", -Lmi19Bounded(m), o, &S19));
  for (const char* name : {"P", "L", "R", "W", "Z", "Q"}) {
    const std::string nm(name);
    const bool proof = nm == "P" || nm == "Z" || nm == "Q";
    c.push_back(CheckNegativeDefiniteBounded("-" + nm, BoundedMatrix(MatrixXd(-Get(m, name, n, n))), o,
                                             proof ? &T : nullptr));
  }
  // The proof is (27), −(19), −P, −Z, −Q with K itself; the L-form is derived (see the header).
  for (auto& k : c)
    k.required = !(k.name == "(7)" || k.name == "-(8)" || k.name == "-L" || k.name == "-R" || k.name == "-W");
  return Finish(std::move(c), Consistency(K, m), o, false);
}

CertificateReport CheckBrl(const Plant& plant, const MatrixXd& K, double gamma, const MatrixMap& m,
                           const CertificateOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  ThrowIfInvalid(plant);
  std::vector<CertificateCheck> c;
  // The Lyapunov coordinates of L (x = T x̃, T⁻¹ L T⁻ᵀ = I): S = T⁻ᵀ on the state block.
  const int n = plant.n();
  const int p = HasDisturbanceBlock(plant) ? plant.p() : 0, q = HasOutputBlock(plant) ? plant.q() : 0;
  const MatrixXd& L = Get(m, "L", n, n);
  const MatrixXd Ti = o.lyapunov_coordinates ? CholeskyInverseTranspose(L) : MatrixXd();
  const MatrixXd S = BlockCongruence({n, p, q}, {true, false, false}, Ti);
  c.push_back(CheckNegativeDefiniteBounded("BRL", BrlLmiBounded(plant, gamma, m), o, &S));
  c.push_back(CheckNegativeDefiniteBounded("-L", BoundedMatrix(MatrixXd(-L)), o, &Ti));
  return Finish(std::move(c), Consistency(K, m), o, true);
}

}  // namespace tausynth::synth

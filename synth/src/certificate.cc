#include "tausynth/synth/certificate.h"

#include <cmath>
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

// Dense symmetric block assembly from upper blocks (i ≤ j), lower = transpose.
class Blocks {
 public:
  explicit Blocks(std::vector<int> sizes) : sizes_(std::move(sizes)), off_(sizes_.size() + 1, 0) {
    for (size_t b = 0; b < sizes_.size(); ++b) off_[b + 1] = off_[b] + sizes_[b];
    G_ = MatrixXd::Zero(off_.back(), off_.back());
  }
  void Set(int i, int j, const MatrixXd& B) {
    if (sizes_[i] == 0 || sizes_[j] == 0) return;
    G_.block(off_[i], off_[j], sizes_[i], sizes_[j]) = B;
    if (i != j) G_.block(off_[j], off_[i], sizes_[j], sizes_[i]) = B.transpose();
  }
  const MatrixXd& G() const { return G_; }

 private:
  std::vector<int> sizes_, off_;
  MatrixXd G_;
};

MatrixXd Sym(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// Inverse of a symmetric positive-definite matrix (falls back to LU if not PD).
MatrixXd SpdInverse(const MatrixXd& M) {
  const MatrixXd S = Sym(M);
  Eigen::LDLT<MatrixXd> ldlt(S);
  if (ldlt.info() == Eigen::Success) return Sym(ldlt.solve(MatrixXd::Identity(S.rows(), S.cols())));
  return Sym(S.fullPivLu().inverse());
}

}  // namespace

bool CertificateOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(eps_scaled > 0.0)) return fail("certificate.eps_scaled must be > 0");
  if (!(eps_floor >= 0.0)) return fail("certificate.eps_floor must be >= 0");
  if (!(gain_consistency_tol > 0.0)) return fail("certificate.gain_consistency_tol must be > 0");
  return true;
}

CertificateCheck CheckNegativeDefinite(const std::string& name, const MatrixXd& G_in,
                                       const CertificateOptions& options) {
  CertificateCheck c;
  c.name = name;
  c.size = static_cast<int>(G_in.rows());
  if (G_in.rows() != G_in.cols() || G_in.rows() == 0 || !G_in.allFinite()) {
    c.max_eig_raw = c.max_eig_relative = c.max_eig_scaled = std::numeric_limits<double>::infinity();
    c.passed = false;
    return c;
  }
  const MatrixXd G = Sym(G_in);
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(G, Eigen::EigenvaluesOnly);
  c.max_eig_raw = es.eigenvalues().maxCoeff();
  const double amax = G.cwiseAbs().maxCoeff();
  c.max_eig_relative = amax > 0.0 ? c.max_eig_raw / amax : c.max_eig_raw;
  Eigen::VectorXd d(G.rows());
  for (int i = 0; i < G.rows(); ++i) d[i] = std::abs(G(i, i)) > 0.0 ? 1.0 / std::sqrt(std::abs(G(i, i))) : 1.0;
  const MatrixXd DGD = d.asDiagonal() * G * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es2(Sym(DGD), Eigen::EigenvaluesOnly);
  c.max_eig_scaled = es2.eigenvalues().maxCoeff();
  c.passed = c.max_eig_scaled < -options.eps_scaled && c.max_eig_relative < -options.eps_floor;
  return c;
}

bool HasDisturbanceBlock(const Plant& plant) { return plant.B1.size() > 0 && !plant.B1.isZero(0.0); }
bool HasOutputBlock(const Plant& plant) {
  return (plant.C1.size() > 0 && !plant.C1.isZero(0.0)) ||
         (plant.D12.size() > 0 && !plant.D12.isZero(0.0));
}

MatrixXd Lmi27(const Plant& pl, const MatrixXd& K, double gamma, double tau, const MatrixMap& m) {
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  if (K.rows() != nu || K.cols() != n) throw std::invalid_argument("certificate: K must be m x n");
  const MatrixXd& P = Get(m, "P", n, n);
  const MatrixXd& X = Get(m, "X", n, n);
  const MatrixXd& Y = Get(m, "Y", n, n);
  const MatrixXd& Z = Get(m, "Z", n, n);
  const MatrixXd& Q = Get(m, "Q", n, n);
  const MatrixXd& A = pl.A;
  const MatrixXd B2K = pl.B2 * K;
  Blocks b({n, n, p, n, q});
  b.Set(0, 0, Sym(A.transpose() * P + P * A + tau * X + Y + Y.transpose() + Q));  // Eq. (27), (1,1)
  b.Set(0, 1, P * B2K - Y);                                                       // (1,2)
  b.Set(0, 3, tau * A.transpose() * Z);                                           // (1,4)
  b.Set(1, 1, -Q);                                                                // (2,2)
  b.Set(1, 3, tau * B2K.transpose() * Z);                                         // (2,4)
  b.Set(3, 3, -tau * Z);                                                          // (4,4)
  if (p > 0) {
    b.Set(0, 2, P * pl.B1);                                     // (1,3)
    b.Set(2, 2, -gamma * gamma * MatrixXd::Identity(p, p));     // (3,3)
    b.Set(2, 3, tau * pl.B1.transpose() * Z);                   // (3,4)
  }
  if (q > 0) {
    b.Set(0, 4, pl.C1.transpose());                             // (1,5)
    b.Set(1, 4, (pl.D12 * K).transpose());                      // (2,5)
    b.Set(4, 4, -MatrixXd::Identity(q, q));                     // (5,5)
  }
  return b.G();
}

MatrixXd Lmi19(const MatrixMap& m) {
  const auto it = m.find("X");
  if (it == m.end()) throw std::invalid_argument("certificate: matrix X is missing");
  const int n = static_cast<int>(it->second.rows());
  Blocks b({n, n});
  b.Set(0, 0, Sym(Get(m, "X", n, n)));
  b.Set(0, 1, Get(m, "Y", n, n));
  b.Set(1, 1, Sym(Get(m, "Z", n, n)));
  return b.G();
}

MatrixXd Lmi7(const Plant& pl, double gamma, double tau, const MatrixMap& m) {
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  const MatrixXd& L = Get(m, "L", n, n);
  const MatrixXd& V = Get(m, "V", nu, n);
  const MatrixXd& W = Get(m, "W", n, n);
  const MatrixXd& M = Get(m, "M", n, n);
  const MatrixXd& N = Get(m, "N", n, n);
  const MatrixXd& R = Get(m, "R", n, n);
  const MatrixXd& A = pl.A;
  Blocks b({n, n, p, n, q});
  b.Set(0, 0, Sym(L * A.transpose() + A * L + tau * M + N + N.transpose() + W));  // Eq. (7), (1,1)
  b.Set(0, 1, pl.B2 * V - N);                                                     // (1,2)
  b.Set(0, 3, tau * L * A.transpose());                                           // (1,4)
  b.Set(1, 1, -W);                                                                // (2,2)
  b.Set(1, 3, tau * V.transpose() * pl.B2.transpose());                           // (2,4)
  b.Set(3, 3, -tau * R);                                                          // (4,4)
  if (p > 0) {
    b.Set(0, 2, pl.B1);                                          // (1,3)
    b.Set(2, 2, -gamma * gamma * MatrixXd::Identity(p, p));      // (3,3)
    b.Set(2, 3, tau * pl.B1.transpose());                        // (3,4)
  }
  if (q > 0) {
    b.Set(0, 4, L * pl.C1.transpose());                          // (1,5)
    b.Set(1, 4, V.transpose() * pl.D12.transpose());             // (2,5)
    b.Set(4, 4, -MatrixXd::Identity(q, q));                      // (5,5)
  }
  return b.G();
}

MatrixXd Lmi8(const MatrixMap& m) {
  const auto it = m.find("L");
  if (it == m.end()) throw std::invalid_argument("certificate: matrix L is missing");
  const int n = static_cast<int>(it->second.rows());
  const MatrixXd& L = Get(m, "L", n, n);
  const MatrixXd& R = Get(m, "R", n, n);
  Blocks b({n, n});
  b.Set(0, 0, Sym(Get(m, "M", n, n)));
  b.Set(0, 1, Get(m, "N", n, n));
  b.Set(1, 1, Sym(L * SpdInverse(R) * L));  // Eq. (8), L R⁻¹ L
  return b.G();
}

MatrixXd BrlLmi(const Plant& pl, double gamma, const MatrixMap& m) {
  const int n = pl.n(), nu = pl.m();
  const int p = HasDisturbanceBlock(pl) ? pl.p() : 0;
  const int q = HasOutputBlock(pl) ? pl.q() : 0;
  const MatrixXd& L = Get(m, "L", n, n);
  const MatrixXd& V = Get(m, "V", nu, n);
  Blocks b({n, p, q});
  const MatrixXd AL = pl.A * L + pl.B2 * V;
  b.Set(0, 0, Sym(AL + AL.transpose()));
  if (p > 0) {
    b.Set(0, 1, pl.B1);
    b.Set(1, 1, -gamma * gamma * MatrixXd::Identity(p, p));
  }
  if (q > 0) {
    b.Set(0, 2, (pl.C1 * L + pl.D12 * V).transpose());
    b.Set(2, 2, -MatrixXd::Identity(q, q));
  }
  return b.G();
}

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
                         const CertificateOptions& o) {
  CertificateReport r;
  r.checks = std::move(checks);
  r.gain_consistency = consistency;
  r.certified = true;
  for (const auto& c : r.checks)
    if (!c.passed) {
      r.certified = false;
      r.message += (r.message.empty() ? "failed: " : ", ") + c.name;
    }
  if (std::isfinite(consistency) && !(consistency <= o.gain_consistency_tol)) {
    r.certified = false;
    r.message += (r.message.empty() ? "" : "; ") + std::string("K differs from V L^-1");
  }
  return r;
}

double Consistency(const MatrixXd& K, const MatrixMap& m) {
  const MatrixXd& L = m.at("L");
  const MatrixXd& V = m.at("V");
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
  c.push_back(CheckNegativeDefinite("(7)", Lmi7(plant, gamma, tau, m), o));
  c.push_back(CheckNegativeDefinite("-(8)", -Lmi8(m), o));
  c.push_back(CheckNegativeDefinite("(27)", Lmi27(plant, K, gamma, tau, m), o));
  c.push_back(CheckNegativeDefinite("-(19)", -Lmi19(m), o));
  for (const char* name : {"P", "L", "R", "W", "Z", "Q"})
    c.push_back(CheckNegativeDefinite(std::string("-") + name, -Get(m, name, n, n), o));
  return Finish(std::move(c), Consistency(K, m), o);
}

CertificateReport CheckBrl(const Plant& plant, const MatrixXd& K, double gamma, const MatrixMap& m,
                           const CertificateOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  ThrowIfInvalid(plant);
  std::vector<CertificateCheck> c;
  c.push_back(CheckNegativeDefinite("BRL", BrlLmi(plant, gamma, m), o));
  c.push_back(CheckNegativeDefinite("-L", -Get(m, "L", plant.n(), plant.n()), o));
  return Finish(std::move(c), Consistency(K, m), o);
}

}  // namespace tausynth::synth

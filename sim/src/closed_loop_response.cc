#include "tausynth/sim/closed_loop_response.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "tausynth/sim/spectra.h"

namespace tausynth::sim {

namespace {

using Cd = std::complex<double>;

// 1/z without a complex division: z scaled by |Re| + |Im| first, so |z|² neither overflows nor
// underflows.
Cd Reciprocal(Cd z) {
  const double s = std::abs(z.real()) + std::abs(z.imag());
  const double a = z.real() / s, b = z.imag() / s;
  const double d = (a * a + b * b) * s;
  return Cd(a / d, -b / d);
}

// z·w by the textbook formula (no NaN recovery: a non-finite entry stays non-finite).
inline Cd Mul(Cd z, Cd w) {
  return Cd(z.real() * w.real() - z.imag() * w.imag(), z.real() * w.imag() + z.imag() * w.real());
}

// Solves M X = X in place (M n x n is overwritten by its LU factors), partial pivoting on
// |Re| + |Im|. A zero pivot gives non-finite entries (jω a characteristic root).
void SolveInPlace(Eigen::MatrixXcd* Mp, Eigen::MatrixXcd* Xp) {
  Eigen::MatrixXcd& M = *Mp;
  Eigen::MatrixXcd& X = *Xp;
  const int n = static_cast<int>(M.rows()), p = static_cast<int>(X.cols());
  auto score = [](Cd z) { return std::abs(z.real()) + std::abs(z.imag()); };
  for (int k = 0; k < n; ++k) {
    int r = k;
    double best = score(M(k, k));
    for (int i = k + 1; i < n; ++i)
      if (const double s = score(M(i, k)); s > best) {
        best = s;
        r = i;
      }
    if (r != k) {
      M.row(k).swap(M.row(r));
      X.row(k).swap(X.row(r));
    }
    const Cd inv = Reciprocal(M(k, k));
    M(k, k) = inv;  // kept inverted for the back substitution
    for (int i = k + 1; i < n; ++i) {
      const Cd l = Mul(M(i, k), inv);
      if (l == Cd(0.0, 0.0)) continue;
      for (int j = k + 1; j < n; ++j) M(i, j) -= Mul(l, M(k, j));
      for (int j = 0; j < p; ++j) X(i, j) -= Mul(l, X(k, j));
    }
  }
  for (int j = 0; j < p; ++j)
    for (int i = n - 1; i >= 0; --i) {
      Cd s = X(i, j);
      for (int c = i + 1; c < n; ++c) s -= Mul(M(i, c), X(c, j));
      X(i, j) = Mul(s, M(i, i));
    }
}

}  // namespace

FrequencyResponse::FrequencyResponse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& B,
                                     const Eigen::MatrixXd& C, const Eigen::MatrixXd& Cdl, const Eigen::MatrixXd& E,
                                     double tau_s) {
  Init(A, Ad, B, C, Cdl, E, tau_s);
}

FrequencyResponse::FrequencyResponse(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K,
                                     double tau_s) {
  if (K.rows() != g.m() || K.cols() != g.n() || out.D.cols() != g.m())
    throw std::invalid_argument("FrequencyResponse: K must be m x n");
  Init(g.A, g.B2 * K, g.B1, out.C, out.D * K, out.E, tau_s);
}

void FrequencyResponse::Init(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& C, const Eigen::MatrixXd& Cdl, const Eigen::MatrixXd& E,
                             double tau_s) {
  const auto n = A.rows();
  if (A.cols() != n || Ad.rows() != n || Ad.cols() != n || B.rows() != n || C.cols() != n || Cdl.rows() != C.rows() ||
      Cdl.cols() != n || E.rows() != C.rows() || E.cols() != B.cols())
    throw std::invalid_argument("FrequencyResponse: inconsistent shapes");
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s)) throw std::invalid_argument("FrequencyResponse: tau_s must be finite and >= 0");
  A_ = A;
  Ad_ = Ad;
  B_ = B;
  C_ = C;
  Cd_ = Cdl;
  E_ = E;
  tau_ = tau_s;
  M_.resize(n, n);
  X_.resize(n, B.cols());
  Cw_.resize(C.rows(), n);
  H_.resize(C.rows(), B.cols());
}

const Eigen::MatrixXcd& FrequencyResponse::At(double omega) {
  // e^{−jωτ} = c − j s.
  const double c = tau_ > 0.0 ? std::cos(omega * tau_) : 1.0, s = tau_ > 0.0 ? std::sin(omega * tau_) : 0.0;
  const auto n = A_.rows();
  // M = jωI − A − Ad e^{−jωτ}.
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      M_(i, j) = Cd(-A_(i, j) - c * Ad_(i, j), s * Ad_(i, j) + (i == j ? omega : 0.0));
  X_ = B_.cast<Cd>();
  SolveInPlace(&M_, &X_);
  // H = (C + Cd e^{−jωτ}) X + E.
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < C_.rows(); ++i) Cw_(i, j) = Cd(C_(i, j) + c * Cd_(i, j), -s * Cd_(i, j));
  for (Eigen::Index j = 0; j < H_.cols(); ++j)
    for (Eigen::Index i = 0; i < H_.rows(); ++i) {
      Cd h(E_(i, j), 0.0);
      for (Eigen::Index k = 0; k < n; ++k) h += Mul(Cw_(i, k), X_(k, j));
      H_(i, j) = h;
    }
  return H_;
}

double FrequencyResponse::Gain(double omega) { return SigmaMax(At(omega)); }

double SigmaMax(const Eigen::MatrixXcd& H) {
  if (H.size() == 0) return 0.0;
  if (H.rows() == 1 || H.cols() == 1) return H.norm();  // a vector: its 2-norm
  return SingularValues(H)(0);
}

Eigen::MatrixXcd ClosedLoopResponse(const DelayedPlant& g, const PlantOutputs& out,
                                    const Eigen::MatrixXd& K, double tau_s, double omega) {
  if (K.rows() != g.m() || K.cols() != g.n())
    throw std::invalid_argument("ClosedLoopResponse: K must be m x n");
  FrequencyResponse f(g, out, K, tau_s);
  return f.At(omega);
}

Eigen::MatrixXcd OpenLoopResponse(const DelayedPlant& g, const PlantOutputs& out, double omega) {
  const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(g.n(), g.n());
  FrequencyResponse f(g.A, Z, g.B1, out.C, Eigen::MatrixXd::Zero(out.q(), g.n()), out.E, 0.0);
  return f.At(omega);
}

}  // namespace tausynth::sim

#include "tausynth/sim/characteristic_roots.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"
#include "tausynth/roads/pi.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::sim {
namespace {

using Cd = std::complex<double>;
using roads::kPi;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double SpectralNorm(const Eigen::MatrixXd& M) {
  return SingularValues(M)(0);
}

// Chebyshev differentiation matrix on the N + 1 points x_j = cos(jπ/N) (x_0 = 1, x_N = −1);
// the diagonal is minus the off-diagonal row sum, which keeps D·1 = 0 exact in floating point.
Eigen::MatrixXd ChebyshevDifferentiation(int N, Eigen::VectorXd* nodes) {
  Eigen::VectorXd x(N + 1);
  for (int j = 0; j <= N; ++j) x(j) = std::cos(kPi * j / N);
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(N + 1, N + 1);
  for (int i = 0; i <= N; ++i) {
    const double ci = (i == 0 || i == N) ? 2.0 : 1.0;
    for (int j = 0; j <= N; ++j) {
      if (i == j) continue;
      const double cj = (j == 0 || j == N) ? 2.0 : 1.0;
      const double sign = ((i + j) % 2 == 0) ? 1.0 : -1.0;
      D(i, j) = (ci / cj) * sign / (x(i) - x(j));
    }
    D(i, i) = -D.row(i).sum();
  }
  *nodes = x;
  return D;
}

double SigmaMin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tau, Cd s) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<Cd>() - B.cast<Cd>() * std::exp(-s * tau);
  return SingularValues(M)(n - 1);
}

}  // namespace

std::string ToString(CharacteristicRootsTermination t) {
  switch (t) {
    case CharacteristicRootsTermination::kNotRun: return "not_run";
    case CharacteristicRootsTermination::kSuccess: return "success";
    case CharacteristicRootsTermination::kNotPolished: return "not_polished";
  }
  return "unknown";
}

CharacteristicRootsTermination CharacteristicRootsTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s,
                               {CharacteristicRootsTermination::kNotRun,
                                CharacteristicRootsTermination::kSuccess,
                                CharacteristicRootsTermination::kNotPolished},
                               ToString, "CharacteristicRootsTermination");
}

bool CharacteristicRootsOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (collocation_degree != 0 && collocation_degree < 4) return fail("collocation_degree must be 0 (auto) or >= 4");
  if (max_roots < 1) return fail("max_roots must be >= 1");
  if (newton_max_iterations < 1) return fail("newton_max_iterations must be >= 1");
  if (!(newton_tolerance > 0 && newton_tolerance <= 1e-4)) return fail("newton_tolerance must be in (0, 1e-4]");
  if (!(residual_tolerance > 0 && residual_tolerance < 1)) return fail("residual_tolerance must be in (0, 1)");
  return true;
}

std::string CharacteristicRootsSummary::BriefReport() const {
  std::ostringstream s;
  s << "CharacteristicRoots: " << ToString(termination) << ", N " << collocation_degree << ", candidates "
    << candidates << ", unpolished " << unpolished << ", Newton iterations " << newton_iterations << ", "
    << wall_s * 1e3 << " ms";
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

std::string CharacteristicRootsSummary::FullReport() const { return BriefReport() + "\n"; }

bool CharacteristicRootsSummary::IsUsable() const {
  return termination == CharacteristicRootsTermination::kSuccess;
}

Cd PolishCharacteristicRoot(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tau, Cd s, int max_it,
                            double step_tol, bool* converged, int* iterations) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXcd Ac = A.cast<Cd>(), Bc = B.cast<Cd>();
  const Eigen::MatrixXcd I = Eigen::MatrixXcd::Identity(n, n);
  const double scale = SpectralNorm(A) + SpectralNorm(B);
  *converged = false;
  int it = 0;
  for (; it < max_it; ++it) {
    const Cd e = std::exp(-s * tau);
    const Eigen::MatrixXcd M = s * I - Ac - Bc * e;
    const Eigen::MatrixXcd Mp = I + tau * e * Bc;  // dM/ds
    // Newton on Δ = det M: Δ'/Δ = tr(M⁻¹ M'). Partial pivoting on purpose: near a root M is
    // nearly singular and M⁻¹M' is huge, which is exactly what makes the step small; a
    // rank-revealing solver would instead zero the null direction and return a wrong step.
    const Cd t = M.partialPivLu().solve(Mp).trace();
    if (!std::isfinite(t.real()) || !std::isfinite(t.imag())) {
      *converged = true;  // M singular to working precision: s is a root
      ++it;
      break;
    }
    if (t == Cd(0.0)) break;
    const Cd step = 1.0 / t;
    s -= step;
    if (!std::isfinite(s.real()) || !std::isfinite(s.imag())) break;
    if (std::abs(step) <= step_tol * (std::abs(s) + scale)) {
      *converged = true;
      ++it;
      break;
    }
  }
  if (iterations) *iterations = it;
  return s;
}

CharacteristicRootsResult RightmostRoots(const DelayedPlant& g, const Eigen::MatrixXd& K, double tau,
                                         const CharacteristicRootsOptions& o) {
  const double t0 = Now();
  std::string why;
  if (!g.IsValid(&why)) throw std::invalid_argument("RightmostRoots: plant: " + why);
  if (K.rows() != g.m() || K.cols() != g.n()) throw std::invalid_argument("RightmostRoots: K must be m x n");
  if (!K.allFinite()) throw std::invalid_argument("RightmostRoots: K has a non-finite entry");
  if (!(std::isfinite(tau) && tau >= 0)) throw std::invalid_argument("RightmostRoots: tau_s must be finite and >= 0");
  if (!o.IsValid(&why)) throw std::invalid_argument("CharacteristicRootsOptions: " + why);

  CharacteristicRootsResult res;
  CharacteristicRootsSummary& sum = res.summary;
  const int n = g.n();
  const Eigen::MatrixXd B = g.B2 * K;
  const double norm_scale = SpectralNorm(g.A) + SpectralNorm(B);
  const double floor = std::max(norm_scale, 1e-300);

  std::vector<CharacteristicRoot> roots;
  if (tau == 0.0) {
    const Eigen::VectorXcd mu =
        Eigenvalues(Eigen::MatrixXcd((g.A + B).cast<Cd>()));
    for (int i = 0; i < mu.size(); ++i)
      roots.push_back({mu(i), SigmaMin(g.A, B, 0.0, mu(i)) / (std::abs(mu(i)) + floor), 0});
    sum.candidates = n;
  } else {
    // Spectral scale of the near-axis roots: a root s with Re s ≈ 0 is an eigenvalue of
    // A + zB2K with |z| = 1, so its modulus is at most the largest spectral radius on the circle.
    double R = 0.0;
    for (int k = 0; k < 16; ++k) {
      const Cd z = std::polar(1.0, 2.0 * kPi * k / 16);
      const Eigen::VectorXcd mu =
          Eigenvalues(Eigen::MatrixXcd(g.A.cast<Cd>() + z * B.cast<Cd>()));
      for (int i = 0; i < mu.size(); ++i) R = std::max(R, std::abs(mu(i)));
    }
    R = std::max(R, 1e-12 * floor);
    int N = o.collocation_degree;
    if (N == 0) N = std::clamp(static_cast<int>(std::ceil(1.5 * R * tau)) + 16, 16, 200);
    sum.collocation_degree = N;

    // Collocation of the generator on θ_j = τ (x_j − 1)/2: rows j ≥ 1 differentiate
    // (d/dθ = (2/τ) d/dx); row 0 is the splicing condition φ'(0) = A φ(0) + B2K φ(−τ).
    Eigen::VectorXd x;
    const Eigen::MatrixXd D = ChebyshevDifferentiation(N, &x);
    const int sz = n * (N + 1);
    Eigen::MatrixXd AN = Eigen::MatrixXd::Zero(sz, sz);
    AN.block(0, 0, n, n) = g.A;
    AN.block(0, N * n, n, n) += B;
    for (int i = 1; i <= N; ++i)
      for (int j = 0; j <= N; ++j)
        AN.block(i * n, j * n, n, n).diagonal().setConstant(2.0 / tau * D(i, j));
    const Eigen::VectorXcd ev = Eigenvalues(AN);
    std::vector<Cd> cand(ev.data(), ev.data() + ev.size());
    std::sort(cand.begin(), cand.end(), [](Cd a, Cd b) { return a.real() > b.real(); });
    const int ncand = std::min<int>(static_cast<int>(cand.size()), 2 * o.max_roots + 4);
    sum.candidates = ncand;
    bool rightmost_failed = false;
    for (int c = 0; c < ncand; ++c) {
      bool ok = false;
      int it = 0;
      const Cd s = PolishCharacteristicRoot(g.A, B, tau, cand[c], o.newton_max_iterations, o.newton_tolerance, &ok,
                                            &it);
      sum.newton_iterations += it;
      const double r = ok ? SigmaMin(g.A, B, tau, s) / (std::abs(s) + floor) : 1.0;
      if (ok && r <= o.residual_tolerance) {
        roots.push_back({s, r, it});
      } else {
        ++sum.unpolished;
        if (c == 0) rightmost_failed = true;
      }
    }
    // A rightmost candidate that fails Newton is only harmless if a polished root lies to its right
    // (it was a discretisation artefact); otherwise the abscissa is uncertain.
    if (rightmost_failed) {
      double best = -std::numeric_limits<double>::infinity();
      for (const auto& r : roots) best = std::max(best, r.s.real());
      if (best < cand[0].real() - 1e-6 * (std::abs(cand[0]) + R)) {
        sum.termination = CharacteristicRootsTermination::kNotPolished;
        sum.message = "the rightmost discretised eigenvalue did not converge under Newton";
      }
    }
  }

  // Distinct roots, rightmost first. Two candidates may polish to the same root.
  std::sort(roots.begin(), roots.end(), [](const auto& a, const auto& b) { return a.s.real() > b.s.real(); });
  for (const auto& r : roots) {
    bool dup = false;
    for (const auto& q : res.roots)
      if (std::abs(q.s - r.s) <= 1e-8 * (std::abs(r.s) + floor)) dup = true;
    if (!dup) res.roots.push_back(r);
  }
  if (static_cast<int>(res.roots.size()) > o.max_roots) {
    // Keep a conjugate pair together rather than cut it in half.
    std::size_t keep = o.max_roots;
    const Cd last = res.roots[keep - 1].s;
    if (last.imag() != 0.0 && std::abs(res.roots[keep].s - std::conj(last)) <= 1e-8 * (std::abs(last) + floor)) ++keep;
    res.roots.resize(keep);
  }
  res.spectral_abscissa = res.roots.empty() ? -std::numeric_limits<double>::infinity() : res.roots[0].s.real();
  if (sum.termination == CharacteristicRootsTermination::kNotRun) sum.termination = CharacteristicRootsTermination::kSuccess;
  sum.wall_s = Now() - t0;
  return res;
}

}  // namespace tausynth::sim

#include "tausynth/sim/delay_margin.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"
#include "tausynth/roads/pi.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::sim {
namespace {

using Cd = std::complex<double>;
using roads::kTwoPi;

double Now() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

double SpectralNorm(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  return SingularValues(M)(0);
}

void CheckInputs(const DelayedPlant& plant, const Eigen::MatrixXd& K, const char* who) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument(std::string(who) + ": plant: " + why);
  if (K.rows() != plant.m() || K.cols() != plant.n())
    throw std::invalid_argument(std::string(who) + ": K must be m x n (" + std::to_string(plant.m()) + "x" +
                                std::to_string(plant.n()) + "), is " + std::to_string(K.rows()) + "x" +
                                std::to_string(K.cols()));
  if (!K.allFinite()) throw std::invalid_argument(std::string(who) + ": K has a non-finite entry");
}

// G(jω) = K (jωI − A)⁻¹ B2, m x m.
Eigen::MatrixXcd LoopMatrix(const DelayedPlant& g, const Eigen::MatrixXd& K, double omega) {
  const Eigen::MatrixXcd M = Cd(0.0, omega) * Eigen::MatrixXcd::Identity(g.n(), g.n()) - g.A.cast<Cd>();
  return K.cast<Cd>() * M.partialPivLu().solve(g.B2.cast<Cd>());
}

Eigen::VectorXcd EigenvaluesOf(const Eigen::MatrixXcd& G) {
  if (G.rows() == 1) return G.col(0);
  return Eigenvalues(G);
}

// The m eigenvalues of G(jω) from the pencil B2K v = λ (jωI − A) v instead of from G itself.
// Where jωI − A is nearly singular (integrator chains at low ω) G has entries of size 1/ω^n and
// the eigenvalues of G near |λ| = 1 carry an absolute error of ε‖G‖: the sweep then sees
// spurious unit-modulus crossings. QZ on the pencil is backward stable in (B2K, jωI − A), whose
// sizes are moderate, so the eigenvalues near the unit circle stay accurate. Eigen has no complex
// QZ: the pencil is realified (C ↦ [Re C, −Im C; Im C, Re C]), which doubles every eigenvalue into
// λ and conj(λ). The moduli are what the sweep needs; which of λ, conj(λ) is the loop eigenvalue
// is decided later by the characteristic-matrix residual (ResolveCrossingPhase). A pencil
// eigenvalue at infinity (jω an eigenvalue of A) is returned as a huge modulus, never a crossing.
Eigen::VectorXcd PencilLoopEigenvalues(const Eigen::MatrixXd& A, const Eigen::MatrixXd& BK, int m, double omega) {
  const int n = static_cast<int>(A.rows());
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2 * n, 2 * n), Q = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  P.topLeftCorner(n, n) = BK;
  P.bottomRightCorner(n, n) = BK;
  Q.topLeftCorner(n, n) = -A;
  Q.bottomRightCorner(n, n) = -A;
  Q.topRightCorner(n, n).diagonal().setConstant(-omega);
  Q.bottomLeftCorner(n, n).diagonal().setConstant(omega);
  const PencilEigenvalues ges = GeneralizedEigenvalues(P, Q);
  const Eigen::VectorXcd& alpha = ges.alphas;
  const Eigen::VectorXd& beta = ges.betas;
  std::vector<Cd> all;
  for (int i = 0; i < alpha.size(); ++i) {
    const double b = std::abs(beta(i)), a = std::abs(alpha(i));
    all.push_back(b <= 1e-300 || !(a / b < 1e300) ? Cd(1e300, 0.0) : alpha(i) / beta(i));
  }
  // Largest moduli first: the 2m nonzero eigenvalues come in (λ, conj λ) pairs, the 2(n − m)
  // others are the null space of B2K (zero). One of each pair is kept.
  std::sort(all.begin(), all.end(), [](Cd x, Cd y) { return std::abs(x) > std::abs(y); });
  Eigen::VectorXcd lam(m);
  for (int i = 0; i < m; ++i) lam(i) = all[2 * i];
  return lam;
}

// Moduli of the eigenvalues of G(jω), sorted ascending: each sorted modulus is a continuous
// function of ω even where eigenvalue branches swap, so sign changes of (modulus_i − 1) can be
// bracketed and polished one index at a time.
std::vector<double> SortedModuli(const Eigen::VectorXcd& lam) {
  std::vector<double> r(lam.size());
  for (int i = 0; i < lam.size(); ++i) r[i] = std::abs(lam(i));
  std::sort(r.begin(), r.end());
  return r;
}

// Safeguarded secant / bisection (Brent-Dekker style) for a bracketed root of f on [a, b].
double BracketedRoot(const std::function<double(double)>& f, double a, double b, double fa, double fb,
                     double rel_tol, int max_iter = 200) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  double c = a, fc = fa, d = b - a, e = d;
  for (int it = 0; it < max_iter; ++it) {
    if ((fb > 0) == (fc > 0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b; b = c; c = a;
      fa = fb; fb = fc; fc = fa;
    }
    const double tol = 2.0 * rel_tol * std::abs(b) + 1e-300;
    const double mid = 0.5 * (c - b);
    if (std::abs(mid) <= tol || fb == 0.0) return b;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      // Inverse quadratic interpolation, or secant when only two points are distinct.
      double p, q, r;
      const double s = fb / fa;
      if (a == c) {
        p = 2.0 * mid * s;
        q = 1.0 - s;
      } else {
        q = fa / fc;
        r = fb / fc;
        p = s * (2.0 * mid * q * (q - r) - (b - a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0) q = -q; else p = -p;
      if (2.0 * p < std::min(3.0 * mid * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = mid;
        e = d;
      }
    } else {
      d = mid;
      e = d;
    }
    a = b;
    fa = fb;
    b += (std::abs(d) > tol) ? d : (mid > 0 ? tol : -tol);
    fb = f(b);
  }
  return b;
}

// Golden-section minimisation of f over [a, b]; returns the minimiser, *fmin its value.
double GoldenMin(const std::function<double(double)>& f, double a, double b, int iters, double* fmin) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < iters; ++i) {
    if (f1 < f2) {
      b = x2; x2 = x1; f2 = f1;
      x1 = b - r * (b - a); f1 = f(x1);
    } else {
      a = x1; x1 = x2; f1 = f2;
      x2 = a + r * (b - a); f2 = f(x2);
    }
  }
  if (f1 < f2) { *fmin = f1; return x1; }
  *fmin = f2;
  return x2;
}

// Re ds/dτ at a simple root s = jω of det(M(s, τ)), M = sI − A − B e^{−sτ}, from the left and
// right null vectors w, v of M: ds/dτ = −(wᴴ M_τ v)/(wᴴ M_s v), M_s = I + τ B e^{−sτ},
// M_τ = s B e^{−sτ} (implicit differentiation of Δ(s(τ), τ) = 0).
Cd DsDtau(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double omega, double tau) {
  const int n = static_cast<int>(A.rows());
  const Cd s(0.0, omega);
  const Cd e = std::exp(-s * tau);
  const Eigen::MatrixXcd Be = B.cast<Cd>() * e;
  const Eigen::MatrixXcd M = s * Eigen::MatrixXcd::Identity(n, n) - A.cast<Cd>() - Be;
  const ComplexSvd svd = FullSvd(M);
  const Eigen::VectorXcd v = svd.V.col(n - 1);
  const Eigen::VectorXcd w = svd.U.col(n - 1);
  const Cd num = w.dot(s * Be * v);  // dot() conjugates the first argument: wᴴ (·)
  const Cd den = w.dot(v + tau * (Be * v));
  return -num / den;
}

struct RawCrossing {
  double omega = 0.0;
  Cd lambda;
  int slope_sign = 0;  // sign of d(|λ| − 1)/dω at the root (0 = unknown)
  double residual = 0.0;  // CrossingResidual at (ω, z = 1/λ)
};

// σ_min(jωI − A − z B2K) / (ω + ‖A‖ + ‖B2K‖) with |z| = 1: zero exactly when s = jω is a root of
// the characteristic equation det(sI − A − B2K e^{−sτ}) = 0 at the delays with e^{−jωτ} = z.
double CrossingResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& BK, double scale, double omega, Cd z) {
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXcd M =
      Cd(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) - A.cast<Cd>() - (z / std::abs(z)) * BK.cast<Cd>();
  return SingularValues(M)(n - 1) / (omega + scale);
}

// A sweep crossing is a unit-modulus eigenvalue λ of G(jω), so z = e^{−jωτ} = 1/λ = conj(λ) on
// the circle. The pencil evaluation gives λ only up to conjugation: keep whichever of λ, conj(λ)
// makes jω a characteristic root, with its residual.
void ResolveCrossingPhase(const Eigen::MatrixXd& A, const Eigen::MatrixXd& BK, double scale, RawCrossing* rc) {
  const double r = CrossingResidual(A, BK, scale, rc->omega, std::conj(rc->lambda));
  const double rc_conj = CrossingResidual(A, BK, scale, rc->omega, rc->lambda);
  if (rc_conj < r) {
    rc->lambda = std::conj(rc->lambda);
    rc->residual = rc_conj;
  } else {
    rc->residual = r;
  }
}

// ---------------------------------------------------------------- frequency sweep
std::vector<RawCrossing> SweepCrossings(const DelayedPlant& g, const Eigen::MatrixXd& K,
                                        const Eigen::VectorXcd& modes, double lo, double hi,
                                        const DelayMarginOptions& o, DelayMarginSummary* sum) {
  const int m = g.m();
  int evals = 0;
  const Eigen::MatrixXd BK = g.B2 * K;
  auto direct = [&](double w) {
    const Eigen::MatrixXcd G = LoopMatrix(g, K, w);
    // With two inputs or more, the eigenvalues of G lose ε‖G‖ absolutely; once that could move
    // |λ| − 1 by more than 1e-10, take them from the pencil instead (see PencilLoopEigenvalues).
    if (m > 1 && m <= g.n() && !(std::numeric_limits<double>::epsilon() * G.norm() <= 1e-10)) {
      ++sum->pencil_evaluations;
      return PencilLoopEigenvalues(g.A, BK, m, w);
    }
    return EigenvaluesOf(G);
  };
  auto eval = [&](double w) {
    ++evals;
    Eigen::VectorXcd lam = direct(w);
    if (!lam.allFinite()) {  // jω is a pole of G (A has an imaginary eigenvalue): step aside
      ++evals;
      lam = direct(w * (1.0 + 1e-9));
    }
    return lam;
  };
  auto modulus_minus_one = [&](double w, int i) {
    const Eigen::VectorXcd lam = eval(w);
    if (!lam.allFinite()) return std::numeric_limits<double>::infinity();
    return SortedModuli(lam)[i] - 1.0;
  };

  // Base log grid, densified around every mode: a lightly damped mode of A makes |λ| swing
  // within a relative band of a few damping ratios around its natural frequency.
  std::vector<double> grid;
  grid.reserve(o.grid_points + 2 * o.points_per_mode * modes.size());
  const double llo = std::log(lo), lhi = std::log(hi);
  for (int i = 0; i < o.grid_points; ++i) grid.push_back(std::exp(llo + (lhi - llo) * i / (o.grid_points - 1)));
  for (int i = 0; i < modes.size(); ++i) {
    const double mag = std::abs(modes(i));
    if (mag == 0.0) continue;
    const double zeta = std::abs(modes(i).real()) / mag;
    const double r = std::min(0.5, std::max(1e-4, 10.0 * zeta));
    for (double c : {mag, std::abs(modes(i).imag())}) {
      if (c <= lo || c >= hi || o.points_per_mode == 0) continue;
      const double a = std::log(c / (1.0 + r)), b = std::log(c * (1.0 + r));
      for (int j = 0; j < o.points_per_mode; ++j) {
        const double w = std::exp(a + (b - a) * j / std::max(1, o.points_per_mode - 1));
        if (w > lo && w < hi) grid.push_back(w);
      }
    }
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end(), [](double x, double y) { return std::abs(x - y) <= 1e-14 * y; }),
             grid.end());
  sum->grid_points = static_cast<int>(grid.size());

  const int N = static_cast<int>(grid.size());
  std::vector<std::vector<double>> f(m, std::vector<double>(N));
  for (int j = 0; j < N; ++j) {
    const Eigen::VectorXcd lam = eval(grid[j]);
    const std::vector<double> r = lam.allFinite() ? SortedModuli(lam) : std::vector<double>(m, 1e300);
    for (int i = 0; i < m; ++i) f[i][j] = r[i] - 1.0;
  }

  struct Bracket { int i; double a, b, fa, fb; };
  std::vector<Bracket> brackets;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j + 1 < N; ++j) {
      if ((f[i][j] < 0) != (f[i][j + 1] < 0)) brackets.push_back({i, grid[j], grid[j + 1], f[i][j], f[i][j + 1]});
    }
    // A pair of crossings between two grid points leaves no sign change; look at every local
    // minimum of |modulus − 1| that is not next to a sign change and push it towards zero.
    for (int j = 1; j + 1 < N; ++j) {
      const double fj = f[i][j];
      if (!(std::abs(fj) <= std::abs(f[i][j - 1]) && std::abs(fj) <= std::abs(f[i][j + 1]))) continue;
      if ((f[i][j - 1] < 0) != (fj < 0) || (f[i][j + 1] < 0) != (fj < 0)) continue;
      if (std::abs(fj) > 0.2) continue;
      const double sgn = fj < 0 ? -1.0 : 1.0;
      double fmin = 0.0;
      auto h = [&](double lw) {
        const double v = modulus_minus_one(std::exp(lw), i);
        return std::isfinite(v) ? sgn * v : std::numeric_limits<double>::infinity();  // a pole is never a dip
      };
      const double lw = GoldenMin(h, std::log(grid[j - 1]), std::log(grid[j + 1]), 80, &fmin);
      if (fmin < 0) {
        const double w = std::exp(lw), fw = sgn * fmin;
        brackets.push_back({i, grid[j - 1], w, f[i][j - 1], fw});
        brackets.push_back({i, w, grid[j + 1], fw, f[i][j + 1]});
      }
    }
  }
  sum->brackets = static_cast<int>(brackets.size());

  std::vector<RawCrossing> out;
  for (const Bracket& br : brackets) {
    if (!std::isfinite(br.fa) || !std::isfinite(br.fb)) continue;
    auto h = [&](double w) { return modulus_minus_one(w, br.i); };
    const double w = BracketedRoot(h, br.a, br.b, br.fa, br.fb, o.omega_tolerance);
    const Eigen::VectorXcd lam = eval(w);
    int best = 0;
    for (int k = 1; k < lam.size(); ++k)
      if (std::abs(std::abs(lam(k)) - 1.0) < std::abs(std::abs(lam(best)) - 1.0)) best = k;
    RawCrossing rc;
    rc.omega = w;
    rc.lambda = lam(best);
    rc.slope_sign = (br.fb > br.fa) ? 1 : -1;
    out.push_back(rc);
  }
  sum->loop_evaluations = evals;
  return out;
}

// ---------------------------------------------------------------- Kronecker (exact)
// With z = e^{−jωτ} on the unit circle, det(jωI − A − zB) = 0 and its conjugate
// det(−jωI − A − z⁻¹B) = 0 say that A + zB and A + z⁻¹B have eigenvalues jω and −jω, so
// their Kronecker sum is singular. Multiplied by z this is the quadratic eigenvalue problem
// (z² B⊗I + z (A⊗I + I⊗A) + I⊗B) u = 0 of size n², solved by a 2n² companion linearisation.
std::vector<RawCrossing> KroneckerCrossings(const DelayedPlant& g, const Eigen::MatrixXd& K, double scale,
                                            const DelayMarginOptions& o, DelayMarginSummary* sum) {
  const int n = g.n();
  const int n2 = n * n;
  const Eigen::MatrixXd B = g.B2 * K;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  auto kron = [&](const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
    Eigen::MatrixXd R(n2, n2);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) R.block(i * n, j * n, n, n) = X(i, j) * Y;
    return R;
  };
  const Eigen::MatrixXd M2 = kron(B, I), M1 = kron(g.A, I) + kron(I, g.A), M0 = kron(I, B);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(2 * n2, 2 * n2), R = Eigen::MatrixXd::Zero(2 * n2, 2 * n2);
  L.block(0, n2, n2, n2).setIdentity();
  L.block(n2, 0, n2, n2) = -M0;
  L.block(n2, n2, n2, n2) = -M1;
  R.block(0, 0, n2, n2).setIdentity();
  R.block(n2, n2, n2, n2) = M2;
  const PencilEigenvalues ges = GeneralizedEigenvalues(L, R);
  const Eigen::VectorXcd& alpha = ges.alphas;
  const Eigen::VectorXd& beta = ges.betas;

  std::vector<RawCrossing> out;
  for (int i = 0; i < alpha.size(); ++i) {
    if (std::abs(beta(i)) <= 1e-12 * std::abs(alpha(i))) continue;  // infinite eigenvalue (B2K singular)
    const Cd z = alpha(i) / beta(i);
    if (std::abs(std::abs(z) - 1.0) > o.unit_circle_tolerance) continue;
    const Cd zu = z / std::abs(z);
    // Keep z only if A + zB really has an eigenvalue on the axis (the Kronecker sum also
    // vanishes for two different eigenvalues μ_i + conj(μ_j) = 0).
    const Eigen::VectorXcd mu = Eigenvalues(Eigen::MatrixXcd(g.A.cast<Cd>() + zu * B.cast<Cd>()));
    int best = -1;
    for (int k = 0; k < mu.size(); ++k)
      if (best < 0 || std::abs(mu(k).real()) < std::abs(mu(best).real())) best = k;
    if (best < 0 || std::abs(mu(best).real()) > 1e-6 * scale) continue;
    const double w = mu(best).imag();
    if (w <= 1e-9 * scale) continue;  // ω = 0 is reported separately; ω < 0 appears as its conjugate
    RawCrossing rc;
    rc.omega = w;
    rc.lambda = std::conj(zu);  // z λ = 1 with |z| = 1
    out.push_back(rc);
  }
  sum->grid_points = 0;
  sum->loop_evaluations = 0;
  sum->brackets = static_cast<int>(out.size());
  return out;
}

}  // namespace

// ---------------------------------------------------------------- enums
std::string ToString(CrossingMethod m) {
  switch (m) {
    case CrossingMethod::kFrequencySweep: return "frequency_sweep";
    case CrossingMethod::kKronecker: return "kronecker";
  }
  return "unknown";
}

CrossingMethod CrossingMethodFromString(const std::string& s) {
  return roads::EnumFromString(
      s, {CrossingMethod::kFrequencySweep, CrossingMethod::kKronecker}, ToString, "CrossingMethod");
}

std::string ToString(DelayMarginTermination t) {
  switch (t) {
    case DelayMarginTermination::kNotRun: return "not_run";
    case DelayMarginTermination::kSuccess: return "success";
    case DelayMarginTermination::kZeroFrequencyRoot: return "zero_frequency_root";
    case DelayMarginTermination::kInconsistent: return "inconsistent";
    case DelayMarginTermination::kTooManyCrossings: return "too_many_crossings";
  }
  return "unknown";
}

DelayMarginTermination DelayMarginTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s,
                               {DelayMarginTermination::kNotRun, DelayMarginTermination::kSuccess,
                                DelayMarginTermination::kZeroFrequencyRoot,
                                DelayMarginTermination::kInconsistent,
                                DelayMarginTermination::kTooManyCrossings},
                               ToString, "DelayMarginTermination");
}

// ---------------------------------------------------------------- options / summary
bool DelayMarginOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(std::isfinite(tau_max_s) && tau_max_s > 0)) return fail("tau_max_s must be finite and > 0");
  if (grid_points < 50) return fail("grid_points must be >= 50");
  if (points_per_mode < 0) return fail("points_per_mode must be >= 0");
  if (!(std::isfinite(omega_min_rad_s) && omega_min_rad_s >= 0)) return fail("omega_min_rad_s must be finite and >= 0");
  if (!(std::isfinite(omega_max_rad_s) && omega_max_rad_s >= 0)) return fail("omega_max_rad_s must be finite and >= 0");
  if (omega_min_rad_s > 0 && omega_max_rad_s > 0 && omega_min_rad_s >= omega_max_rad_s)
    return fail("omega_min_rad_s must be < omega_max_rad_s");
  if (!(omega_tolerance > 0 && omega_tolerance <= 1e-3)) return fail("omega_tolerance must be in (0, 1e-3]");
  if (!(unit_circle_tolerance > 0 && unit_circle_tolerance < 0.1))
    return fail("unit_circle_tolerance must be in (0, 0.1)");
  if (!(axis_tolerance > 0 && std::isfinite(axis_tolerance))) return fail("axis_tolerance must be finite and > 0");
  if (!(crossing_residual_tolerance > 0 && crossing_residual_tolerance < 1))
    return fail("crossing_residual_tolerance must be in (0, 1)");
  if (max_crossings < 1) return fail("max_crossings must be >= 1");
  return true;
}

std::string DelayMarginSummary::BriefReport() const {
  std::ostringstream s;
  s << "DelayMargin(" << ToString(method) << "): " << ToString(termination) << ", grid " << grid_points
    << ", loop evaluations " << loop_evaluations << " (pencil " << pencil_evaluations << "), brackets " << brackets
    << ", rejected " << rejected_crossings << ", " << wall_s * 1e3 << " ms";
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

std::string DelayMarginSummary::FullReport() const {
  std::ostringstream s;
  s << BriefReport() << "\n  omega range searched: [" << omega_min_rad_s << ", " << omega_max_rad_s << "] rad/s\n";
  if (rejected_crossings > 0)
    s << "  " << rejected_crossings << " apparent crossing(s) rejected as not characteristic roots (largest residual "
      << largest_rejected_residual << ")\n";
  return s.str();
}

bool DelayMarginSummary::IsUsable() const {
  return termination == DelayMarginTermination::kSuccess ||
         termination == DelayMarginTermination::kZeroFrequencyRoot;
}

// ---------------------------------------------------------------- result queries
int DelayMarginResult::UnstableRootsAt(double tau_s) const {
  int count = unstable_roots_at_zero;
  for (const DelayCrossing& c : crossings) {
    if (c.tau_s >= tau_s) break;
    // A crossing at τ = 0 exactly is a marginal pair of A + B2K: not in the count at τ = 0,
    // it joins the count only if it moves right.
    if (c.tau_s == 0.0 && c.direction < 0) continue;
    count += 2 * c.direction;
  }
  return count;
}

bool DelayMarginResult::IsStableAt(double tau_s) const {
  // Endpoints are crossing delays (roots on the axis), except 0 when stable there and tau_max_s,
  // which only closes the range examined.
  for (const auto& iv : stable_intervals_s) {
    const bool above_lo = tau_s > iv[0] || (tau_s == 0.0 && iv[0] == 0.0 && stable_at_zero);
    const bool below_hi = tau_s < iv[1] || (tau_s == iv[1] && iv[1] == tau_max_s);
    if (above_lo && below_hi) return true;
  }
  return false;
}

Eigen::VectorXcd LoopEigenvalues(const DelayedPlant& plant, const Eigen::MatrixXd& K, double omega_rad_s) {
  CheckInputs(plant, K, "LoopEigenvalues");
  return EigenvaluesOf(LoopMatrix(plant, K, omega_rad_s));
}

// ---------------------------------------------------------------- main entry
DelayMarginResult ComputeDelayMargin(const DelayedPlant& g, const Eigen::MatrixXd& K,
                                     const DelayMarginOptions& o) {
  const double t0 = Now();
  CheckInputs(g, K, "ComputeDelayMargin");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("DelayMarginOptions: " + why);

  DelayMarginResult res;
  res.tau_max_s = o.tau_max_s;
  DelayMarginSummary& sum = res.summary;
  sum.method = o.method;

  const int n = g.n();
  const Eigen::MatrixXd BK = g.B2 * K;
  const Eigen::MatrixXd Acl = g.A + BK;
  // Rate scale of the loop, 1/s: every tolerance on eigenvalues is relative to it.
  const double scale = std::max(SpectralNorm(g.A) + SpectralNorm(BK), 1e-300);

  // τ = 0: the eigenvalues of A + B2K.
  const Eigen::VectorXcd mu_cl = Eigenvalues(Eigen::MatrixXcd(Acl.cast<Cd>()));
  const Eigen::VectorXcd mu_a = Eigenvalues(Eigen::MatrixXcd(g.A.cast<Cd>()));
  for (int i = 0; i < n; ++i) {
    const double re = mu_cl(i).real();
    if (re > o.axis_tolerance * scale) ++res.unstable_roots_at_zero;
    else if (re >= -o.axis_tolerance * scale) res.marginal_at_zero = true;
    if (std::abs(mu_cl(i)) <= o.axis_tolerance * scale) res.zero_frequency_root = true;
  }
  res.stable_at_zero = res.unstable_roots_at_zero == 0 && !res.marginal_at_zero;

  // ω range. For ω > ‖A‖, ‖(jωI − A)⁻¹‖ ≤ 1/(ω − ‖A‖), so σ_max(G) < 1 beyond ‖A‖ + ‖K‖‖B2‖:
  // no crossing can lie above that bound.
  double hi = o.omega_max_rad_s > 0 ? o.omega_max_rad_s
                                    : 1.05 * (SpectralNorm(g.A) + SpectralNorm(K) * SpectralNorm(g.B2));
  double smallest = std::numeric_limits<double>::infinity();
  Eigen::VectorXcd modes(2 * n);
  modes << mu_a, mu_cl;
  for (int i = 0; i < modes.size(); ++i)
    if (std::abs(modes(i)) > 1e-12 * scale) smallest = std::min(smallest, std::abs(modes(i)));
  if (!std::isfinite(smallest)) smallest = hi;
  double lo = o.omega_min_rad_s > 0 ? o.omega_min_rad_s : 1e-6 * std::min(smallest, hi);
  if (!(hi > lo)) hi = 10.0 * lo;
  sum.omega_min_rad_s = lo;
  sum.omega_max_rad_s = hi;

  std::vector<RawCrossing> raw = o.method == CrossingMethod::kKronecker
                                     ? KroneckerCrossings(g, K, scale, o, &sum)
                                     : SweepCrossings(g, K, modes, lo, hi, o, &sum);
  if (o.method == CrossingMethod::kFrequencySweep) {
    // Accept a sign change of |λ| − 1 only where jω is a characteristic root: a unit-modulus
    // eigenvalue that the loop matrix only appears to have (rounding where jωI − A is nearly
    // singular) is not a crossing, and would otherwise give a delay margin of 0.
    std::vector<RawCrossing> kept;
    for (RawCrossing r : raw) {
      ResolveCrossingPhase(g.A, BK, scale, &r);
      if (r.residual <= o.crossing_residual_tolerance) {
        kept.push_back(r);
      } else {
        ++sum.rejected_crossings;
        sum.largest_rejected_residual = std::max(sum.largest_rejected_residual, r.residual);
      }
    }
    raw.swap(kept);
  }

  // Distinct frequencies (a root may be polished from two brackets).
  std::sort(raw.begin(), raw.end(), [](const RawCrossing& a, const RawCrossing& b) { return a.omega < b.omega; });
  std::vector<RawCrossing> uniq;
  for (const RawCrossing& r : raw) {
    if (!uniq.empty() && std::abs(r.omega - uniq.back().omega) <= 1e-9 * r.omega) continue;
    uniq.push_back(r);
  }

  int total = 0;
  bool too_many = false;
  double margin = std::numeric_limits<double>::infinity();
  for (const RawCrossing& r : uniq) {
    double theta = std::arg(r.lambda);  // ωτ = arg λ + 2πk
    if (theta < 0) theta += kTwoPi;
    if (theta >= kTwoPi - 1e-12) theta = 0.0;  // arg λ = 0⁻ is a crossing at τ = 0, not at 2π/ω
    // Direction: the sign of Re ds/dτ does not depend on k (it is the sign of −d ln|λ|/dω), so
    // it is taken at τ_0; the bracket slope is the fallback where the null vectors degenerate.
    const Cd d0 = DsDtau(g.A, BK, r.omega, theta / r.omega);
    int dir = d0.real() > 0 ? 1 : (d0.real() < 0 ? -1 : 0);
    if (dir == 0 || !std::isfinite(d0.real())) dir = r.slope_sign > 0 ? -1 : 1;
    res.crossing_frequencies_rad_s.push_back(r.omega);
    res.crossing_eigenvalues.push_back(r.lambda);
    res.crossing_directions.push_back(dir);
    if (dir > 0) margin = std::min(margin, theta / r.omega);
    for (int k = 0;; ++k) {
      const double tau = (theta + kTwoPi * k) / r.omega;
      if (tau > o.tau_max_s) break;
      if (total >= o.max_crossings) { too_many = true; break; }
      DelayCrossing c;
      c.omega_rad_s = r.omega;
      c.tau_s = tau;
      c.k = k;
      c.phase_rad = theta;
      c.loop_eigenvalue = r.lambda;
      c.re_ds_dtau = (k == 0) ? d0.real() : DsDtau(g.A, BK, r.omega, tau).real();
      c.direction = dir;
      c.residual = r.residual;
      res.crossings.push_back(c);
      ++total;
    }
  }
  std::sort(res.crossings.begin(), res.crossings.end(),
            [](const DelayCrossing& a, const DelayCrossing& b) { return a.tau_s < b.tau_s; });

  res.delay_margin_s = res.stable_at_zero ? margin : 0.0;

  if (res.zero_frequency_root) {
    sum.termination = DelayMarginTermination::kZeroFrequencyRoot;
    sum.message = "det(A + B2K) = 0: s = 0 is a characteristic root for every delay";
    res.delay_margin_s = 0.0;
    res.stable_at_zero = false;
  } else {
    // Sweep τ upward: ±2 unstable roots per crossing.
    int count = res.unstable_roots_at_zero;
    bool inconsistent = false;
    double start = count == 0 ? 0.0 : -1.0;
    std::size_t i = 0;
    while (i < res.crossings.size()) {
      const double tau = res.crossings[i].tau_s;
      int delta = 0;
      for (; i < res.crossings.size() && res.crossings[i].tau_s <= tau * (1.0 + 1e-12) + 1e-300; ++i) {
        const DelayCrossing& c = res.crossings[i];
        if (c.tau_s == 0.0 && c.direction < 0) continue;  // a marginal pair leaving to the left
        delta += 2 * c.direction;
      }
      const int before = count;
      count += delta;
      if (count < 0) {
        inconsistent = true;
        count = 0;
      }
      if (before == 0 && count > 0 && start >= 0) {
        if (tau > start) res.stable_intervals_s.push_back({start, tau});
        start = -1.0;
      } else if (before > 0 && count == 0) {
        start = tau;
      } else if (before == 0 && count == 0 && start < 0) {
        start = tau;  // marginal at τ = 0, moving left
      }
    }
    if (start >= 0 && count == 0 && o.tau_max_s > start) res.stable_intervals_s.push_back({start, o.tau_max_s});
    if (inconsistent) {
      sum.termination = DelayMarginTermination::kInconsistent;
      sum.message = "the count of unstable roots went negative: a crossing was missed or misclassified";
    } else if (too_many) {
      // A fast loop (high gain: crossings every 2π/ω, ω ~ ‖B2 K‖) has more crossings in
      // [0, tau_max_s] than can be listed. The margin above is complete (every frequency's first
      // destabilising crossing was seen); the range is then narrowed to a few margins, where the
      // crossings fit, so that the intervals are exact on the range reported (tau_max_s).
      const double narrowed = 4.0 * margin;
      if (res.stable_at_zero && std::isfinite(margin) && margin > 0.0 && narrowed < o.tau_max_s) {
        DelayMarginOptions o2 = o;
        o2.tau_max_s = narrowed;
        DelayMarginResult r2 = ComputeDelayMargin(g, K, o2);
        if (r2.summary.IsUsable()) {
          r2.summary.message = "tau_max_s narrowed from " + std::to_string(o.tau_max_s) + " s to 4 x the margin: more than " +
                               std::to_string(o.max_crossings) + " crossings in the range asked for" +
                               (r2.summary.message.empty() ? "" : "; " + r2.summary.message);
          r2.summary.wall_s = Now() - t0;
          return r2;
        }
      }
      sum.termination = DelayMarginTermination::kTooManyCrossings;
      sum.message = "more than max_crossings crossings in [0, tau_max_s]; stability intervals truncated";
    } else {
      sum.termination = DelayMarginTermination::kSuccess;
    }
  }
  sum.wall_s = Now() - t0;
  return res;
}

}  // namespace tausynth::sim

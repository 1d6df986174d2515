#include "tausynth/sim/hinf_norm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

#include "tausynth/roads/enum_string.h"
#include "tausynth/roads/pi.h"
#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/spectra.h"

namespace tausynth::sim {
namespace {

using Cd = std::complex<double>;
using roads::kPi;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double SigmaMaxReal(const Eigen::MatrixXd& H) {
  if (H.size() == 0) return 0.0;
  if (H.rows() == 1 || H.cols() == 1) return H.norm();
  return SingularValues(H)(0);
}

void CheckInputs(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K, double tau,
                 const char* who) {
  std::string why;
  if (!g.IsValid(&why)) throw std::invalid_argument(std::string(who) + ": plant: " + why);
  if (!out.IsValid(g, &why)) throw std::invalid_argument(std::string(who) + ": out: " + why);
  if (K.rows() != g.m() || K.cols() != g.n()) throw std::invalid_argument(std::string(who) + ": K must be m x n");
  if (!K.allFinite()) throw std::invalid_argument(std::string(who) + ": K has a non-finite entry");
  if (!(std::isfinite(tau) && tau >= 0)) throw std::invalid_argument(std::string(who) + ": tau_s must be finite and >= 0");
}

// σ_max(H(0)): the delay does not act at DC, so this is (C + DK)(−A − B2K)⁻¹B1 + E.
double DcGain(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K) {
  const Eigen::MatrixXd Acl = g.A + g.B2 * K;
  const Eigen::MatrixXd X = (-Acl).partialPivLu().solve(g.B1);
  return SigmaMaxReal((out.C + out.D * K) * X + out.E);
}

// Golden-section maximisation of f on [a, b].
double GoldenMax(const std::function<double(double)>& f, double a, double b, double rel_tol, double* fmax,
                 int* evals) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = f(x1), f2 = f(x2);
  *evals += 2;
  for (int i = 0; i < 200 && (b - a) > rel_tol * std::max(std::abs(a), std::abs(b)); ++i) {
    if (f1 > f2) {
      b = x2; x2 = x1; f2 = f1;
      x1 = b - r * (b - a); f1 = f(x1);
    } else {
      a = x1; x1 = x2; f1 = f2;
      x2 = a + r * (b - a); f2 = f(x2);
    }
    ++*evals;
  }
  if (f1 > f2) { *fmax = f1; return x1; }
  *fmax = f2;
  return x2;
}

Eigen::VectorXcd Eig(const Eigen::MatrixXd& M) {
  return Eigenvalues(Eigen::MatrixXcd(M.cast<Cd>()));
}

// A diagonal similarity x = D x̃ (powers of two, exact) that balances the realization (A, B, C):
// each state's column norm (in A and C) against its row norm (in A and B), Osborne's iteration.
// The Hamiltonian of a badly scaled loop has a norm far above its eigenvalues' scale; balanced,
// its axis test is as sharp as the eigenvalues allow. The transfer function is unchanged.
void Balance(Eigen::MatrixXd* A, Eigen::MatrixXd* B, Eigen::MatrixXd* C) {
  const int n = static_cast<int>(A->rows());
  for (int sweep = 0; sweep < 40; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const double c = std::sqrt(A->col(i).squaredNorm() - (*A)(i, i) * (*A)(i, i) + C->col(i).squaredNorm());
      const double r = std::sqrt(A->row(i).squaredNorm() - (*A)(i, i) * (*A)(i, i) + B->row(i).squaredNorm());
      if (!(c > 0) || !(r > 0)) continue;
      const double f = std::exp2(std::round(0.5 * std::log2(r / c)));
      if (f == 1.0) continue;
      A->col(i) *= f;
      C->col(i) *= f;
      A->row(i) /= f;
      B->row(i) /= f;
      changed = true;
    }
    if (!changed) return;
  }
}

// The imaginary-axis eigenvalues jω (ω >= 0, sorted, into *omegas) of the Hamiltonian of the
// delay-free loop (A, B, C, E) at level γ > σ_max(E): γ is a singular value of H(jω) exactly at
// those ω. With R = γ²I − EᵀE > 0 and F = A + B R⁻¹ Eᵀ C:
//   Hγ = [F, B R⁻¹ Bᵀ; −Cᵀ (I + E R⁻¹ Eᵀ) C, −Fᵀ].
// An eigenvalue counts as imaginary if |Re λ| <= axis_tolerance · ‖Hγ‖_F. Returns !omegas.empty().
bool HamiltonianAxisFrequencies(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
                                const Eigen::MatrixXd& E, double gamma, double axis_tolerance,
                                std::vector<double>* omegas) {
  const int n = static_cast<int>(A.rows()), p = static_cast<int>(B.cols());
  const Eigen::MatrixXd R = gamma * gamma * Eigen::MatrixXd::Identity(p, p) - E.transpose() * E;
  const Eigen::LLT<Eigen::MatrixXd> llt(R);
  const Eigen::MatrixXd RiEt = llt.solve(E.transpose());
  const Eigen::MatrixXd RiBt = llt.solve(B.transpose());
  const Eigen::MatrixXd F = A + B * RiEt * C;
  Eigen::MatrixXd H(2 * n, 2 * n);
  H << F, B * RiBt, -C.transpose() * (Eigen::MatrixXd::Identity(E.rows(), E.rows()) + E * RiEt) * C, -F.transpose();
  const double tol = axis_tolerance * H.norm();
  const Eigen::VectorXcd ev = Eigenvalues(H);
  omegas->clear();
  for (int i = 0; i < ev.size(); ++i)
    if (std::abs(ev(i).real()) <= tol) omegas->push_back(std::abs(ev(i).imag()));
  std::sort(omegas->begin(), omegas->end());
  return !omegas->empty();
}

// At τ = 0, the norm from a lower bound `best` attained at `best_w` (the sweep's), by the
// Hamiltonian level-set iteration (Bruinsma and Steinbuch) on the balanced realization: at
// γ = best (1 + 1e-10) the
// imaginary eigenvalues of Hγ bound the intervals of ω where σ_max > γ; the gain at their
// midpoints is the next lower bound. Stops when Hγ has none (then best <= norm <= γ: relative
// accuracy 1e-10 whatever peak the sweep missed) or when no midpoint improves the bound.
void LevelSetRefine(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K,
                    const std::function<double(double)>& gain, double high_frequency_gain, double* best,
                    double* best_w) {
  Eigen::MatrixXd A = g.A + g.B2 * K, B = g.B1, C = out.C + out.D * K;
  Balance(&A, &B, &C);
  std::vector<double> w;
  for (int it = 0; it < 60; ++it) {
    const double level = *best * (1.0 + 1e-10);
    if (!(level > high_frequency_gain * (1.0 + 1e-12)) || !std::isfinite(level)) return;
    // A loose axis test: a false candidate costs one evaluation, a missed crossing would cost
    // accuracy. Every ω inside an interval where σ_max > level lies between two crossings, so a
    // midpoint of consecutive candidates there exceeds the bound.
    if (!HamiltonianAxisFrequencies(A, B, C, out.E, level, 1e-6, &w)) return;
    w.insert(w.begin(), 0.0);
    double top = -1.0, top_w = 0.0;
    for (std::size_t i = 0; i + 1 < w.size(); ++i) {
      const double m = 0.5 * (w[i] + w[i + 1]);
      if (!(m > 0)) continue;
      const double f = gain(m);
      if (f > top) {
        top = f;
        top_w = m;
      }
    }
    if (!(top > *best)) return;  // the eigenvalues bracket nothing above the bound: it is the norm
    *best = top;
    *best_w = top_w;
  }
}

}  // namespace

std::string ToString(HinfNormTermination t) {
  switch (t) {
    case HinfNormTermination::kNotRun: return "not_run";
    case HinfNormTermination::kSuccess: return "success";
    case HinfNormTermination::kUnstable: return "unstable";
    case HinfNormTermination::kStabilityUnknown: return "stability_unknown";
    case HinfNormTermination::kNotConverged: return "not_converged";
  }
  return "unknown";
}

HinfNormTermination HinfNormTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s,
                               {HinfNormTermination::kNotRun, HinfNormTermination::kSuccess,
                                HinfNormTermination::kUnstable, HinfNormTermination::kStabilityUnknown,
                                HinfNormTermination::kNotConverged},
                               ToString, "HinfNormTermination");
}

bool HinfNormOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (grid_points < 50) return fail("grid_points must be >= 50");
  if (points_per_mode < 0) return fail("points_per_mode must be >= 0");
  if (!(std::isfinite(omega_min_rad_s) && omega_min_rad_s >= 0)) return fail("omega_min_rad_s must be finite and >= 0");
  if (!(std::isfinite(omega_max_rad_s) && omega_max_rad_s >= 0)) return fail("omega_max_rad_s must be finite and >= 0");
  if (omega_min_rad_s > 0 && omega_max_rad_s > 0 && omega_min_rad_s >= omega_max_rad_s)
    return fail("omega_min_rad_s must be < omega_max_rad_s");
  if (points_per_delay_period < 2) return fail("points_per_delay_period must be >= 2");
  if (max_linear_points < 0) return fail("max_linear_points must be >= 0");
  if (!(refine_tolerance > 0 && refine_tolerance <= 1e-3)) return fail("refine_tolerance must be in (0, 1e-3]");
  std::string w;
  if (!roots.IsValid(&w)) return fail("roots." + w);
  if (!margin.IsValid(&w)) return fail("margin." + w);
  return true;
}

bool HamiltonianHinfOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(relative_tolerance > 0 && relative_tolerance < 0.1)) return fail("relative_tolerance must be in (0, 0.1)");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(axis_tolerance > 0 && axis_tolerance < 1e-2)) return fail("axis_tolerance must be in (0, 1e-2)");
  return true;
}

std::string HinfNormSummary::BriefReport() const {
  std::ostringstream s;
  s << "HinfNorm: " << ToString(termination) << ", grid " << grid_points << ", evaluations " << evaluations
    << ", refined maxima " << refined_maxima << ", iterations " << iterations << ", " << wall_s * 1e3 << " ms";
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

std::string HinfNormSummary::FullReport() const { return BriefReport() + "\n"; }

bool HinfNormSummary::IsUsable() const {
  return termination == HinfNormTermination::kSuccess || termination == HinfNormTermination::kUnstable;
}

double ClosedLoopGain(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K, double tau,
                      double omega) {
  if (omega == 0.0) return DcGain(g, out, K);
  return FrequencyResponse(g, out, K, tau).Gain(omega);
}

HinfNormResult DelayedHinfNormAssumingStable(const DelayedPlant& g, const PlantOutputs& out,
                                             const Eigen::MatrixXd& K, double tau, const HinfNormOptions& o,
                                             const std::vector<double>& hints) {
  const double t0 = Now();
  CheckInputs(g, out, K, tau, "DelayedHinfNorm");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("HinfNormOptions: " + why);

  HinfNormResult res;
  res.tau_s = tau;
  res.stable = true;
  HinfNormSummary& sum = res.summary;
  int evals = 0;
  FrequencyResponse response(g, out, K, tau);
  auto gain = [&](double w) {
    ++evals;
    return response.Gain(w);
  };

  // Mode magnitudes set the band: resonances sit near them, and beyond 10³ times the largest
  // the response has settled to its ω → ∞ limit E (the state response decays like 1/ω).
  const Eigen::VectorXcd ma = Eig(g.A), mc = Eig(g.A + g.B2 * K);
  std::vector<Cd> modes(ma.data(), ma.data() + ma.size());
  modes.insert(modes.end(), mc.data(), mc.data() + mc.size());
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (Cd m : modes) {
    if (std::abs(m) > 0) smallest = std::min(smallest, std::abs(m));
    largest = std::max(largest, std::abs(m));
  }
  for (double h : hints) {
    if (h > 0 && std::isfinite(h)) {
      smallest = std::min(smallest, h);
      largest = std::max(largest, h);
    }
  }
  if (largest == 0.0) largest = smallest = 1.0;
  const double lo = o.omega_min_rad_s > 0 ? o.omega_min_rad_s : 1e-4 * smallest;
  const double hi = o.omega_max_rad_s > 0 ? o.omega_max_rad_s : 1e3 * largest;

  std::vector<double> grid;
  const double llo = std::log(lo), lhi = std::log(hi);
  for (int i = 0; i < o.grid_points; ++i) grid.push_back(std::exp(llo + (lhi - llo) * i / (o.grid_points - 1)));
  auto around = [&](double c, double r) {
    if (!(c > 0) || o.points_per_mode == 0) return;
    const double a = std::log(c / (1.0 + r)), b = std::log(c * (1.0 + r));
    for (int j = 0; j < o.points_per_mode; ++j)
      grid.push_back(std::exp(a + (b - a) * j / std::max(1, o.points_per_mode - 1)));
  };
  for (Cd m : modes) {
    const double mag = std::abs(m);
    if (mag == 0) continue;
    const double r = std::min(0.5, std::max(1e-4, 10.0 * std::abs(m.real()) / mag));
    around(mag, r);
    around(std::abs(m.imag()), r);
  }
  for (double h : hints) around(h, 0.05);
  // The e^{−jωτ} ripple: period 2π/τ in ω.
  if (tau > 0) {
    const double top = std::min(hi, 20.0 * largest);
    const double step = 2.0 * kPi / (tau * o.points_per_delay_period);
    const int nl = std::min(o.max_linear_points, static_cast<int>(top / step));
    for (int i = 1; i <= nl; ++i) grid.push_back(i * step);
  }
  std::sort(grid.begin(), grid.end());
  // Points closer than 1e-9 relative are one point: σ_max differs between them by rounding only,
  // and such a pair can make a false local maximum whose bracket is that pair, in which the
  // golden section cannot reach the true peak beside it.
  grid.erase(std::unique(grid.begin(), grid.end(), [](double a, double b) { return b - a <= 1e-9 * std::abs(b); }),
             grid.end());
  grid.erase(std::remove_if(grid.begin(), grid.end(), [&](double w) { return !(w > 0); }), grid.end());
  sum.grid_points = static_cast<int>(grid.size());

  std::vector<double> f(grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) f[i] = gain(grid[i]);

  res.dc_gain = DcGain(g, out, K);
  res.high_frequency_gain = SigmaMaxReal(out.E);
  double best = res.dc_gain, best_w = 0.0;
  if (res.high_frequency_gain > best) {
    best = res.high_frequency_gain;
    best_w = std::numeric_limits<double>::infinity();
  }
  const int N = static_cast<int>(grid.size());
  for (int i = 0; i < N; ++i) {
    const bool left = i == 0 || f[i] >= f[i - 1];
    const bool right = i == N - 1 || f[i] >= f[i + 1];
    if (!(left && right)) continue;
    double fm = f[i], wm = grid[i];
    if (i > 0 && i < N - 1) {
      wm = GoldenMax(gain, grid[i - 1], grid[i + 1], o.refine_tolerance, &fm, &evals);
      if (f[i] > fm) { fm = f[i]; wm = grid[i]; }
      ++sum.refined_maxima;
    }
    if (fm > best * (1.0 + 1e-12)) {  // a tie with the DC / high-frequency limit keeps the limit
      best = fm;
      best_w = wm;
    }
  }
  // Without delay the Hamiltonian settles the supremum (a peak between grid points, or two
  // peaks in one bracket, that the sweep missed): every reported norm at τ = 0 is accurate to
  // 1e-10 relative.
  if (tau == 0.0 && std::isfinite(best) && best > 0) {
    const double before = best;
    LevelSetRefine(g, out, K, gain, res.high_frequency_gain, &best, &best_w);
    if (best > before) {
      // Polish the new peak: it is a simple maximum of σ_max near best_w.
      double fm = best;
      const double wm = GoldenMax(gain, best_w * (1 - 1e-3), best_w * (1 + 1e-3), o.refine_tolerance, &fm, &evals);
      if (fm > best) {
        best = fm;
        best_w = wm;
      }
      ++sum.refined_maxima;
    }
  }
  if (!std::isfinite(best)) {
    // Only possible if a root sits on the axis to working precision.
    res.stable = false;
    sum.termination = HinfNormTermination::kUnstable;
    sum.message = "the response is not finite on the axis";
  } else {
    sum.termination = HinfNormTermination::kSuccess;
  }
  res.norm = best;
  res.peak_omega_rad_s = best_w;
  sum.evaluations = evals;
  sum.wall_s = Now() - t0;
  return res;
}

HinfNormResult DelayedHinfNorm(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K, double tau,
                               const HinfNormOptions& o) {
  const double t0 = Now();
  CheckInputs(g, out, K, tau, "DelayedHinfNorm");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("HinfNormOptions: " + why);
  const CharacteristicRootsResult roots = RightmostRoots(g, K, tau, o.roots);
  HinfNormResult res;
  res.tau_s = tau;
  res.spectral_abscissa = roots.spectral_abscissa;
  if (!roots.summary.IsUsable()) {
    res.summary.termination = HinfNormTermination::kStabilityUnknown;
    res.summary.message = roots.summary.BriefReport();
    res.summary.wall_s = Now() - t0;
    return res;
  }
  if (!(roots.spectral_abscissa < 0)) {
    res.stable = false;
    res.summary.termination = HinfNormTermination::kUnstable;
    res.summary.message = "spectral abscissa " + std::to_string(roots.spectral_abscissa) + " >= 0";
    res.summary.wall_s = Now() - t0;
    return res;
  }
  std::vector<double> hints;
  for (const auto& r : roots.roots) hints.push_back(std::abs(r.s.imag()));
  res = DelayedHinfNormAssumingStable(g, out, K, tau, o, hints);
  res.spectral_abscissa = roots.spectral_abscissa;
  res.summary.wall_s = Now() - t0;
  return res;
}

HinfDelaySweep HinfNormOverDelays(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K,
                                  double tau_bar, int points, const HinfNormOptions& o) {
  const double t0 = Now();
  CheckInputs(g, out, K, tau_bar, "HinfNormOverDelays");
  if (points < 1) throw std::invalid_argument("HinfNormOverDelays: points must be >= 1");
  if (points > 1 && !(tau_bar > 0)) throw std::invalid_argument("HinfNormOverDelays: tau_bar_s must be > 0 for points > 1");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("HinfNormOptions: " + why);

  HinfDelaySweep sw;
  DelayMarginOptions mo = o.margin;
  // Only stability on [0, τ̄] and the crossing frequencies (independent of the range) are used:
  // a range beyond τ̄ lists crossings for nothing (a fast loop has ω τ / 2π of them).
  mo.tau_max_s = tau_bar > 0 ? tau_bar : 1e-3;
  sw.margin = ComputeDelayMargin(g, K, mo);
  sw.stable_on_grid = true;
  sw.max_norm = 0.0;
  for (int i = 0; i < points; ++i) {
    // The last point is exactly tau_bar (tau_bar * i / (points - 1) may round above it).
    const double tau = points == 1 ? 0.0 : (i == points - 1 ? tau_bar : tau_bar * i / (points - 1));
    HinfDelayPoint p;
    p.tau_s = tau;
    // Stable at τ: inside a stable interval (an endpoint is a crossing, i.e. on the boundary).
    p.stable = sw.margin.summary.IsUsable() && (tau == 0.0 ? sw.margin.stable_at_zero : sw.margin.IsStableAt(tau));
    if (p.stable) {
      const HinfNormResult r = DelayedHinfNormAssumingStable(g, out, K, tau, o, sw.margin.crossing_frequencies_rad_s);
      p.stable = r.stable;
      p.norm = r.norm;
      p.peak_omega_rad_s = r.peak_omega_rad_s;
    }
    if (!p.stable) sw.stable_on_grid = false;
    if (p.norm > sw.max_norm || i == 0) {
      sw.max_norm = p.norm;
      sw.tau_at_max_s = tau;
    }
    sw.points.push_back(p);
  }
  // The worst delay between grid points: golden section on the two intervals beside the worst
  // grid point (the norm is smooth in τ inside a stable interval) to 1e-5 τ̄, so that the
  // reported maximum does not depend on the grid's spacing beyond ~1e-10 relative.
  if (points > 1 && sw.stable_on_grid && std::isfinite(sw.max_norm)) {
    const double step = tau_bar / (points - 1);
    const double centre = sw.tau_at_max_s;
    auto norm_at = [&](double tau) {
      return DelayedHinfNormAssumingStable(g, out, K, tau, o, sw.margin.crossing_frequencies_rad_s).norm;
    };
    for (int side : {-1, 1}) {
      const double a = std::min(centre, centre + side * step), b = std::max(centre, centre + side * step);
      if (a < 0.0 || b > tau_bar * (1 + 1e-12)) continue;
      const double r = 0.5 * (std::sqrt(5.0) - 1.0);
      double lo = a, hi = std::min(b, tau_bar);
      double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo), f1 = norm_at(x1), f2 = norm_at(x2);
      while (hi - lo > 1e-5 * tau_bar) {
        if (f1 > f2) {
          hi = x2; x2 = x1; f2 = f1; x1 = hi - r * (hi - lo); f1 = norm_at(x1);
        } else {
          lo = x1; x1 = x2; f1 = f2; x2 = lo + r * (hi - lo); f2 = norm_at(x2);
        }
      }
      const double fm = std::max(f1, f2);
      if (fm > sw.max_norm) {
        sw.max_norm = fm;
        sw.tau_at_max_s = f1 > f2 ? x1 : x2;
      }
    }
  }
  sw.wall_s = Now() - t0;
  return sw;
}

HinfNormResult DelayFreeHinfNormHamiltonian(const DelayedPlant& g, const PlantOutputs& out, const Eigen::MatrixXd& K,
                                            const HamiltonianHinfOptions& o) {
  const double t0 = Now();
  CheckInputs(g, out, K, 0.0, "DelayFreeHinfNormHamiltonian");
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("HamiltonianHinfOptions: " + why);
  HinfNormResult res;
  res.tau_s = 0.0;
  HinfNormSummary& sum = res.summary;
  const int n = g.n();
  Eigen::MatrixXd A = g.A + g.B2 * K, B = g.B1, C = out.C + out.D * K;
  const Eigen::MatrixXd E = out.E;
  Balance(&A, &B, &C);  // an exact similarity: the same transfer function, a sharper axis test
  const Eigen::VectorXcd mu = Eig(A);
  double abscissa = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) abscissa = std::max(abscissa, mu(i).real());
  res.spectral_abscissa = abscissa;
  if (!(abscissa < 0)) {
    sum.termination = HinfNormTermination::kUnstable;
    sum.message = "A + B2K is not Hurwitz";
    sum.wall_s = Now() - t0;
    return res;
  }
  res.stable = true;
  res.high_frequency_gain = SigmaMaxReal(E);
  {
    const Eigen::MatrixXd G0 = C * (-A).partialPivLu().solve(B) + E;
    res.dc_gain = SigmaMaxReal(G0);
  }

  // True iff the Hamiltonian for γ has an eigenvalue on the imaginary axis, i.e. γ is a singular
  // value of H(jω) for some ω.
  // The eigenvalue test alone cannot tell, near the peak, a pair just on the axis from one just
  // off it, so "γ < norm" also needs a witness: a candidate ω (or a midpoint between consecutive
  // candidates, where σ_max exceeds γ if the candidates bound such an interval) with
  // σ_max(H(jω)) >= γ. Then the bracket lower <= norm holds by evaluation, not by tolerance.
  FrequencyResponse response(A, Eigen::MatrixXd::Zero(n, n), B, C, Eigen::MatrixXd::Zero(C.rows(), n), E, 0.0);
  auto sigma = [&](double w) { return response.Gain(w); };
  std::vector<double> axis;
  auto has_axis_eigenvalue = [&](double gamma, double* omega_hit) {
    if (!HamiltonianAxisFrequencies(A, B, C, E, gamma, o.axis_tolerance, &axis)) return false;
    std::vector<double> probe = axis;
    for (std::size_t i = 0; i < axis.size(); ++i) probe.push_back(0.5 * ((i == 0 ? 0.0 : axis[i - 1]) + axis[i]));
    for (double w : probe)
      if (sigma(w) >= gamma) {
        if (omega_hit) *omega_hit = w;
        return true;
      }
    return false;
  };

  // Lower bound: the DC and high-frequency gains and the gain at each mode frequency (the classic
  // starting point); any of them is <= the norm.
  double lb = std::max(res.dc_gain, res.high_frequency_gain), lb_w = res.dc_gain >= res.high_frequency_gain ? 0.0
                                                                   : std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double w = std::abs(mu(i));
    const double s = sigma(w);
    if (s > lb) {
      lb = s;
      lb_w = w;
    }
  }
  if (lb == 0.0) {  // zero transfer function
    res.norm = 0.0;
    res.peak_omega_rad_s = 0.0;
    res.lower_bound = res.upper_bound = 0.0;
    sum.termination = HinfNormTermination::kSuccess;
    sum.wall_s = Now() - t0;
    return res;
  }
  double ub = 2.0 * lb;
  int it = 0;
  while (has_axis_eigenvalue(ub, nullptr) && it < o.max_iterations) {
    lb = ub;
    ub *= 2.0;
    ++it;
  }
  lb = std::max(lb, res.high_frequency_gain * (1.0 + 1e-15));
  while (ub - lb > o.relative_tolerance * lb && it < o.max_iterations) {
    const double mid = std::sqrt(lb * ub);
    double w = 0.0;
    if (has_axis_eigenvalue(mid, &w)) {
      lb = mid;
      lb_w = w;
    } else {
      ub = mid;
    }
    ++it;
  }
  res.lower_bound = lb;
  res.upper_bound = ub;
  res.norm = 0.5 * (lb + ub);
  res.peak_omega_rad_s = lb_w;
  sum.iterations = it;
  sum.termination = (ub - lb > o.relative_tolerance * lb) ? HinfNormTermination::kNotConverged
                                                          : HinfNormTermination::kSuccess;
  sum.wall_s = Now() - t0;
  return res;
}

}  // namespace tausynth::sim

// The gain search on the true delayed-loop norm (true_norm_search.h) and the true figures of a
// gain (true_norm.h). sim is used here for the search and for the reported figures only; no
// certificate uses it.

#include "methods/true_norm/true_norm_search.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>

#include <nlopt.h>

#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/hinf_norm.h"
#include "modelling/plant_scaling.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Cd = std::complex<double>;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct SimPlant {
  sim::DelayedPlant g;
  sim::PlantOutputs z;
};

// sim's view of the generalised plant: ẋ = A x + B1 w + B2 u(t − τ), z = C1 x + D12 u(t − τ).
SimPlant ToSim(const Plant& pl) {
  if (!HasDisturbanceBlock(pl) || !HasOutputBlock(pl))
    throw std::invalid_argument("the true-norm design needs an H-infinity channel (B1 and C1 or D12 nonzero)");
  SimPlant s;
  s.g.A = pl.A;
  s.g.B1 = pl.B1;
  s.g.B2 = pl.B2;
  s.z.C = pl.C1;
  s.z.D = pl.D12;
  s.z.E = MatrixXd::Zero(pl.q(), pl.p());
  for (int i = 0; i < pl.q(); ++i) s.z.names.push_back("z" + std::to_string(i));
  return s;
}

// dσ_max(H(jω))/dK at a simple peak (true_norm_design.h); zero at ω = ∞ (H → 0 there, E = 0).
MatrixXd PeakGradient(const Plant& pl, const MatrixXd& K, double tau, double omega) {
  const int n = pl.n(), m = pl.m();
  MatrixXd grad = MatrixXd::Zero(m, n);
  if (!std::isfinite(omega)) return grad;
  const Cd z = std::exp(Cd(0.0, -omega * tau));
  const Eigen::MatrixXcd M = Cd(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) - pl.A.cast<Cd>() - z * (pl.B2 * K).cast<Cd>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  const Eigen::MatrixXcd X = lu.solve(pl.B1.cast<Cd>());
  const Eigen::MatrixXcd CK = pl.C1.cast<Cd>() + z * (pl.D12 * K).cast<Cd>();
  const Eigen::MatrixXcd H = CK * X;
  Eigen::JacobiSVD<Eigen::MatrixXcd> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::VectorXcd u = svd.matrixU().col(0), v = svd.matrixV().col(0);
  // r = u*(D12 + C_K M⁻¹ B2) (1×m), b = X v (n): d(u*Hv) = z r dK b.
  const Eigen::RowVectorXcd uC = u.adjoint() * CK;
  const Eigen::RowVectorXcd w = uC * lu.inverse();  // uC M⁻¹ (n is small)
  const Eigen::RowVectorXcd r = u.adjoint() * pl.D12.cast<Cd>() + w * pl.B2.cast<Cd>();
  const Eigen::VectorXcd b = X * v;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j) grad(i, j) = (z * r(i) * b(j)).real();
  return grad;
}

// J and its pieces at one gain, with the stability test on [0, τ̄].
class NormModel {
 public:
  NormModel(const Plant& plant, double tau_bar, int omega_points)
      : plant_(plant), sp_(ToSim(plant)), tau_bar_(tau_bar) {
    ho_.grid_points = omega_points;
    mo_.tau_max_s = std::max(tau_bar, 1e-6);
  }
  const Plant& plant() const { return plant_; }
  double tau_bar() const { return tau_bar_; }

  // Stable for every τ ∈ [0, τ̄] (exact delay margin > τ̄); the crossing frequencies as hints.
  bool Stable(const MatrixXd& K, std::vector<double>* hints) const {
    if (!K.allFinite()) return false;
    const sim::DelayMarginResult r = sim::ComputeDelayMargin(sp_.g, K, mo_);
    if (!r.summary.IsUsable() || !r.stable_at_zero || !(r.delay_margin_s > tau_bar_)) return false;
    if (hints) *hints = r.crossing_frequencies_rad_s;
    return true;
  }
  // ‖T_τ‖∞ (the loop assumed stable at τ) and, if grad is not null, its gradient in K.
  double Norm(const MatrixXd& K, double tau, const std::vector<double>& hints, MatrixXd* grad) const {
    const sim::HinfNormResult h = sim::DelayedHinfNormAssumingStable(sp_.g, sp_.z, K, tau, ho_, hints);
    if (grad) *grad = PeakGradient(plant_, K, tau, h.peak_omega_rad_s);
    return h.norm;
  }

 private:
  const Plant& plant_;
  SimPlant sp_;
  double tau_bar_;
  sim::HinfNormOptions ho_;
  sim::DelayMarginOptions mo_;
};

// Golden-section max of f on [a, b] (about 20 evaluations); returns the argmax, *fmax its value.
double GoldenMax(const std::function<double(double)>& f, double a, double b, double* fmax) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 18; ++i) {
    if (f1 > f2) {
      b = x2; x2 = x1; f2 = f1; x1 = b - r * (b - a); f1 = f(x1);
    } else {
      a = x1; x1 = x2; f1 = f2; x2 = a + r * (b - a); f2 = f(x2);
    }
  }
  *fmax = std::max(f1, f2);
  return f1 > f2 ? x1 : x2;
}

// The epigraph SLSQP of one local solve: x = [vec(K̃) (column-major); t].
struct LocalProblem {
  const NormModel* model;
  const PlantScaling* sc;
  std::vector<double> taus;
  int evaluations = 0;
  // Cache of the last evaluated gain.
  std::vector<double> last_x;
  bool last_stable = false;
  std::vector<double> sig;
  std::vector<MatrixXd> grads;
  // The best stable point seen (NLopt may end elsewhere).
  double best_J = kInf;
  MatrixXd best_K;
  // The call's stop: NLopt is stopped from inside its evaluations.
  const StopToken* stop = nullptr;
  nlopt_opt nl = nullptr;

  MatrixXd Gain(const double* x) const {
    const int m = model->plant().m(), n = model->plant().n();
    MatrixXd Kt(m, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < m; ++i) Kt(i, j) = x[j * m + i];
    return sc->GainToOriginal(Kt);
  }
  void Evaluate(const double* x, int dim) {
    if (!last_x.empty() && std::equal(last_x.begin(), last_x.end(), x)) return;
    last_x.assign(x, x + dim - 1);
    ++evaluations;
    const MatrixXd K = Gain(x);
    std::vector<double> hints;
    last_stable = model->Stable(K, &hints);
    sig.assign(taus.size(), kInf);
    grads.assign(taus.size(), MatrixXd());
    if (!last_stable) return;
    double J = 0.0;
    for (size_t i = 0; i < taus.size(); ++i) {
      sig[i] = model->Norm(K, taus[i], hints, &grads[i]);
      J = std::max(J, sig[i]);
    }
    if (!std::isfinite(J)) last_stable = false;
    if (last_stable && J < best_J) {
      best_J = J;
      best_K = K;
    }
  }
};

double Objective(unsigned dim, const double* x, double* grad, void*) {
  if (grad) {
    std::fill(grad, grad + dim, 0.0);
    grad[dim - 1] = 1.0;
  }
  return x[dim - 1];
}

void Constraints(unsigned mc, double* result, unsigned dim, const double* x, double* grad, void* data) {
  auto* lp = static_cast<LocalProblem*>(data);
  if (lp->stop && lp->nl && lp->stop->StopRequested()) nlopt_force_stop(lp->nl);
  lp->Evaluate(x, static_cast<int>(dim));
  const double t = x[dim - 1];
  const int m = lp->model->plant().m(), n = lp->model->plant().n();
  for (unsigned i = 0; i < mc; ++i) {
    double* gi = grad ? grad + static_cast<size_t>(i) * dim : nullptr;
    if (gi) std::fill(gi, gi + dim, 0.0);
    if (!lp->last_stable || !std::isfinite(lp->sig[i])) {
      // An unstable loop somewhere on [0, τ̄]: a large violation, so that the step is cut back.
      result[i] = 1e3 * (1.0 + std::abs(t));
      if (gi) gi[dim - 1] = -1.0;
      continue;
    }
    result[i] = lp->sig[i] - t;
    if (gi) {
      // ∂σ/∂K̃_ij = (S_i / T_j) ∂σ/∂K_ij  (K = S K̃ T⁻¹).
      const MatrixXd& G = lp->grads[i];
      for (int j = 0; j < n; ++j)
        for (int r = 0; r < m; ++r) gi[j * m + r] = G(r, j) * lp->sc->input[r] / lp->sc->state[j];
      gi[dim - 1] = -1.0;
    }
  }
}

// One local solve from K0 on the grid taus; returns the best stable gain seen and its grid J.
double LocalSolve(const NormModel& model, const PlantScaling& sc, const std::vector<double>& taus,
                  const MatrixXd& K0, const TrueNormOptions& o, const StopToken& stop, MatrixXd* K, int* evaluations) {
  const int m = model.plant().m(), n = model.plant().n();
  const int dim = m * n + 1;
  LocalProblem lp;
  lp.model = &model;
  lp.sc = &sc;
  lp.taus = taus;
  lp.stop = &stop;
  const MatrixXd Kt = sc.GainToScaled(K0);
  std::vector<double> x(dim);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i) x[j * m + i] = Kt(i, j);
  x[dim - 1] = 0.0;
  lp.Evaluate(x.data(), dim);
  if (!lp.last_stable) {
    *evaluations += lp.evaluations;
    return kInf;
  }
  x[dim - 1] = *std::max_element(lp.sig.begin(), lp.sig.end()) * (1.0 + 1e-3);
  nlopt_opt nl = nlopt_create(NLOPT_LD_SLSQP, dim);
  lp.nl = nl;
  nlopt_set_min_objective(nl, Objective, nullptr);
  std::vector<double> tol(taus.size(), 1e-9);
  nlopt_add_inequality_mconstraint(nl, static_cast<unsigned>(taus.size()), Constraints, &lp, tol.data());
  nlopt_set_xtol_rel(nl, o.relative_tolerance);
  nlopt_set_ftol_rel(nl, o.relative_tolerance);
  nlopt_set_maxeval(nl, o.max_evaluations);
  // First steps of 5 % of each gain entry (the balanced gain has entries of order one).
  std::vector<double> step(dim);
  for (int k = 0; k < dim - 1; ++k) step[k] = 0.05 * std::max(std::abs(x[k]), 1e-2);
  step[dim - 1] = 0.05 * x[dim - 1];
  nlopt_set_initial_step(nl, step.data());
  double f = 0.0;
  nlopt_optimize(nl, x.data(), &f);
  lp.nl = nullptr;
  nlopt_destroy(nl);
  *evaluations += lp.evaluations;
  *K = lp.best_K;
  return lp.best_J;
}

// The worst delays of K on [0, τ̄]: the norm on a fine grid (fine_points equally spaced
// delays and the constraint grid), then golden section around each of its local maxima within
// 10 % of the largest (at most three). Narrow peaks in τ are real: a characteristic root that
// passes close to the imaginary axis without crossing it, which a coarse grid misses and the
// optimiser then exploits. Returns the refined maxima, largest first; *worst_norm the largest.
std::vector<std::pair<double, double>> WorstDelays(const NormModel& model, const MatrixXd& K,
                                                   const std::vector<double>& taus, int fine_points,
                                                   double* worst_norm) {
  std::vector<double> hints;
  std::vector<std::pair<double, double>> out;
  if (!model.Stable(K, &hints)) {
    *worst_norm = kInf;
    return out;
  }
  std::vector<double> grid = taus;
  for (int i = 0; i < fine_points; ++i) grid.push_back(model.tau_bar() * i / (fine_points - 1));
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  auto f = [&](double tau) { return model.Norm(K, tau, hints, nullptr); };
  std::vector<double> val(grid.size());
  for (size_t i = 0; i < grid.size(); ++i) val[i] = f(grid[i]);
  const double top = *std::max_element(val.begin(), val.end());
  std::vector<size_t> peaks;
  for (size_t i = 0; i < grid.size(); ++i) {
    const bool left = i == 0 || val[i] >= val[i - 1], right = i + 1 == grid.size() || val[i] >= val[i + 1];
    if (left && right && val[i] >= 0.9 * top) peaks.push_back(i);
  }
  std::sort(peaks.begin(), peaks.end(), [&](size_t a, size_t b) { return val[a] > val[b]; });
  if (peaks.size() > 3) peaks.resize(3);
  for (size_t w : peaks) {
    double best = val[w], arg = grid[w];
    for (int side : {-1, 1}) {
      const long j = static_cast<long>(w) + side;
      if (j < 0 || j >= static_cast<long>(grid.size())) continue;
      double fm = 0.0;
      const double t = GoldenMax(f, std::min(grid[w], grid[j]), std::max(grid[w], grid[j]), &fm);
      if (fm > best) {
        best = fm;
        arg = t;
      }
    }
    out.push_back({arg, best});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  *worst_norm = out.empty() ? top : out.front().second;
  return out;
}

}  // namespace

double TrueNormAndGradient(const Plant& plant, const MatrixXd& K, double tau, MatrixXd* grad) {
  ThrowIfInvalid(plant);
  if (K.rows() != plant.m() || K.cols() != plant.n()) throw std::invalid_argument("K must be m x n");
  const SimPlant sp = ToSim(plant);
  const sim::HinfNormResult h = sim::DelayedHinfNormAssumingStable(sp.g, sp.z, K, tau);
  if (grad) *grad = PeakGradient(plant, K, tau, h.peak_omega_rad_s);
  return h.norm;
}

TrueNormFigures EvaluateTrueNorm(const Plant& plant, const MatrixXd& K, double gamma, double tau_bar, int points) {
  ThrowIfInvalid(plant);
  if (K.rows() != plant.m() || K.cols() != plant.n()) throw std::invalid_argument("K must be m x n");
  if (!(tau_bar >= 0.0) || !std::isfinite(tau_bar)) throw std::invalid_argument("tau_bar_s must be >= 0");
  if (points < 2) throw std::invalid_argument("points must be >= 2");
  const SimPlant sp = ToSim(plant);
  TrueNormFigures f;
  f.gamma = gamma;
  f.tau_bar_s = tau_bar;
  sim::DelayMarginOptions mo;
  mo.tau_max_s = std::max(tau_bar, 1.0);
  const sim::DelayMarginResult dm = sim::ComputeDelayMargin(sp.g, K, mo);
  f.delay_margin_s = dm.stable_at_zero ? dm.delay_margin_s : 0.0;
  const std::vector<double>& hints = dm.crossing_frequencies_rad_s;
  auto norm = [&](double tau) { return sim::DelayedHinfNormAssumingStable(sp.g, sp.z, K, tau, {}, hints).norm; };
  if (!dm.summary.IsUsable() || !dm.stable_at_zero || !(dm.delay_margin_s > tau_bar)) {
    f.max_norm = kInf;
    f.tau_at_max_s = kNaN;
  } else {
    std::vector<double> taus(points);
    double best = -kInf;
    size_t w = 0;
    for (int i = 0; i < points; ++i) {
      taus[i] = tau_bar * i / (points - 1);
      const double s = norm(taus[i]);
      if (s > best) {
        best = s;
        w = i;
      }
    }
    double arg = taus[w];
    if (tau_bar > 0.0) {
      for (int side : {-1, 1}) {
        const long j = static_cast<long>(w) + side;
        if (j < 0 || j >= points) continue;
        double fm = 0.0;
        const double t = GoldenMax(norm, std::min(taus[w], taus[j]), std::max(taus[w], taus[j]), &fm);
        if (fm > best) {
          best = fm;
          arg = t;
        }
      }
    }
    f.max_norm = best;
    f.tau_at_max_s = arg;
  }
  if (std::isfinite(gamma) && gamma > 0.0 && dm.summary.IsUsable() && dm.stable_at_zero) {
    // The first delay where the norm reaches γ: a scan up to the delay margin (the norm grows
    // without bound there), then bisection.
    const double top = std::isfinite(dm.delay_margin_s) ? dm.delay_margin_s : std::max(10.0 * tau_bar, 1.0);
    const int scan = 40;
    double lo = 0.0;
    if (!(norm(0.0) < gamma)) {
      f.tau_limit_s = 0.0;
    } else {
      f.tau_limit_s = std::isfinite(dm.delay_margin_s) ? dm.delay_margin_s : kInf;
      for (int k = 1; k <= scan; ++k) {
        const double tk = top * k / scan * (k == scan ? (1.0 - 1e-9) : 1.0);
        if (!(norm(tk) < gamma)) {
          double hi = tk;
          for (int it = 0; it < 50 && hi - lo > 1e-7 * hi; ++it) {
            const double mid = 0.5 * (lo + hi);
            (norm(mid) < gamma ? lo : hi) = mid;
          }
          f.tau_limit_s = lo;
          break;
        }
        lo = tk;
      }
    }
  }
  if (std::isfinite(f.tau_limit_s) && f.tau_limit_s > 0.0) f.tau_ratio = tau_bar / f.tau_limit_s;
  if (std::isfinite(f.max_norm) && f.max_norm > 0.0) f.gamma_ratio = gamma / f.max_norm;
  return f;
}

TrueNormGain MinimizeTrueNorm(const Plant& plant, double tau_bar, const std::vector<TrueNormStart>& starts,
                              const TrueNormOptions& o, const StopToken& stop, const ProgressSink& progress) {
  const auto t0 = Clock::now();
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument("options.true_norm." + why);
  if (!(tau_bar > 0.0) || !std::isfinite(tau_bar)) throw std::invalid_argument("tau_bar_s must be > 0 and finite");
  for (const auto& s : starts)
    if (s.K.rows() != plant.m() || s.K.cols() != plant.n() || !s.K.allFinite())
      throw std::invalid_argument("true-norm start '" + s.label + "' must be m x n and finite");
  const NormModel model(plant, tau_bar, o.omega_grid_points);
  const PlantScaling sc = PlantScaling::Balance(plant);
  TrueNormGain out;
  std::vector<double> grid(o.tau_points);
  for (int i = 0; i < o.tau_points; ++i) grid[i] = tau_bar * i / (o.tau_points - 1);
  for (const auto& s : starts) {
    if (stop.StopRequested()) {
      out.stopped = true;
      break;
    }
    std::vector<double> taus = grid;
    MatrixXd K = s.K;
    double J = kInf;
    bool ok = false;
    for (int round = 0; round <= o.max_refinements; ++round) {
      MatrixXd K1;
      const double J1 = LocalSolve(model, sc, taus, K, o, stop, &K1, &out.evaluations);
      ++out.local_solves;
      if (progress) {
        ProgressEvent ev;
        ev.kind = "gain_search";
        char b[160];
        std::snprintf(b, sizeof b, "true-norm gain search at tau_bar = %.6g s: start %s, round %d, grid norm %.6g",
                      tau_bar, s.label.c_str(), round, J1);
        ev.detail = b;
        ev.done = out.local_solves;
        ev.best = out.found ? out.max_norm : kNaN;
        ev.elapsed_s = Since(t0);
        progress(ev);
      }
      if (stop.StopRequested()) out.stopped = true;
      if (!std::isfinite(J1)) break;
      K = K1;
      double worst = kInf;
      const auto peaks = WorstDelays(model, K, taus, 8 * (o.tau_points - 1) + 1, &worst);
      J = worst;
      ok = std::isfinite(worst);
      if (!ok || !(worst > J1 * (1.0 + o.refine_tolerance)) || round == o.max_refinements || out.stopped) break;
      // Every refined peak above the grid's value joins the constraints.
      for (const auto& pk : peaks)
        if (pk.second > J1 * (1.0 + o.refine_tolerance)) taus.push_back(pk.first);
    }
    if (ok && J < out.max_norm) {
      out.found = true;
      out.max_norm = J;
      out.K = K;
      out.start = s.label;
      out.tau_grid_s = taus;
    }
  }
  out.message = out.found ? "best from start " + out.start : "no start is stable on [0, tau_bar]";
  if (out.stopped) out.message += " (stopped before every start ran)";
  out.wall_s = Since(t0);
  return out;
}

}  // namespace tausynth::synth

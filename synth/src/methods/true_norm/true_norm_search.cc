// The gain search on the true delayed-loop norm (true_norm_search.h) and the true figures of a
// gain (true_norm.h). sim is used here for the search and for the reported figures only; no
// certificate uses it.

#include "methods/true_norm/true_norm_search.h"

#include "methods/true_norm/sim_plant.h"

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
#include "tausynth/sim/spectra.h"

namespace tausynth::synth {
namespace {

using Eigen::MatrixXd;
using Cd = std::complex<double>;
using Clock = std::chrono::steady_clock;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// sim's view of the generalised plant, which must have an H∞ channel for a norm to mean
// anything.
SimPlant ToSimChecked(const Plant& pl) {
  if (!HasDisturbanceBlock(pl) || !HasOutputBlock(pl))
    throw std::invalid_argument("the true-norm design needs an H-infinity channel (B1 and C1 or D12 nonzero)");
  return ToSim(pl);
}

// dσ_max(H(jω))/dK and dσ_max/dA at a simple peak (true_norm_search.h); zero at ω = ∞ (H → 0
// there, E = 0). H = C_K M⁻¹ B1 with M = jωI − A − z B2 K, C_K = C1 + z D12 K, z = e^{−jωτ};
// with (u, v) the top singular pair, d(u*Hv) = z r dK b + w dA b, r = u*(D12 + C_K M⁻¹ B2),
// w = u* C_K M⁻¹, b = M⁻¹ B1 v.
void PeakGradients(const Plant& pl, const MatrixXd& K, double tau, double omega, MatrixXd* dK, MatrixXd* dA) {
  const int n = pl.n(), m = pl.m();
  if (dK) *dK = MatrixXd::Zero(m, n);
  if (dA) *dA = MatrixXd::Zero(n, n);
  if (!std::isfinite(omega)) return;
  const Cd z = std::exp(Cd(0.0, -omega * tau));
  const Eigen::MatrixXcd M = Cd(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) - pl.A.cast<Cd>() - z * (pl.B2 * K).cast<Cd>();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(M);
  const Eigen::MatrixXcd X = lu.solve(pl.B1.cast<Cd>());
  const Eigen::MatrixXcd CK = pl.C1.cast<Cd>() + z * (pl.D12 * K).cast<Cd>();
  const Eigen::MatrixXcd H = CK * X;
  const sim::ComplexSvd svd = sim::FullSvd(H);
  const Eigen::VectorXcd u = svd.U.col(0), v = svd.V.col(0);
  const Eigen::RowVectorXcd uC = u.adjoint() * CK;
  const Eigen::RowVectorXcd w = uC * lu.inverse();  // uC M⁻¹ (n is small)
  const Eigen::RowVectorXcd r = u.adjoint() * pl.D12.cast<Cd>() + w * pl.B2.cast<Cd>();
  const Eigen::VectorXcd b = X * v;
  if (dK)
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) (*dK)(i, j) = (z * r(i) * b(j)).real();
  if (dA)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) (*dA)(i, j) = (w(i) * b(j)).real();
}

// J and its pieces at one controller: every plant of the set in closed loop, with the
// stability test on [0, τ̄].
class NormModel {
 public:
  NormModel(std::vector<Plant> plants, ControllerParameters params, double tau_bar, int omega_points)
      : plants_(std::move(plants)), params_(std::move(params)), tau_bar_(tau_bar) {
    for (const Plant& p : plants_) ToSimChecked(p);  // an H∞ channel at every plant
    ho_.grid_points = omega_points;
    mo_.tau_max_s = std::max(tau_bar, 1e-6);
  }
  int num_plants() const { return static_cast<int>(plants_.size()); }
  const Plant& plant(int i) const { return plants_[i]; }
  const ControllerParameters& params() const { return params_; }
  double tau_bar() const { return tau_bar_; }

  // The closed loops of c at every plant, each stable for every τ ∈ [0, τ̄] (exact delay margin
  // > τ̄); the crossing frequencies as hints.
  bool Stable(const Controller& c, std::vector<ClosedLoop>* loops, std::vector<std::vector<double>>* hints) const {
    loops->clear();
    hints->clear();
    for (const Plant& p : plants_) {
      ClosedLoop l = CloseLoop(p, c);
      if (!l.K.allFinite() || !l.plant.A.allFinite()) return false;
      const sim::DelayMarginResult r = sim::ComputeDelayMargin(ToSim(l.plant).g, l.K, mo_);
      if (!r.summary.IsUsable() || !r.stable_at_zero || !(r.delay_margin_s > tau_bar_)) return false;
      hints->push_back(r.crossing_frequencies_rad_s);
      loops->push_back(std::move(l));
    }
    return true;
  }
  // ‖T_τ‖∞ of a loop (assumed stable at τ) and, if dK is not null, its gradients in K̄ and Ā.
  double Norm(const ClosedLoop& l, double tau, const std::vector<double>& hints, MatrixXd* dK, MatrixXd* dA) const {
    const SimPlant sp = ToSim(l.plant);
    const sim::HinfNormResult h = sim::DelayedHinfNormAssumingStable(sp.g, sp.z, l.K, tau, ho_, hints);
    if (dK) PeakGradients(l.plant, l.K, tau, h.peak_omega_rad_s, dK, dA);
    return h.norm;
  }

 private:
  std::vector<Plant> plants_;
  ControllerParameters params_;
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

// The scale of each parameter, from the nominal plant's balancing (x = T x̃, u = S ũ): a state
// gain K_ij by S_i / T_j (the balanced gain has entries of order one); an output gain (F, D_c)
// by S_i / D_j with D_j the size of y_j = (C2 T x̃)_j; A_c by the size of a balanced entry of A;
// B_c by that over D_j; C_c by S_i. Powers of two, so that the scaling is exact.
Eigen::VectorXd ThetaScales(const ControllerParameters& params, const Plant& nominal) {
  const PlantScaling sc = PlantScaling::Balance(nominal);
  const Plant sp = sc.ToScaled(nominal);
  auto pow2 = [](double v) { return v > 0.0 && std::isfinite(v) ? std::exp2(std::round(std::log2(v))) : 1.0; };
  const MatrixXd CT = nominal.MeasuredOutput() * sc.state.asDiagonal();
  Eigen::VectorXd Dy(CT.rows());
  for (int j = 0; j < CT.rows(); ++j) Dy[j] = pow2(CT.row(j).norm());
  const double a = pow2(sp.A.norm() / std::max(1, sp.n()));
  Eigen::VectorXd s(params.size());
  for (int e = 0; e < params.size(); ++e) {
    const int i = params.row(e), j = params.col(e);
    switch (params.matrix(e)) {
      case 0:
        s[e] = params.spec().type == ControllerType::kState ? sc.input[i] / sc.state[j] : sc.input[i] / Dy[j];
        break;
      case 1: s[e] = a; break;
      case 2: s[e] = a / Dy[j]; break;
      default: s[e] = sc.input[i]; break;
    }
  }
  return s;
}

// The epigraph SLSQP of one local solve: x = [θ̃ (θ ./ scale); t], one constraint per (plant,
// delay of the grid).
struct LocalProblem {
  const NormModel* model;
  const Eigen::VectorXd* scale;
  std::vector<double> taus;
  int evaluations = 0;
  // Cache of the last evaluated point.
  std::vector<double> last_x;
  bool last_stable = false;
  std::vector<double> sig;                  // per (plant i, delay k): index i·T + k
  std::vector<Eigen::VectorXd> grads;       // dσ/dθ̃
  // The best stable point seen (NLopt may end elsewhere).
  double best_J = kInf;
  Eigen::VectorXd best_theta;
  // The call's stop: NLopt is stopped from inside its evaluations.
  const StopToken* stop = nullptr;
  nlopt_opt nl = nullptr;

  int constraints() const { return model->num_plants() * static_cast<int>(taus.size()); }
  Eigen::VectorXd Theta(const double* x) const {
    const int d = static_cast<int>(scale->size());
    Eigen::VectorXd t(d);
    for (int e = 0; e < d; ++e) t[e] = x[e] * (*scale)[e];
    return t;
  }
  void Evaluate(const double* x, int dim) {
    if (!last_x.empty() && std::equal(last_x.begin(), last_x.end(), x)) return;
    last_x.assign(x, x + dim - 1);
    ++evaluations;
    const Eigen::VectorXd theta = Theta(x);
    const Controller c = model->params().FromTheta(theta);
    std::vector<ClosedLoop> loops;
    std::vector<std::vector<double>> hints;
    last_stable = model->Stable(c, &loops, &hints);
    sig.assign(constraints(), kInf);
    grads.assign(constraints(), Eigen::VectorXd());
    if (!last_stable) return;
    double J = 0.0;
    const int T = static_cast<int>(taus.size());
    for (int i = 0; i < model->num_plants(); ++i)
      for (int k = 0; k < T; ++k) {
        MatrixXd dK, dA;
        const int c_ik = i * T + k;
        sig[c_ik] = model->Norm(loops[i], taus[k], hints[i], &dK, &dA);
        // dσ/dθ̃ = scale ⊙ dσ/dθ.
        grads[c_ik] = model->params().Chain(dK, dA).cwiseProduct(*scale);
        J = std::max(J, sig[c_ik]);
      }
    if (!std::isfinite(J)) last_stable = false;
    if (last_stable && J < best_J) {
      best_J = J;
      best_theta = theta;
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
      const Eigen::VectorXd& g = lp->grads[i];
      for (int e = 0; e < g.size(); ++e) gi[e] = g[e];
      gi[dim - 1] = -1.0;
    }
  }
}

// One local solve from θ0 on the grid taus; returns the best stable point seen and its grid J.
double LocalSolve(const NormModel& model, const Eigen::VectorXd& scale, const std::vector<double>& taus,
                  const Eigen::VectorXd& theta0, const TrueNormOptions& o, const StopToken& stop, Eigen::VectorXd* theta,
                  int* evaluations) {
  const int d = static_cast<int>(scale.size());
  const int dim = d + 1;
  LocalProblem lp;
  lp.model = &model;
  lp.scale = &scale;
  lp.taus = taus;
  lp.stop = &stop;
  std::vector<double> x(dim);
  for (int e = 0; e < d; ++e) x[e] = theta0[e] / scale[e];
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
  std::vector<double> tol(lp.constraints(), 1e-9);
  nlopt_add_inequality_mconstraint(nl, static_cast<unsigned>(lp.constraints()), Constraints, &lp, tol.data());
  nlopt_set_xtol_rel(nl, o.relative_tolerance);
  nlopt_set_ftol_rel(nl, o.relative_tolerance);
  nlopt_set_maxeval(nl, o.max_evaluations);
  // First steps of 5 % of each parameter (the balanced parameters have entries of order one).
  std::vector<double> step(dim);
  for (int k = 0; k < dim - 1; ++k) step[k] = 0.05 * std::max(std::abs(x[k]), 1e-2);
  step[dim - 1] = 0.05 * x[dim - 1];
  nlopt_set_initial_step(nl, step.data());
  double f = 0.0;
  nlopt_optimize(nl, x.data(), &f);
  lp.nl = nullptr;
  nlopt_destroy(nl);
  *evaluations += lp.evaluations;
  *theta = lp.best_theta;
  return lp.best_J;
}

// The worst delays of a controller on [0, τ̄], over every plant: the norm on a fine grid
// (fine_points equally spaced delays and the constraint grid), then golden section around each
// of its local maxima within 10 % of the largest (at most three per plant). Narrow peaks in τ are
// real: a characteristic root that passes close to the imaginary axis without crossing it, which
// a coarse grid misses and the optimiser then exploits. Returns the refined maxima (τ, norm),
// largest first; *worst_norm the largest.
std::vector<std::pair<double, double>> WorstDelays(const NormModel& model, const Controller& c,
                                                   const std::vector<double>& taus, int fine_points,
                                                   double* worst_norm) {
  std::vector<ClosedLoop> loops;
  std::vector<std::vector<double>> hints;
  std::vector<std::pair<double, double>> out;
  if (!model.Stable(c, &loops, &hints)) {
    *worst_norm = kInf;
    return out;
  }
  std::vector<double> grid = taus;
  for (int i = 0; i < fine_points; ++i) grid.push_back(model.tau_bar() * i / (fine_points - 1));
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  double top_all = -kInf;
  for (int pi = 0; pi < model.num_plants(); ++pi) {
    auto f = [&](double tau) { return model.Norm(loops[pi], tau, hints[pi], nullptr, nullptr); };
    std::vector<double> val(grid.size());
    for (size_t i = 0; i < grid.size(); ++i) val[i] = f(grid[i]);
    const double top = *std::max_element(val.begin(), val.end());
    top_all = std::max(top_all, top);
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
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  *worst_norm = out.empty() ? top_all : out.front().second;
  return out;
}

}  // namespace

double TrueNormAndGradient(const Plant& plant, const MatrixXd& K, double tau, MatrixXd* grad) {
  ThrowIfInvalid(plant);
  if (K.rows() != plant.m() || K.cols() != plant.n()) throw std::invalid_argument("K must be m x n");
  const SimPlant sp = ToSimChecked(plant);
  const sim::HinfNormResult h = sim::DelayedHinfNormAssumingStable(sp.g, sp.z, K, tau);
  if (grad) PeakGradients(plant, K, tau, h.peak_omega_rad_s, grad, nullptr);
  return h.norm;
}

TrueNormFigures EvaluateTrueNorm(const Plant& plant, const Controller& controller, double gamma, double tau_bar,
                                 int points) {
  const ClosedLoop l = CloseLoop(plant, controller);
  return EvaluateTrueNorm(l.plant, l.K, gamma, tau_bar, points);
}

WorstCase EvaluateWorstCase(const PlantSet& set, const Controller& controller, double tau_bar, int points) {
  std::string why;
  if (!set.IsValid(&why)) throw std::invalid_argument(why);
  WorstCase w;
  w.norm = -kInf;
  const std::vector<Plant> plants = set.AllPlants();
  const std::vector<std::string> labels = set.AllLabels();
  for (size_t i = 0; i < plants.size(); ++i) {
    const TrueNormFigures f = EvaluateTrueNorm(plants[i], controller, kNaN, tau_bar, points);
    const double norm = std::isfinite(f.max_norm) ? f.max_norm : kInf;
    if (norm > w.norm) {
      w.norm = norm;
      w.plant = static_cast<int>(i);
      w.label = labels[i];
      w.tau_s = f.tau_at_max_s;
    }
  }
  return w;
}

TrueNormFigures EvaluateTrueNorm(const Plant& plant, const MatrixXd& K, double gamma, double tau_bar, int points) {
  ThrowIfInvalid(plant);
  if (K.rows() != plant.m() || K.cols() != plant.n()) throw std::invalid_argument("K must be m x n");
  if (!(tau_bar >= 0.0) || !std::isfinite(tau_bar)) throw std::invalid_argument("tau_bar_s must be >= 0");
  if (points < 2) throw std::invalid_argument("points must be >= 2");
  const SimPlant sp = ToSimChecked(plant);
  TrueNormFigures f;
  f.gamma = gamma;
  f.tau_bar_s = tau_bar;
  sim::DelayMarginOptions mo;
  // The margin and the crossing frequencies do not depend on the range; a fast loop would list
  // ω τ / 2π crossings over a long one.
  mo.tau_max_s = std::max(tau_bar, 1e-3);
  const sim::DelayMarginResult dm = sim::ComputeDelayMargin(sp.g, K, mo);
  f.delay_margin_s = dm.stable_at_zero ? dm.delay_margin_s : 0.0;
  const std::vector<double>& hints = dm.crossing_frequencies_rad_s;
  auto norm = [&](double tau) { return sim::DelayedHinfNormAssumingStable(sp.g, sp.z, K, tau, {}, hints).norm; };
  if (!dm.summary.IsUsable() || !dm.stable_at_zero || !(dm.delay_margin_s > tau_bar)) {
    f.max_norm = kInf;
    f.tau_at_max_s = kNaN;
  } else {
    // sim's one maximum over [0, τ̄] (the grid, the worst delay refined between its neighbours):
    // the same figure as the validation's.
    const sim::HinfDelaySweep sw = sim::HinfNormOverDelays(sp.g, sp.z, K, tau_bar, tau_bar > 0.0 ? points : 1);
    f.max_norm = sw.stable_on_grid ? sw.max_norm : kInf;
    f.tau_at_max_s = sw.stable_on_grid ? sw.tau_at_max_s : kNaN;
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
  return MinimizeTrueNorm(Problem::Of(plant), tau_bar, starts, o, stop, progress);
}

TrueNormGain MinimizeTrueNorm(const Problem& problem, double tau_bar, const std::vector<TrueNormStart>& starts,
                              const TrueNormOptions& o, const StopToken& stop, const ProgressSink& progress) {
  const auto t0 = Clock::now();
  std::string why;
  if (!problem.IsValid(&why)) throw std::invalid_argument(why);
  if (!o.IsValid(&why)) throw std::invalid_argument("options.true_norm." + why);
  if (!(tau_bar > 0.0) || !std::isfinite(tau_bar)) throw std::invalid_argument("tau_bar_s must be > 0 and finite");
  const Plant& nominal = problem.nominal();
  for (const auto& s : starts) {
    const Controller c = s.Of();
    if (c.type != problem.controller.type || !c.IsValid(nominal, &why) || c.order() != problem.controller.order)
      throw std::invalid_argument("true-norm start '" + s.label + "' is not a " + ToString(problem.controller.type) +
                                  " controller of the problem's sizes" + (why.empty() ? "" : ": " + why));
  }
  const ControllerParameters params(nominal, problem.controller);
  const NormModel model(problem.set.AllPlants(), params, tau_bar, o.omega_grid_points);
  const Eigen::VectorXd scale = ThetaScales(params, nominal);
  TrueNormGain out;
  std::vector<double> grid(o.tau_points);
  for (int i = 0; i < o.tau_points; ++i) grid[i] = tau_bar * i / (o.tau_points - 1);
  for (const auto& s : starts) {
    if (stop.StopRequested()) {
      out.stopped = true;
      break;
    }
    std::vector<double> taus = grid;
    // A start outside the spec's structure is projected onto it (the masked entries dropped).
    Eigen::VectorXd theta = params.Theta(s.Of());
    double J = kInf;
    bool ok = false;
    for (int round = 0; round <= o.max_refinements; ++round) {
      Eigen::VectorXd theta1;
      const double J1 = LocalSolve(model, scale, taus, theta, o, stop, &theta1, &out.evaluations);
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
        ev.best_name = "true norm";
        ev.elapsed_s = Since(t0);
        progress(ev);
      }
      if (stop.StopRequested()) out.stopped = true;
      if (!std::isfinite(J1)) break;
      // Stopped after a refinement round: the previous round's point, whose worst delays were
      // found, is kept (the time limit bounds the call; a refinement costs as much as a solve).
      if (out.stopped && ok) break;
      theta = theta1;
      double worst = kInf;
      // Stopped in the first round: its worst delays from the constraint grid's resolution
      // (refined around its peaks) instead of the 8-times finer grid.
      const int fine = out.stopped ? o.tau_points : 8 * (o.tau_points - 1) + 1;
      const auto peaks = WorstDelays(model, params.FromTheta(theta), taus, fine, &worst);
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
      out.controller = params.FromTheta(theta);
      out.K = out.controller.type == ControllerType::kDynamicOutput ? MatrixXd() : out.controller.StateGain(nominal);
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

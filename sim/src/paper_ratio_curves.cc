#include "tausynth/sim/paper_ratio_curves.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/exact_rms.h"
#include "tausynth/sim/loop_stability.h"

namespace tausynth::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void CheckLoop(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd& K) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument("plant: " + why);
  if (!outputs.IsValid(plant, &why)) throw std::invalid_argument("outputs: " + why);
  if (K.rows() != plant.m() || K.cols() != plant.n() || !K.allFinite())
    throw std::invalid_argument("K: must be m x n and finite");
}

// The exact ratios at one delay (RMS over RMS), NaN where the loop is unstable.
struct ExactRatios {
  Eigen::VectorXd to_zero, to_open;
};

class ExactRatioEvaluator {
 public:
  ExactRatioEvaluator(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd& K,
                      const roads::HarmonicRoadParams& road)
      : plant_(plant), outputs_(outputs), K_(K), road_(road) {
    std::string why;
    if (!road.IsValid(&why)) throw std::invalid_argument("road: " + why);
    zero_ = ExactSteadyStateRms(plant, outputs, K, 0.0, road).rms;
    open_ = ExactSteadyStateRmsOpenLoop(plant, outputs, road).rms;
    DelayMarginOptions mo;
    delay_margin_s_ = ComputeDelayMargin(plant, K, mo).delay_margin_s;
  }
  ExactRatios At(double tau_s) const {
    const ExactRmsResult r = ExactSteadyStateRms(plant_, outputs_, K_, tau_s, road_);
    const Eigen::VectorXd rms = r.stable && r.finite ? r.rms : Eigen::VectorXd::Constant(outputs_.q(), kNaN);
    return {rms.cwiseQuotient(zero_), rms.cwiseQuotient(open_)};
  }
  double delay_margin_s() const { return delay_margin_s_; }

 private:
  const DelayedPlant& plant_;
  const PlantOutputs& outputs_;
  const Eigen::MatrixXd& K_;
  const roads::HarmonicRoadParams& road_;
  Eigen::VectorXd zero_, open_;
  double delay_margin_s_ = 0.0;
};

// The end of [0, τ*] on which holds(τ) is true, τ* <= limit: scan, then bisect. A NaN ratio
// (unstable loop) fails every condition. NaN if it fails at 0.
template <class Holds>
double EndOfInterval(const Holds& holds, double limit_s, double step_s, double resolution_s) {
  if (!holds(0.0)) return kNaN;
  double lo = 0.0;
  double hi = kNaN;
  for (double t = step_s; t < limit_s; t += step_s) {
    if (!holds(t)) {
      hi = t;
      break;
    }
    lo = t;
  }
  if (std::isnan(hi)) {
    if (holds(limit_s)) return limit_s;  // holds on the whole scanned range
    hi = limit_s;
  }
  while (hi - lo > resolution_s) {
    const double mid = 0.5 * (lo + hi);
    (holds(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

PairedRatio RmsRatioOfPairedDraws(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size() || a.size() == 0) throw std::invalid_argument("RmsRatioOfPairedDraws: sizes differ or are 0");
  const double n = static_cast<double>(a.size());
  const double mb = b.mean();
  if (!(mb > 0)) throw std::invalid_argument("RmsRatioOfPairedDraws: mean(b) must be > 0");
  const double R = a.mean() / mb;
  PairedRatio p;
  p.ratio = std::sqrt(R);
  if (a.size() < 2) {
    p.standard_error = kNaN;
    return p;
  }
  const Eigen::ArrayXd d = (a - R * b).array();
  const double sd = std::sqrt((d - d.mean()).square().sum() / (n - 1.0));
  const double se_R = sd / (std::sqrt(n) * mb);
  p.standard_error = p.ratio > 0 ? se_R / (2.0 * p.ratio) : kNaN;
  return p;
}

ExactRatioCurve ComputeExactRatioCurve(const DelayedPlant& plant, const PlantOutputs& outputs,
                                       const Eigen::MatrixXd& K, const roads::HarmonicRoadParams& road,
                                       const std::vector<double>& tau_s) {
  CheckLoop(plant, outputs, K);
  for (double t : tau_s)
    if (!(t >= 0) || !std::isfinite(t)) throw std::invalid_argument("tau_s: every delay must be finite and >= 0");
  const ExactRatioEvaluator ev(plant, outputs, K, road);
  ExactRatioCurve c;
  c.tau_s = tau_s;
  c.names = outputs.names;
  c.delay_margin_s = ev.delay_margin_s();
  c.ratio_to_zero.resize(outputs.q(), tau_s.size());
  c.ratio_to_open.resize(outputs.q(), tau_s.size());
  for (size_t k = 0; k < tau_s.size(); ++k) {
    const ExactRatios r = ev.At(tau_s[k]);
    c.ratio_to_zero.col(k) = r.to_zero;
    c.ratio_to_open.col(k) = r.to_open;
  }
  return c;
}

RatioObservations ComputeRatioObservations(const DelayedPlant& plant, const PlantOutputs& outputs,
                                           const Eigen::MatrixXd& K, const roads::HarmonicRoadParams& road,
                                           double scan_step_s, double resolution_s) {
  CheckLoop(plant, outputs, K);
  if (!(scan_step_s > 0) || !(resolution_s > 0) || !std::isfinite(scan_step_s) || !std::isfinite(resolution_s))
    throw std::invalid_argument("scan_step_s, resolution_s: must be finite and > 0");
  const ExactRatioEvaluator ev(plant, outputs, K, road);
  RatioObservations o;
  o.delay_margin_s = ev.delay_margin_s();
  // Scanned up to the delay margin (where the RMS is unbounded), at most 1 s.
  const double limit = std::isfinite(o.delay_margin_s) ? o.delay_margin_s : 1.0;
  const double threshold = o.ratio_threshold;
  // Comparisons with NaN are false: an unstable loop fails every condition.
  o.no_degradation_until_s = EndOfInterval(
      [&](double t) { return (ev.At(t).to_zero.array() <= threshold).all(); }, limit, scan_step_s, resolution_s);
  o.better_than_open_loop_until_s = EndOfInterval(
      [&](double t) { return (ev.At(t).to_open.array() < 1.0).all(); }, limit, scan_step_s, resolution_s);
  o.accel_ratio_two_at_s = EndOfInterval(
      [&](double t) { return ev.At(t).to_zero(0) < 2.0; }, limit, scan_step_s, resolution_s);
  return o;
}

bool MonteCarloRatioOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (Sg0_m3.empty()) return fail("Sg0_m3: give at least one level");
  for (double s : Sg0_m3)
    if (!(s > 0) || !std::isfinite(s)) return fail("Sg0_m3: every level must be finite and > 0");
  if (tau_s.empty() || tau_s[0] != 0.0) return fail("tau_s: the first delay must be 0 (the reference of J_i(tau)/J_i(0))");
  for (size_t k = 1; k < tau_s.size(); ++k)
    if (!(tau_s[k] > tau_s[k - 1]) || !std::isfinite(tau_s[k])) return fail("tau_s: must be ascending, distinct and finite");
  std::string w;
  if (!road.IsValid(&w)) return fail("road: " + w);
  if (!monte_carlo.IsValid(&w)) return fail("monte_carlo: " + w);
  return true;
}

MonteCarloRatioCurves ComputeMonteCarloRatioCurves(const DelayedPlant& plant, const PlantOutputs& outputs,
                                                   const Eigen::MatrixXd& K,
                                                   const MonteCarloRatioOptions& options) {
  CheckLoop(plant, outputs, K);
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("MonteCarloRatioOptions: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  const int q = outputs.q();
  const int nt = static_cast<int>(options.tau_s.size());
  const int runs = options.monte_carlo.runs;
  std::vector<bool> stable(nt);
  int stable_count = 0;
  for (int k = 0; k < nt; ++k) {
    stable[k] = DelayedLoopStability(plant, K, options.tau_s[k]).stable;
    stable_count += stable[k] ? 1 : 0;
  }
  if (!stable[0]) throw std::invalid_argument("K: the loop is not stable at tau = 0 (no J_i(0))");
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(plant.m(), plant.n());
  const bool open_stable = DelayedLoopStability(plant, K0, 0.0).stable;
  MonteCarloRatioCurves out;
  out.tau_s = options.tau_s;
  out.names = outputs.names;
  out.runs = runs;
  const int levels = static_cast<int>(options.Sg0_m3.size());
  const int total = levels * runs * (stable_count + (open_stable ? 1 : 0));
  int done_before = 0;
  for (int l = 0; l < levels; ++l) {
    MonteCarloRatioLevel lv;
    lv.Sg0_m3 = options.Sg0_m3[l];
    lv.base_seed = DrawSeed(options.monte_carlo.base_seed, static_cast<std::uint64_t>(l));
    roads::HarmonicRoadParams road = options.road;
    road.psd.Sg0_m3 = lv.Sg0_m3;
    MonteCarloOptions mc = options.monte_carlo;
    mc.base_seed = lv.base_seed;  // the same draws for every τ of the level and the open loop
    mc.progress = nullptr;
    if (options.progress) {
      mc.progress = [&options, &done_before, total](int done, int) { options.progress(done_before + done, total); };
    }
    auto run = [&](const Eigen::MatrixXd& gain, double tau) {
      MonteCarloSummary s = RunMonteCarlo(plant, outputs, gain, tau, road, mc);
      done_before += runs;
      out.draws_total += runs;
      return s;
    };
    lv.rms = Eigen::MatrixXd::Constant(q, nt, kNaN);
    lv.ratio_to_zero = lv.ratio_to_zero_se = lv.ratio_to_open = lv.ratio_to_open_se = lv.rms;
    lv.open_loop_rms = Eigen::VectorXd::Constant(q, kNaN);
    Eigen::MatrixXd open_draws;
    if (open_stable) {
      const MonteCarloSummary s = run(K0, 0.0);
      if (s.IsUsable()) {
        lv.open_loop_rms = s.rms;
        open_draws = s.per_draw_mean_square;
      }
    }
    Eigen::MatrixXd zero_draws;
    for (int k = 0; k < nt; ++k) {
      if (!stable[k]) continue;
      const MonteCarloSummary s = run(K, options.tau_s[k]);
      if (!s.IsUsable()) continue;
      if (k == 0) zero_draws = s.per_draw_mean_square;
      if (zero_draws.size() == 0) continue;
      lv.rms.col(k) = s.rms;
      for (int i = 0; i < q; ++i) {
        const Eigen::VectorXd a = s.per_draw_mean_square.row(i).transpose();
        const PairedRatio z = RmsRatioOfPairedDraws(a, zero_draws.row(i).transpose());
        lv.ratio_to_zero(i, k) = z.ratio;
        lv.ratio_to_zero_se(i, k) = z.standard_error;
        if (open_draws.size() > 0) {
          const PairedRatio p = RmsRatioOfPairedDraws(a, open_draws.row(i).transpose());
          lv.ratio_to_open(i, k) = p.ratio;
          lv.ratio_to_open_se(i, k) = p.standard_error;
        }
      }
    }
    out.levels.push_back(std::move(lv));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tausynth::sim

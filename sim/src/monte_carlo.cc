#include "tausynth/sim/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "tausynth/roads/enum_string.h"

namespace tausynth::sim {

std::uint64_t DrawSeed(std::uint64_t base, std::uint64_t i) {
  // Two rounds of SplitMix64's finaliser over (base, i).
  auto mix = [](std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  return mix(mix(base) ^ (i * 0xD1B54A32D192ED03ull + 0x632BE59BD9B4E019ull));
}

bool MonteCarloOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (runs < 1) return fail("runs must be >= 1");
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) return fail("duration_s must be finite and > 0");
  if (threads < 0) return fail("threads must be >= 0");
  if (disturbance_index < 0) return fail("disturbance_index must be >= 0");
  SimulatorOptions s = simulator;
  s.duration_s = duration_s;
  std::string w;
  if (!s.IsValid(&w)) return fail("simulator: " + w);
  return true;
}

std::string ToString(MonteCarloTermination t) {
  switch (t) {
    case MonteCarloTermination::kNotRun: return "not_run";
    case MonteCarloTermination::kCompleted: return "completed";
    case MonteCarloTermination::kSomeDiverged: return "some_diverged";
  }
  return "unknown";
}

MonteCarloTermination MonteCarloTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s,
                               {MonteCarloTermination::kNotRun, MonteCarloTermination::kCompleted,
                                MonteCarloTermination::kSomeDiverged},
                               ToString, "MonteCarloTermination");
}

std::string MonteCarloSummary::BriefReport() const {
  std::ostringstream s;
  s << "monte carlo " << ToString(termination) << ": " << completed << "/" << runs << " draws";
  if (diverged) s << " (" << diverged << " diverged)";
  s << ", " << threads_used << " threads, " << wall_s << " s";
  for (int i = 0; i < rms.size(); ++i)
    s << "; " << (i < static_cast<int>(names.size()) ? names[i] : std::to_string(i)) << " rms " << rms(i);
  if (!message.empty()) s << "; " << message;
  return s.str();
}

MonteCarloSummary RunMonteCarlo(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd& K,
                                double tau_s, const roads::HarmonicRoadParams& road,
                                const MonteCarloOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("RunMonteCarlo: options: " + why);
  if (!road.IsValid(&why)) throw std::invalid_argument("RunMonteCarlo: road: " + why);
  if (!plant.IsValid(&why)) throw std::invalid_argument("RunMonteCarlo: plant: " + why);
  if (!outputs.IsValid(plant, &why)) throw std::invalid_argument("RunMonteCarlo: outputs: " + why);
  if (options.disturbance_index >= plant.p())
    throw std::invalid_argument("RunMonteCarlo: options: disturbance_index must be < p");
  if (K.rows() != plant.m() || K.cols() != plant.n()) throw std::invalid_argument("RunMonteCarlo: K must be m x n");
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s)) throw std::invalid_argument("RunMonteCarlo: tau_s must be finite and >= 0");

  SimulatorOptions so = options.simulator;
  so.duration_s = options.duration_s;
  so.store_outputs = false;
  so.store_states = false;
  const double h = 0.5 * so.dt_s;
  const long steps = static_cast<long>(std::ceil(so.duration_s / so.dt_s - 1e-9));

  const int R = options.runs;
  const int q = outputs.q();
  const int p = plant.p();
  std::vector<std::uint64_t> seeds(R);
  for (int i = 0; i < R; ++i) seeds[i] = DrawSeed(options.base_seed, static_cast<std::uint64_t>(i));
  Eigen::MatrixXd ms(q, R), peak(q, R);
  std::vector<char> ok(R, 0);

  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, R);

  std::atomic<int> next{0};
  std::mutex progress_mutex;
  int done = 0;
  std::exception_ptr error;
  std::mutex error_mutex;

  auto worker = [&]() {
    try {
      for (;;) {
        const int i = next.fetch_add(1);
        if (i >= R) break;
        roads::HarmonicRoad r(road, seeds[i]);
        long M = 0;
        Eigen::MatrixXd W;
        bool periodic;
        if (r.PeriodInSteps(h, &M)) {
          // One exact period by FFT; the simulator wraps around it (../shared/paper/NOTES.md item 6).
          W = Eigen::MatrixXd::Zero(p, M);
          W.row(options.disturbance_index) = r.SamplePeriod(roads::RoadQuantity::kVelocity, M).transpose();
          periodic = true;
        } else {
          W = Eigen::MatrixXd::Zero(p, 2 * steps + 1);
          W.row(options.disturbance_index) =
              r.Sample(roads::RoadQuantity::kVelocity, 0.0, h, 2 * steps + 1).transpose();
          periodic = false;
        }
        const Disturbance w = Disturbance::FromSamples(std::move(W), h, periodic);
        const SimulationResult res = Simulate(plant, outputs, K, tau_s, w, so);
        ok[i] = res.IsUsable() ? 1 : 0;
        if (ok[i]) {
          ms.col(i) = res.metrics.mean_square;
          peak.col(i) = res.metrics.peak_abs;
        } else {
          ms.col(i).setConstant(std::numeric_limits<double>::quiet_NaN());
          peak.col(i).setConstant(std::numeric_limits<double>::quiet_NaN());
        }
        std::lock_guard<std::mutex> lock(progress_mutex);
        ++done;
        if (options.progress) options.progress(done, R);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(R);  // stop the others
    }
  };
  if (threads == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);

  // Reduction in draw order: identical for any thread count.
  MonteCarloSummary s;
  s.runs = R;
  s.threads_used = threads;
  s.names = outputs.names;
  s.seeds = seeds;
  s.per_draw_mean_square = ms;
  s.mean_square = Eigen::VectorXd::Zero(q);
  s.mean_square_std = Eigen::VectorXd::Zero(q);
  s.rms_mean = Eigen::VectorXd::Zero(q);
  s.rms_std = Eigen::VectorXd::Zero(q);
  s.rms_min = Eigen::VectorXd::Constant(q, std::numeric_limits<double>::infinity());
  s.rms_max = Eigen::VectorXd::Constant(q, -std::numeric_limits<double>::infinity());
  s.peak_abs = Eigen::VectorXd::Zero(q);
  for (int i = 0; i < R; ++i) {
    if (!ok[i]) {
      ++s.diverged;
      continue;
    }
    ++s.completed;
    for (int j = 0; j < q; ++j) {
      const double r = std::sqrt(ms(j, i));
      s.mean_square(j) += ms(j, i);
      s.rms_mean(j) += r;
      s.rms_min(j) = std::min(s.rms_min(j), r);
      s.rms_max(j) = std::max(s.rms_max(j), r);
      s.peak_abs(j) = std::max(s.peak_abs(j), peak(j, i));
    }
  }
  if (s.completed > 0) {
    s.mean_square /= s.completed;
    s.rms_mean /= s.completed;
    if (s.completed > 1) {
      for (int i = 0; i < R; ++i) {
        if (!ok[i]) continue;
        for (int j = 0; j < q; ++j) {
          s.mean_square_std(j) += (ms(j, i) - s.mean_square(j)) * (ms(j, i) - s.mean_square(j));
          const double d = std::sqrt(ms(j, i)) - s.rms_mean(j);
          s.rms_std(j) += d * d;
        }
      }
      s.mean_square_std = (s.mean_square_std / (s.completed - 1)).cwiseSqrt();
      s.rms_std = (s.rms_std / (s.completed - 1)).cwiseSqrt();
    }
  } else {
    s.mean_square.setConstant(std::numeric_limits<double>::quiet_NaN());
    s.rms_mean = s.mean_square;
    s.rms_min = s.mean_square;
    s.rms_max = s.mean_square;
  }
  s.rms = s.mean_square.cwiseSqrt();
  if (s.diverged == 0) {
    s.termination = MonteCarloTermination::kCompleted;
  } else {
    s.termination = MonteCarloTermination::kSomeDiverged;
    s.message = std::to_string(s.diverged) + " of " + std::to_string(R) +
                " draws diverged: the closed loop is not stable at this delay";
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return s;
}

}  // namespace tausynth::sim

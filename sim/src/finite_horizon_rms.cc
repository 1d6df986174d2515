#include "tausynth/sim/finite_horizon_rms.h"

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

bool FiniteHorizonRmsOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(horizon_s > 0.0) || !std::isfinite(horizon_s)) return fail("horizon_s must be finite and > 0");
  if (threads < 0) return fail("threads must be >= 0");
  if (disturbance_index < 0) return fail("disturbance_index must be >= 0");
  SimulatorOptions s = simulator;
  s.duration_s = horizon_s;
  s.metrics_start_s = 0.0;
  std::string w;
  if (!s.IsValid(&w)) return fail("simulator: " + w);
  return true;
}

std::string ToString(FiniteHorizonTermination t) {
  switch (t) {
    case FiniteHorizonTermination::kNotRun: return "not_run";
    case FiniteHorizonTermination::kCompleted: return "completed";
    case FiniteHorizonTermination::kDiverged: return "diverged";
  }
  return "unknown";
}

FiniteHorizonTermination FiniteHorizonTerminationFromString(const std::string& s) {
  return roads::EnumFromString(s,
                               {FiniteHorizonTermination::kNotRun, FiniteHorizonTermination::kCompleted,
                                FiniteHorizonTermination::kDiverged},
                               ToString, "FiniteHorizonTermination");
}

int FiniteHorizonRmsResult::Index(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

std::string FiniteHorizonRmsResult::BriefReport() const {
  std::ostringstream s;
  s << "finite-horizon rms " << ToString(termination) << ": T = " << horizon_s << " s, " << harmonics
    << " harmonics, " << simulations << " runs";
  if (diverged) s << " (" << diverged << " diverged)";
  s << ", " << threads_used << " threads, " << wall_s << " s";
  for (int i = 0; i < rms.size(); ++i) {
    s << "; " << (i < static_cast<int>(names.size()) ? names[i] : std::to_string(i)) << " rms " << rms(i);
    if (i < steady_state.rms.size()) s << " (steady " << steady_state.rms(i) << ")";
  }
  if (!message.empty()) s << "; " << message;
  return s.str();
}

namespace {

// period_s > 0 promises that every ω_n is a whole multiple of 2π / period_s (Eq. 32), which
// allows one period of samples to be wrapped; 0 means no such promise.
FiniteHorizonRmsResult Evaluate(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd& K,
                                double tau_s, const Eigen::VectorXd& a, const Eigen::VectorXd& omega,
                                double period_s, const FiniteHorizonRmsOptions& options) {
  const auto t_start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("FiniteHorizonRms: options: " + why);
  if (!plant.IsValid(&why)) throw std::invalid_argument("FiniteHorizonRms: plant: " + why);
  if (!outputs.IsValid(plant, &why)) throw std::invalid_argument("FiniteHorizonRms: outputs: " + why);
  if (options.disturbance_index >= plant.p())
    throw std::invalid_argument("FiniteHorizonRms: options: disturbance_index must be < p");
  if (K.rows() != plant.m() || K.cols() != plant.n()) throw std::invalid_argument("FiniteHorizonRms: K must be m x n");
  if (!K.allFinite()) throw std::invalid_argument("FiniteHorizonRms: K must be finite");
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s))
    throw std::invalid_argument("FiniteHorizonRms: tau_s must be finite and >= 0");
  if (a.size() != omega.size())
    throw std::invalid_argument("FiniteHorizonRms: w_amplitudes and omegas_rad_s differ in size");
  if (a.size() == 0) throw std::invalid_argument("FiniteHorizonRms: w_amplitudes must not be empty");
  if (!a.allFinite()) throw std::invalid_argument("FiniteHorizonRms: w_amplitudes must be finite");
  for (int k = 0; k < omega.size(); ++k)
    if (!(omega(k) > 0.0) || !std::isfinite(omega(k)))
      throw std::invalid_argument("FiniteHorizonRms: omegas_rad_s must be finite and > 0");

  SimulatorOptions so = options.simulator;
  so.duration_s = options.horizon_s;
  so.store_outputs = false;
  so.store_states = false;
  so.metrics_start_s = 0.0;  // Eqs. (33)–(35) integrate from t = 0
  const double h = 0.5 * so.dt_s;  // the simulator needs w at every step and half step
  const long steps = static_cast<long>(std::ceil(so.duration_s / so.dt_s - 1e-9));

  // One period of samples when dt/2 divides it (the same test as HarmonicRoad::PeriodInSteps);
  // otherwise a record covering [0, T].
  long S = 2 * steps + 1;
  bool periodic = false;
  if (period_s > 0.0) {
    const double r = period_s / h;
    const double M = std::round(r);
    if (M >= 1.0 && std::abs(r - M) <= 1e-9 * r) {
      S = static_cast<long>(M);
      periodic = true;
    }
  }

  const int N = static_cast<int>(a.size());
  const int q = outputs.q();
  const int p = plant.p();
  const int idx = options.disturbance_index;
  // Column 2n: response to cos(ω_n t); column 2n+1: to sin(ω_n t). Unit amplitude: the loop is
  // linear, so a_n enters only as a_n² in the final sum.
  Eigen::MatrixXd ms(q, 2 * N);
  std::vector<char> ok(2 * N, 0);
  std::vector<double> t_end(2 * N, 0.0);

  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::clamp(threads, 1, 2 * N);

  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    try {
      for (;;) {
        const int j = next.fetch_add(1);
        if (j >= 2 * N) break;
        const int n = j / 2;
        const bool use_sin = (j % 2) == 1;
        Eigen::MatrixXd W = Eigen::MatrixXd::Zero(p, S);
        for (long k = 0; k < S; ++k) {
          const double phase = omega(n) * (static_cast<double>(k) * h);
          W(idx, k) = use_sin ? std::sin(phase) : std::cos(phase);
        }
        const Disturbance w = Disturbance::FromSamples(std::move(W), h, periodic);
        const SimulationResult res = Simulate(plant, outputs, K, tau_s, w, so);
        ok[j] = res.IsUsable() ? 1 : 0;
        t_end[j] = res.t_end_s;
        if (ok[j]) {
          ms.col(j) = res.metrics.mean_square;
        } else {
          ms.col(j).setConstant(std::numeric_limits<double>::quiet_NaN());
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next.store(2 * N);  // stop the others
    }
  };
  // Even one worker runs on its own thread. Each run allocates a few hundred kB (the simulator
  // forms B1·W over the samples) and frees it; on the calling thread's (main) malloc arena that
  // memory went back to the kernel after every run, and the page faults made a single-threaded
  // evaluation ~4x slower than on a spawned thread (measured, 400 runs of 5 s: 0.9 s wall of
  // which 0.88 s system time, against 0.2 s wall and 0.01 s system time).
  std::vector<std::thread> pool;
  pool.reserve(threads);
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  FiniteHorizonRmsResult r;
  r.names = outputs.names;
  r.harmonics = N;
  r.steps = steps;
  r.threads_used = threads;
  r.horizon_s = t_end[0];
  r.unit_mean_square.resize(q, N);
  r.mean_square = Eigen::VectorXd::Zero(q);
  for (int n = 0; n < N; ++n) {
    // E_φ[(c cos φ − s sin φ)²] = (c² + s²)/2 at every t, hence also for the time average.
    r.unit_mean_square.col(n) = 0.5 * (ms.col(2 * n) + ms.col(2 * n + 1));
    // Harmonics are independent in expectation: their contributions add (index order, so the
    // sum does not depend on the thread count).
    r.mean_square += (a(n) * a(n)) * r.unit_mean_square.col(n);
  }
  r.simulations = 2 * N;
  for (int j = 0; j < 2 * N; ++j)
    if (!ok[j]) ++r.diverged;
  if (r.diverged == 0) {
    r.termination = FiniteHorizonTermination::kCompleted;
  } else {
    r.termination = FiniteHorizonTermination::kDiverged;
    r.message = std::to_string(r.diverged) + " of " + std::to_string(2 * N) +
                " runs diverged: the loop grows past the divergence bound within T, or (a stiff loop "
                "with a delay) the step does not resolve it";
    r.mean_square.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  r.rms = r.mean_square.cwiseSqrt();
  r.steady_state = ExactSteadyStateRms(plant, outputs, K, tau_s, a, omega, idx);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return r;
}

}  // namespace

FiniteHorizonRmsResult FiniteHorizonRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                        const Eigen::MatrixXd& K, double tau_s, const Eigen::VectorXd& w_amplitudes,
                                        const Eigen::VectorXd& omegas_rad_s, const FiniteHorizonRmsOptions& options) {
  return Evaluate(plant, outputs, K, tau_s, w_amplitudes, omegas_rad_s, 0.0, options);
}

FiniteHorizonRmsResult FiniteHorizonRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                        const Eigen::MatrixXd& K, double tau_s, const roads::HarmonicRoadParams& road,
                                        const FiniteHorizonRmsOptions& options) {
  std::string why;
  if (!road.IsValid(&why)) throw std::invalid_argument("FiniteHorizonRms: road: " + why);
  // w = ż_r: harmonic n of Eq. (32) has velocity amplitude s_n · n ω0 at ω_n = n ω0.
  const Eigen::VectorXd omega = roads::HarmonicFrequencies(road);
  const Eigen::VectorXd a = roads::HarmonicAmplitudes(road).cwiseProduct(omega);
  return Evaluate(plant, outputs, K, tau_s, a, omega, road.period_s(), options);
}

FiniteHorizonRmsResult FiniteHorizonRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                        const Eigen::MatrixXd& K, double tau_s, const roads::HarmonicRoadParams& road,
                                        double horizon_s, const SimulatorOptions& simulator, int threads) {
  FiniteHorizonRmsOptions o;
  o.horizon_s = horizon_s;
  o.simulator = simulator;
  o.threads = threads;
  return FiniteHorizonRms(plant, outputs, K, tau_s, road, o);
}

}  // namespace tausynth::sim

// The time-domain simulator against the frequency-domain validators: the delay margin decides
// whether a pulse response decays or grows (and the rightmost root predicts how fast), and the
// H∞ norm equals the steady-state amplitude ratio of a long sine at the peak frequency.

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tausynth/roads/pi.h"
#include "tausynth/sim/characteristic_roots.h"
#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/delay_margin.h"
#include "tausynth/sim/hinf_norm.h"
#include "tausynth/sim/quarter_car.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::sim {
namespace {

using roads::kPi;

Eigen::MatrixXd Row(std::initializer_list<double> v) {
  Eigen::MatrixXd K(1, static_cast<int>(v.size()));
  int i = 0;
  for (double x : v) K(0, i++) = x;
  return K;
}

const Eigen::MatrixXd kKI = PaperControllerI();
const Eigen::MatrixXd kKII = PaperControllerII();

// A road-velocity pulse: one period of a (1 − cos) bump of height 5 cm over 0.2 s, differentiated.
Disturbance Pulse() {
  return Disturbance::FromScalarFunction([](double t) {
    const double T = 0.2, h = 0.05;
    return (t > 0 && t < T) ? 0.5 * h * (2 * kPi / T) * std::sin(2 * kPi * t / T) : 0.0;
  });
}

// max ‖x(t)‖ over the stored samples with t in [a, b].
double MaxNormIn(const SimulationResult& r, double a, double b) {
  double m = 0.0;
  for (int k = 0; k < r.t_s.size(); ++k)
    if (r.t_s(k) >= a && r.t_s(k) <= b) m = std::max(m, r.x.col(k).norm());
  return m;
}

struct Envelope {
  bool completed = false;
  double early = 0.0, late = 0.0, rate = 0.0;  // measured growth rate, 1/s
};

// Pulse response at τ; envelope maxima over two one-window-wide intervals, Δ apart.
Envelope PulseEnvelope(const Eigen::MatrixXd& K, double tau, double t1, double t2, double window) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  SimulatorOptions o;
  o.dt_s = 1e-3;
  o.duration_s = t2 + window;
  o.store_outputs = false;
  o.store_states = true;
  o.output_stride = 2;
  const SimulationResult r = Simulate(g, QuarterCarOutputs(p), K, tau, Pulse(), o);
  Envelope e;
  e.completed = r.IsUsable();
  if (!e.completed) return e;
  e.early = MaxNormIn(r, t1, t1 + window);
  e.late = MaxNormIn(r, t2, t2 + window);
  e.rate = std::log(e.late / e.early) / (t2 - t1);
  return e;
}

class MarginInTime : public ::testing::TestWithParam<int> {};

TEST_P(MarginInTime, BoundedJustBelowAndGrowingJustAboveTheMargin) {
  const Eigen::MatrixXd K = GetParam() == 0 ? kKI : kKII;
  const DelayedPlant g = QuarterCarPlant(QuarterCarParams());
  DelayMarginOptions mo;
  mo.tau_max_s = 0.3;
  const DelayMarginResult dm = ComputeDelayMargin(g, K, mo);
  ASSERT_TRUE(dm.summary.IsUsable());
  const double ts = dm.delay_margin_s;
  ASSERT_TRUE(std::isfinite(ts));
  for (double f : {0.95, 1.05}) {
    const double tau = f * ts;
    const double abscissa = RightmostRoots(g, K, tau).spectral_abscissa;
    // Windows: after the pulse transient (fast modes gone), two dominant-mode periods wide.
    double w_min = dm.crossing_frequencies_rad_s.front();
    const double window = 2.0 * 2 * kPi / w_min;
    const double t1 = 8.0 / std::max(std::abs(abscissa), 0.5), t2 = t1 + 6.0 / std::abs(abscissa);
    const Envelope e = PulseEnvelope(K, tau, t1, t2, window);
    std::printf("%s, tau = %.3f tau* = %.5f s: envelope %.3g -> %.3g, rate %.4f 1/s, rightmost root %.4f 1/s\n",
                GetParam() == 0 ? "Controller I" : "Controller II", f, tau, e.early, e.late, e.rate, abscissa);
    ASSERT_TRUE(e.completed);
    if (f < 1) {
      EXPECT_LT(e.late, 0.05 * e.early);  // decays: e^{−6} ≈ 0.0025 predicted
      EXPECT_LT(abscissa, 0.0);
    } else {
      EXPECT_GT(e.late, 20.0 * e.early);  // grows: e^{+6} ≈ 400 predicted
      EXPECT_GT(abscissa, 0.0);
    }
    // The measured rate is the rightmost root's real part.
    EXPECT_NEAR(e.rate, abscissa, 0.05 * std::abs(abscissa));
  }
}

INSTANTIATE_TEST_SUITE_P(BothGains, MarginInTime, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& i) { return i.param == 0 ? "ControllerI" : "ControllerII"; });

// Steady-state amplitude of each output under w = sin(ωt), by least squares on a, b, c in
// y ≈ a sin ωt + b cos ωt + c over whole periods after the transient.
Eigen::VectorXd SineAmplitudes(const Eigen::MatrixXd& K, double tau, double omega, double settle_s, int periods) {
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  const double period = 2 * kPi / omega;
  SimulatorOptions o;
  o.dt_s = std::min(1e-3, period / 200);
  o.duration_s = settle_s + periods * period;
  const SimulationResult r =
      Simulate(g, z, K, tau, Disturbance::FromScalarFunction([omega](double t) { return std::sin(omega * t); }), o);
  EXPECT_TRUE(r.IsUsable()) << r.BriefReport();
  Eigen::VectorXd amp(z.q());
  std::vector<int> idx;
  for (int k = 0; k < r.t_s.size(); ++k)
    if (r.t_s(k) >= r.t_end_s - periods * period + 1e-12) idx.push_back(k);
  Eigen::MatrixXd Phi(idx.size(), 3);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const double t = r.t_s(idx[i]);
    Phi.row(i) << std::sin(omega * t), std::cos(omega * t), 1.0;
  }
  for (int j = 0; j < z.q(); ++j) {
    Eigen::VectorXd y(idx.size());
    for (std::size_t i = 0; i < idx.size(); ++i) y(i) = r.y(j, idx[i]);
    const Eigen::Vector3d c = Phi.colPivHouseholderQr().solve(y);
    amp(j) = std::hypot(c(0), c(1));
  }
  return amp;
}

TEST(TimeVsFrequency, HinfNormIsTheSteadyStateSineGainAtThePeak) {
  // p = 1: σ_max(H(jω)) = ‖H(jω)‖₂, the 2-norm across outputs of the per-output amplitudes.
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  struct Case { const char* name; Eigen::MatrixXd K; double tau; };
  for (const Case& c : {Case{"Controller I", kKI, 0.0}, Case{"Controller I", kKI, 0.1}}) {
    const HinfNormResult h = DelayedHinfNorm(g, z, c.K, c.tau);
    ASSERT_EQ(h.summary.termination, HinfNormTermination::kSuccess);
    ASSERT_GT(h.peak_omega_rad_s, 0.0);
    const double settle = 12.0 / std::abs(h.spectral_abscissa);
    const Eigen::VectorXd amp = SineAmplitudes(c.K, c.tau, h.peak_omega_rad_s, settle, 20);
    const Eigen::VectorXcd H = ClosedLoopResponse(g, z, c.K, c.tau, h.peak_omega_rad_s).col(0);
    std::printf("%s, tau %.2f s: H-inf norm %.6f at %.4f rad/s; time-domain gain %.6f (per output", c.name, c.tau,
                h.norm, h.peak_omega_rad_s, amp.norm());
    for (int j = 0; j < amp.size(); ++j) std::printf(" %.5f/%.5f", amp(j), std::abs(H(j)));
    std::printf(")\n");
    EXPECT_NEAR(amp.norm(), h.norm, 0.01 * h.norm);
    for (int j = 0; j < amp.size(); ++j) EXPECT_NEAR(amp(j), std::abs(H(j)), 0.01 * h.norm);
    if (c.tau == 0.0) {
      const HinfNormResult ham = DelayFreeHinfNormHamiltonian(g, z, c.K);
      EXPECT_NEAR(h.norm, ham.norm, 1e-3 * ham.norm);
    }
  }
}

TEST(TimeVsFrequency, ControllerIIPeakIsTheDcGainOfAConstantRoadVelocity) {
  // Controller II's sup is at ω = 0: a constant road velocity (a ramp road) gives a constant z
  // whose norm is the DC gain; checked with a step in w, after the transient.
  const QuarterCarParams p;
  const DelayedPlant g = QuarterCarPlant(p);
  const PlantOutputs z = QuarterCarPerformance(p, 21.0, 42.0);
  const HinfNormResult h = DelayedHinfNorm(g, z, kKII, 0.0);
  ASSERT_EQ(h.peak_omega_rad_s, 0.0);
  SimulatorOptions o;
  o.duration_s = 12.0 / std::abs(h.spectral_abscissa);
  const SimulationResult r = Simulate(g, z, kKII, 0.0, Disturbance::FromScalarFunction([](double) { return 1.0; }), o);
  ASSERT_TRUE(r.IsUsable());
  const double gain = r.y.col(r.y.cols() - 1).norm();
  std::printf("Controller II: H-inf norm %.6f at DC; steady-state step gain %.6f\n", h.norm, gain);
  EXPECT_NEAR(gain, h.norm, 0.01 * h.norm);
}

}  // namespace
}  // namespace tausynth::sim

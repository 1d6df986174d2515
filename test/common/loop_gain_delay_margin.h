#pragma once
// A reference delay margin for tests, written from the definition and sharing no code with
// sim/src/delay_margin.cc. For one input (m = 1) the characteristic function of
// ẋ = A x + B2 K x(t − τ) factors as
//   det(sI − A − B2 K e^{−sτ}) = det(sI − A) · (1 − g(s) e^{−sτ}),  g(s) = K (sI − A)⁻¹ B2,
// so a root sits at s = jω exactly when |g(jω)| = 1 and ωτ = arg g(jω) + 2πk. For a loop that is
// stable at τ = 0 the delay margin is the smallest such τ: min over the crossing frequencies of
// arg g(jω) / ω with arg in [0, 2π). The crossings are found by a dense log-spaced scan of
// |g(jω)| − 1 and bisection of every sign change.

#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace tausynth::test_support {

struct LoopGainCrossing {
  double omega_rad_s = 0.0;
  double phase_rad = 0.0;  ///< arg g(jω) in [0, 2π)
  double tau_s = 0.0;      ///< phase_rad / omega_rad_s (branch k = 0)
};

struct LoopGainDelayMargin {
  double tau_s = std::numeric_limits<double>::infinity();  ///< +inf: |g| never crosses 1
  double omega_rad_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<LoopGainCrossing> crossings;
};

/// g(jω) = K (jωI − A)⁻¹ B2 for K 1×n, B2 n×1.
inline std::complex<double> SingleInputLoopGain(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B2,
                                                const Eigen::MatrixXd& K, double omega) {
  using C = std::complex<double>;
  const int n = static_cast<int>(A.rows());
  const Eigen::MatrixXcd M = C(0.0, omega) * Eigen::MatrixXcd::Identity(n, n) - A.cast<C>();
  const Eigen::VectorXcd x = M.fullPivLu().solve(B2.col(0).cast<C>());
  return (K.row(0).cast<C>() * x)(0);
}

/// The scan covers [ω_max · 1e−9, ω_max] with ω_max = 2 (‖A‖_F + ‖K‖_F ‖B2‖_F): beyond
/// ‖A‖ + ‖K‖‖B2‖, |g(jω)| ≤ ‖K‖‖B2‖ / (ω − ‖A‖) < 1, so no crossing is missed at the top.
inline LoopGainDelayMargin SingleInputDelayMargin(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B2,
                                                  const Eigen::MatrixXd& K, int points = 200000) {
  const double two_pi = 2.0 * std::acos(-1.0);
  const double w_max = 2.0 * (A.norm() + K.norm() * B2.norm());
  const double w_min = 1e-9 * w_max;
  auto f = [&](double w) { return std::abs(SingleInputLoopGain(A, B2, K, w)) - 1.0; };
  LoopGainDelayMargin r;
  double w0 = w_min, f0 = f(w0);
  for (int i = 1; i < points; ++i) {
    const double w1 = w_min * std::pow(w_max / w_min, static_cast<double>(i) / (points - 1));
    const double f1 = f(w1);
    if ((f0 < 0.0) != (f1 < 0.0)) {
      double lo = w0, hi = w1, flo = f0;
      while (hi - lo > 1e-15 * hi) {
        const double mid = 0.5 * (lo + hi), fm = f(mid);
        if ((fm < 0.0) == (flo < 0.0)) {
          lo = mid;
          flo = fm;
        } else {
          hi = mid;
        }
      }
      LoopGainCrossing c;
      c.omega_rad_s = 0.5 * (lo + hi);
      double phase = std::arg(SingleInputLoopGain(A, B2, K, c.omega_rad_s));
      if (phase < 0.0) phase += two_pi;
      c.phase_rad = phase;
      c.tau_s = phase / c.omega_rad_s;
      r.crossings.push_back(c);
      if (c.tau_s < r.tau_s) {
        r.tau_s = c.tau_s;
        r.omega_rad_s = c.omega_rad_s;
      }
    }
    w0 = w1;
    f0 = f1;
  }
  return r;
}

}  // namespace tausynth::test_support

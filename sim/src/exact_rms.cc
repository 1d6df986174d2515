#include "tausynth/sim/exact_rms.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "tausynth/sim/closed_loop_response.h"
#include "tausynth/sim/loop_stability.h"

namespace tausynth::sim {

int ExactRmsResult::Index(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

ExactRmsResult Evaluate(const DelayedPlant& plant, const PlantOutputs& outputs, const Eigen::MatrixXd* K,
                        double tau_s, const Eigen::VectorXd& a, const Eigen::VectorXd& omega, int idx) {
  std::string why;
  if (!plant.IsValid(&why)) throw std::invalid_argument("ExactSteadyStateRms: plant: " + why);
  if (!outputs.IsValid(plant, &why)) throw std::invalid_argument("ExactSteadyStateRms: outputs: " + why);
  if (K && (K->rows() != plant.m() || K->cols() != plant.n()))
    throw std::invalid_argument("ExactSteadyStateRms: K must be m x n");
  if (!(tau_s >= 0.0) || !std::isfinite(tau_s))
    throw std::invalid_argument("ExactSteadyStateRms: tau_s must be finite and >= 0");
  if (a.size() != omega.size())
    throw std::invalid_argument("ExactSteadyStateRms: w_amplitudes and omegas_rad_s differ in size");
  if (idx < 0 || idx >= plant.p())
    throw std::invalid_argument("ExactSteadyStateRms: disturbance_index must be in [0, p)");
  ExactRmsResult r;
  r.names = outputs.names;
  r.mean_square = Eigen::VectorXd::Zero(outputs.q());
  // No steady state without asymptotic stability (the loop of Eq. 4 at this τ, or A itself).
  const LoopStability st =
      DelayedLoopStability(plant, K ? *K : Eigen::MatrixXd::Zero(plant.m(), plant.n()), K ? tau_s : 0.0);
  r.stable = st.stable;
  r.spectral_abscissa = st.spectral_abscissa;
  r.delay_margin_s = st.delay_margin_s;
  if (!r.stable) {
    r.finite = false;
    r.mean_square.setConstant(std::numeric_limits<double>::quiet_NaN());
    r.rms = r.mean_square;
    return r;
  }
  // Only column idx of H is needed: restrict B1 and E to that channel.
  DelayedPlant g = plant;
  g.B1 = plant.B1.col(idx);
  PlantOutputs o = outputs;
  o.E = outputs.E.col(idx);
  const Eigen::MatrixXd K0 = Eigen::MatrixXd::Zero(g.m(), g.n());
  FrequencyResponse response(g, o, K ? *K : K0, K ? tau_s : 0.0);
  for (int n = 0; n < a.size(); ++n) {
    const Eigen::MatrixXcd& H = response.At(omega(n));
    for (int i = 0; i < o.q(); ++i) {
      // A cosine of amplitude a|H| has mean square a²|H|²/2 over whole periods.
      const double mag2 = std::norm(H(i, 0));
      if (!std::isfinite(mag2)) r.finite = false;
      r.mean_square(i) += 0.5 * a(n) * a(n) * mag2;
    }
  }
  r.rms = r.mean_square.cwiseSqrt();
  return r;
}

Eigen::VectorXd VelocityAmplitudes(const roads::HarmonicRoadParams& road) {
  // w = ż_r: harmonic n of Eq. (32) has velocity amplitude s_n · n ω0.
  return roads::HarmonicAmplitudes(road).cwiseProduct(roads::HarmonicFrequencies(road));
}

}  // namespace

ExactRmsResult ExactSteadyStateRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                   const Eigen::MatrixXd& K, double tau_s, const Eigen::VectorXd& w_amplitudes,
                                   const Eigen::VectorXd& omegas_rad_s, int disturbance_index) {
  return Evaluate(plant, outputs, &K, tau_s, w_amplitudes, omegas_rad_s, disturbance_index);
}

ExactRmsResult ExactSteadyStateRms(const DelayedPlant& plant, const PlantOutputs& outputs,
                                   const Eigen::MatrixXd& K, double tau_s, const roads::HarmonicRoadParams& road,
                                   int disturbance_index) {
  return Evaluate(plant, outputs, &K, tau_s, VelocityAmplitudes(road), roads::HarmonicFrequencies(road),
                  disturbance_index);
}

ExactRmsResult ExactSteadyStateRmsOpenLoop(const DelayedPlant& plant, const PlantOutputs& outputs,
                                           const roads::HarmonicRoadParams& road, int disturbance_index) {
  return Evaluate(plant, outputs, nullptr, 0.0, VelocityAmplitudes(road), roads::HarmonicFrequencies(road),
                  disturbance_index);
}

}  // namespace tausynth::sim

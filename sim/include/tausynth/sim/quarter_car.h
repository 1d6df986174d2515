#pragma once
/// \file quarter_car.h
/// The quarter-car physics (Eqs. 1-3, with the m_u correction of ../shared/paper/NOTES.md item 1).
/// States x = [z_s − z_u, z_u − z_r, ż_s, ż_u] (Eq. 2), disturbance w = ż_r (road velocity),
/// input u = actuator force in N, acting between the masses.

#include <string>

#include <Eigen/Dense>

#include "tausynth/sim/delayed_plant.h"

namespace tausynth::sim {

/// Quarter-car parameters in SI units. Defaults are the paper's values (Section 5).
struct QuarterCarParams {
  double ms_kg = 972.2;         ///< sprung mass
  double mu_kg = 113.6;         ///< unsprung mass
  double ks_N_per_m = 42719.6;  ///< suspension stiffness
  double cs_Ns_per_m = 1095.0;  ///< suspension damping
  double kt_N_per_m = 101115.0; ///< tyre stiffness
  double ct_Ns_per_m = 14.6;    ///< tyre damping
  /// Masses and stiffnesses > 0, dampings >= 0, all finite.
  bool IsValid(std::string* why) const;
};

/// A, B1, B2 of Eq. (3) with row 4 over m_u (../shared/paper/NOTES.md item 1).
DelayedPlant QuarterCarPlant(const QuarterCarParams& p);

/// The physical outputs, in this order: accel (ẋ3, m/s²), susp_defl (x1, m), tyre_defl (x2, m),
/// force (u(t − τ), N).
PlantOutputs QuarterCarOutputs(const QuarterCarParams& p);

/// The H∞ performance output of Eq. (5): z = [ẋ3; α x1; β x2] = C1 x + D12 u(t − τ).
PlantOutputs QuarterCarPerformance(const QuarterCarParams& p, double alpha, double beta);

/// The paper's published gains (Section 5), 1 x 4 on the states of Eq. (2), in N/m, N/m, N s/m,
/// N s/m. Controller I (Theorem 1, γ = 11 at τ̄ = 26 ms):
/// K = 10⁴ × [−0.3292 −0.6361 −1.0125 −0.0020].
Eigen::MatrixXd PaperControllerI();
/// Controller II (the bounded real lemma, the delay ignored): K = 10⁴ × [−8.9220 −0.1447 −3.6650 0.1491].
Eigen::MatrixXd PaperControllerII();

}  // namespace tausynth::sim

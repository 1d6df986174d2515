#pragma once
/// \file closed_loop_response.h
/// Frequency response of the delayed closed loop u(t) = K x(t), from w to y = C x + D u(t−τ) + E w:
///   H(jω) = (C + D K e^{−jωτ}) (jωI − A − B2 K e^{−jωτ})⁻¹ B1 + E.
/// Shared by the H∞ norm, the exact RMS at the harmonics of Eq. (32), and the sine tests.

#include <complex>

#include <Eigen/Dense>

#include "tausynth/sim/delayed_plant.h"

namespace tausynth::sim {

/// H(jω), q x p. Precondition: K is m x n, ω finite, τ >= 0. If jω is a root of the
/// characteristic equation the result is not finite.
Eigen::MatrixXcd ClosedLoopResponse(const DelayedPlant& plant, const PlantOutputs& out,
                                    const Eigen::MatrixXd& K, double tau_s, double omega_rad_s);

/// The open-loop (u = 0) response C (jωI − A)⁻¹ B1 + E.
Eigen::MatrixXcd OpenLoopResponse(const DelayedPlant& plant, const PlantOutputs& out,
                                  double omega_rad_s);

}  // namespace tausynth::sim

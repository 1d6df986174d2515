#pragma once
/// \file closed_loop_response.h
/// Frequency response of the delayed closed loop u(t) = K x(t), from w to y = C x + D u(t−τ) + E w:
///   H(jω) = (C + D K e^{−jωτ}) (jωI − A − B2 K e^{−jωτ})⁻¹ B1 + E.
/// Shared by the H∞ norm, the exact RMS at the harmonics of Eq. (32), and the sine tests.

#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/sim/delayed_plant.h"

namespace tausynth::sim {

/// H(jω) = (C + Cd e^{−jωτ}) (jωI − A − Ad e^{−jωτ})⁻¹ B + E at many ω, for one loop: the
/// matrices are set once, and each evaluation reuses one workspace (no allocation). The solve is
/// an LU factorisation with partial pivoting on |Re| + |Im| (LAPACK's zgetrf pivots the same
/// way), with the pivots inverted once instead of a complex division per entry. The closed loop
/// of ClosedLoopResponse is Ad = B2 K, Cd = D K; the open loop Ad = 0, Cd = 0.
class FrequencyResponse {
 public:
  /// A, Ad n x n; B n x p; C, Cd q x n; E q x p; τ >= 0 finite.
  FrequencyResponse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& B,
                    const Eigen::MatrixXd& C, const Eigen::MatrixXd& Cd, const Eigen::MatrixXd& E, double tau_s);
  /// The closed loop u(t) = K x(t) of the plant (K m x n).
  FrequencyResponse(const DelayedPlant& plant, const PlantOutputs& out, const Eigen::MatrixXd& K, double tau_s);

  /// H(jω), q x p; not finite if jω is a root of the characteristic equation. The reference is
  /// valid until the next call.
  const Eigen::MatrixXcd& At(double omega_rad_s);
  /// σ_max(H(jω)) (the 2-norm when H is a vector).
  double Gain(double omega_rad_s);

 private:
  void Init(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& B, const Eigen::MatrixXd& C,
            const Eigen::MatrixXd& Cd, const Eigen::MatrixXd& E, double tau_s);
  Eigen::MatrixXd A_, Ad_, B_, C_, Cd_, E_;
  double tau_ = 0.0;
  Eigen::MatrixXcd M_, X_, Cw_, H_;
};

/// σ_max of a complex matrix (the 2-norm of a vector).
double SigmaMax(const Eigen::MatrixXcd& H);

/// H(jω), q x p. Precondition: K is m x n, ω finite, τ >= 0. If jω is a root of the
/// characteristic equation the result is not finite.
Eigen::MatrixXcd ClosedLoopResponse(const DelayedPlant& plant, const PlantOutputs& out,
                                    const Eigen::MatrixXd& K, double tau_s, double omega_rad_s);

/// The open-loop (u = 0) response C (jωI − A)⁻¹ B1 + E.
Eigen::MatrixXcd OpenLoopResponse(const DelayedPlant& plant, const PlantOutputs& out,
                                  double omega_rad_s);

}  // namespace tausynth::sim

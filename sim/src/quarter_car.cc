#include "tausynth/sim/quarter_car.h"

#include <cmath>

namespace tausynth::sim {

bool QuarterCarParams::IsValid(std::string* why) const {
  auto bad = [&](const char* name, double v, bool strictly) {
    if (!std::isfinite(v) || (strictly ? v <= 0.0 : v < 0.0)) {
      if (why) *why = std::string(name) + (strictly ? " must be a finite number > 0" : " must be a finite number >= 0");
      return true;
    }
    return false;
  };
  return !(bad("ms", ms_kg, true) || bad("mu", mu_kg, true) || bad("ks", ks_N_per_m, true) ||
           bad("cs", cs_Ns_per_m, false) || bad("kt", kt_N_per_m, true) || bad("ct", ct_Ns_per_m, false));
}

DelayedPlant QuarterCarPlant(const QuarterCarParams& p) {
  const double ms = p.ms_kg, mu = p.mu_kg, ks = p.ks_N_per_m, cs = p.cs_Ns_per_m, kt = p.kt_N_per_m,
               ct = p.ct_Ns_per_m;
  DelayedPlant g;
  g.A.resize(4, 4);
  // Eq. (3), first display; row 4 divides by m_u (../shared/paper/NOTES.md item 1, from Newton's law, Eq. 1).
  g.A << 0, 0, 1, -1,
         0, 0, 0, 1,
         -ks / ms, 0, -cs / ms, cs / ms,
         ks / mu, -kt / mu, cs / mu, -(cs + ct) / mu;
  g.B1.resize(4, 1);
  g.B1 << 0, -1, 0, ct / mu;  // w = ż_r
  g.B2.resize(4, 1);
  g.B2 << 0, 0, 1 / ms, -1 / mu;
  return g;
}

PlantOutputs QuarterCarOutputs(const QuarterCarParams& p) {
  const DelayedPlant g = QuarterCarPlant(p);
  PlantOutputs y;
  y.C = Eigen::MatrixXd::Zero(4, 4);
  y.D = Eigen::MatrixXd::Zero(4, 1);
  y.E = Eigen::MatrixXd::Zero(4, 1);
  y.C.row(0) = g.A.row(2);  // ẋ3 = row 3 of Eq. (3)
  y.D(0, 0) = g.B2(2, 0);
  y.E(0, 0) = g.B1(2, 0);
  y.C(1, 0) = 1.0;  // x1 = z_s − z_u
  y.C(2, 1) = 1.0;  // x2 = z_u − z_r
  y.D(3, 0) = 1.0;  // actuator force u(t − τ)
  y.names = {"accel", "susp_defl", "tyre_defl", "force"};
  y.units = {"m/s^2", "m", "m", "N"};
  return y;
}

PlantOutputs QuarterCarPerformance(const QuarterCarParams& p, double alpha, double beta) {
  PlantOutputs z = QuarterCarOutputs(p).Select({0, 1, 2});
  // Eq. (5): C1 = [row 3 of A; α e1ᵀ; β e2ᵀ], D12 = [1/m_s; 0; 0].
  z.C.row(1) *= alpha;
  z.C.row(2) *= beta;
  z.D.row(1) *= alpha;
  z.D.row(2) *= beta;
  z.E.row(1) *= alpha;
  z.E.row(2) *= beta;
  z.names = {"accel", "alpha_susp_defl", "beta_tyre_defl"};
  z.units = {"m/s^2", "m", "m"};
  return z;
}

Eigen::MatrixXd PaperControllerI() {
  Eigen::MatrixXd K(1, 4);
  K << -3292, -6361, -10125, -20;  // Section 5, Controller I
  return K;
}

Eigen::MatrixXd PaperControllerII() {
  Eigen::MatrixXd K(1, 4);
  K << -89220, -1447, -36650, 1491;  // Section 5, Controller II
  return K;
}

}  // namespace tausynth::sim

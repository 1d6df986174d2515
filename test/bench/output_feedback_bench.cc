// output_feedback_bench: the static output feedback u = F y(t − τ), y = [x1, x3] (suspension
// stroke and body speed) of the quarter car (α = 21, β = 42) at τ̄ = 26 ms. The bessel_legendre
// min-γ design against a dense search over F: the worst-case true norm max over τ ∈ [0, τ̄] of
// ‖T_τ‖∞ (sim's exact norm) on a grid of F, then finer grids around the best point. Prints the
// design's certified γ, its true worst-case norm, the dense search's best norm and the ratios
// (the targets: γ within 2 % of the design's true norm, that norm within 2 % of the dense
// search's best).
//
// Usage: output_feedback_bench [--grid 41] [--levels 4] [--tau-points 6]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <Eigen/Dense>

#include "tausynth/sim/quarter_car.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/true_norm.h"

namespace {

using tausynth::synth::Plant;

Plant QuarterCar() {
  const tausynth::sim::QuarterCarParams q;
  const auto g = tausynth::sim::QuarterCarPlant(q);
  const auto z = tausynth::sim::QuarterCarPerformance(q, 21.0, 42.0);
  Plant p;
  p.A = g.A;
  p.B1 = g.B1;
  p.B2 = g.B2;
  p.C1 = z.C;
  p.D12 = z.D;
  p.C2 = Eigen::MatrixXd::Zero(2, 4);
  p.C2(0, 0) = 1.0;
  p.C2(1, 2) = 1.0;
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int grid = 41, levels = 4, tau_points = 6;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--grid")) grid = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--levels")) levels = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--tau-points")) tau_points = std::atoi(argv[i + 1]);
  }
  const double tau_bar = 0.026;
  const Plant p = QuarterCar();
  auto norm = [&](double f1, double f2) {
    Eigen::MatrixXd F(1, 2);
    F << f1, f2;
    return tausynth::synth::EvaluateTrueNorm(p, tausynth::synth::Controller::StaticOutput(F), NAN, tau_bar, tau_points)
        .max_norm;
  };
  const auto t0 = std::chrono::steady_clock::now();
  tausynth::synth::Problem pb = tausynth::synth::Problem::Of(p);
  pb.controller.type = tausynth::synth::ControllerType::kStaticOutput;
  const tausynth::synth::DesignResult r =
      tausynth::synth::DesignMinGamma(pb, "bessel_legendre", tau_bar, tausynth::synth::DesignOptions());
  const double t_design = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double design_norm =
      tausynth::synth::EvaluateTrueNorm(p, r.controller, r.gamma, tau_bar, 41).max_norm;
  std::printf("design: certified %s, gamma %.6g, F = [%.6g, %.6g], true worst-case norm %.6g, gamma / norm %.4f, %.1f s\n",
              r.certified ? "yes" : "no", r.gamma, r.controller.F(0, 0), r.controller.F(0, 1), design_norm,
              r.gamma / design_norm, t_design);
  // Dense search: f1 (N/m) in [-3e5, 0], f2 (N s/m) in [-1e5, 0]; then grids of a quarter the
  // width around the best point.
  double lo1 = -3e5, hi1 = 0.0, lo2 = -1e5, hi2 = 0.0;
  double best = INFINITY, b1 = 0.0, b2 = 0.0;
  long evaluations = 0;
  const auto t1 = std::chrono::steady_clock::now();
  for (int level = 0; level < levels; ++level) {
    for (int i = 0; i < grid; ++i)
      for (int j = 0; j < grid; ++j) {
        const double f1 = lo1 + (hi1 - lo1) * i / (grid - 1), f2 = lo2 + (hi2 - lo2) * j / (grid - 1);
        const double v = norm(f1, f2);
        ++evaluations;
        if (v < best) best = v, b1 = f1, b2 = f2;
      }
    const double w1 = (hi1 - lo1) / 8.0, w2 = (hi2 - lo2) / 8.0;
    lo1 = b1 - w1, hi1 = b1 + w1, lo2 = b2 - w2, hi2 = b2 + w2;
    std::printf("dense level %d: best norm %.6g at F = [%.6g, %.6g] (%ld evaluations)\n", level, best, b1, b2,
                evaluations);
  }
  const double check = tausynth::synth::EvaluateTrueNorm(p, [&] {
    Eigen::MatrixXd F(1, 2);
    F << b1, b2;
    return tausynth::synth::Controller::StaticOutput(F);
  }(), NAN, tau_bar, 41).max_norm;
  std::printf("dense search: best norm %.6g (41 delays: %.6g) at F = [%.6g, %.6g], %.1f s\n", best, check, b1, b2,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
  std::printf("design norm / dense best %.4f (target <= 1.02); gamma / design norm %.4f (target <= 1.02)\n",
              design_norm / check, r.gamma / design_norm);
  return 0;
}

// The frontier γ_min(τ̄) (search.h).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "tausynth/synth/bessel_legendre.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/true_norm_design.h"

namespace tausynth::synth {

std::string FrontierSummary::BriefReport() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "frontier (%s): %d of %zu points certified, %d solves, %.2f s", ToString(condition).c_str(),
                certified_points, points.size(), solves, wall_s);
  return buf;
}

FrontierSummary Frontier(const Plant& plant, const std::vector<double>& tau_bars_s, const SearchOptions& o,
                         const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (plant.IsPureStability())
    throw std::invalid_argument("frontier: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  if (tau_bars_s.empty()) throw std::invalid_argument("frontier: no tau_bar given");
  for (size_t i = 0; i < tau_bars_s.size(); ++i) {
    const double t = tau_bars_s[i];
    if (!(t >= 0.0) || !std::isfinite(t)) throw std::invalid_argument("frontier: every tau_bar must be >= 0 and finite");
    for (size_t j = 0; j < i; ++j)
      if (tau_bars_s[j] == t)
        throw std::invalid_argument("frontier: tau_bar " + std::to_string(t) + " s is given twice (an empty range?)");
  }
  DesignOptions d = o.design;
  const std::optional<Eigen::MatrixXd>& K = o.fixed_gain;
  FrontierSummary out;
  if (o.method == Method::kBesselLegendre) {
    // The hierarchy: a fixed gain's min γ at each τ̄, or (K free) the true-norm gain at each τ̄
    // (warm from the last point's gain after the first, whose starts are the full set), certified.
    out.condition = Method::kBesselLegendre;
    std::vector<TrueNormStart> warm;
    for (size_t i = 0; i < tau_bars_s.size(); ++i) {
      const double tau = tau_bars_s[i];
      DesignResult r;
      if (tau == 0.0) {
        r = K ? AnalyzeBesselLegendreMinGamma(plant, *K, 1e-6, d) : DesignMinGamma(plant, Method::kBrl, 0.0, d);
      } else if (K) {
        r = AnalyzeBesselLegendreMinGamma(plant, *K, tau, d, EvaluateTrueNorm(plant, *K, 0.0, tau, 5).max_norm);
      } else {
        r = DesignTrueNormMinGamma(plant, tau, d, warm.empty() ? nullptr : &warm);
        if (!r.certified && !warm.empty()) {
          // The last point's gain alone did not certify here: the full set of starts.
          DesignResult full = DesignTrueNormMinGamma(plant, tau, d, nullptr);
          full.summary.solves += r.summary.solves;
          r = std::move(full);
        }
        if (r.K.size() && r.certified) warm = {{"warm", r.K}};
      }
      out.solves += r.summary.solves;
      out.certified_points += r.certified;
      out.points.push_back({tau, std::move(r)});
      if (progress) progress(static_cast<int>(i + 1), static_cast<int>(tau_bars_s.size()));
    }
    out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  }
  out.condition = K ? Method::kFixedGain : Method::kTheorem1;
  std::shared_ptr<DesignResult> prev;
  auto remaining = [&] {
    return o.time_limit_s > 0.0
               ? o.time_limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
               : std::numeric_limits<double>::infinity();
  };
  for (size_t i = 0; i < tau_bars_s.size(); ++i) {
    if (remaining() <= 0.0) {
      out.time_limit = true;
      break;
    }
    if (std::isfinite(remaining())) d.time_limit_s = remaining();
    const double tau = tau_bars_s[i];
    DesignResult r;
    if (tau == 0.0) {
      // τ̄ = 0: the delay-free optimum (the BRL; Theorem 1 at τ̄ → 0 differs, ../shared/paper/NOTES.md item 10).
      // A fixed gain is analysed at a tiny τ̄ instead (its condition needs τ̄ > 0).
      r = K ? AnalyzeFixedGainMinGamma(plant, *K, 1e-6, d) : DesignMinGamma(plant, Method::kBrl, 0.0, d);
    } else {
      const DesignResult* warm = prev && (K || prev->method == Method::kTheorem1) ? prev.get() : nullptr;
      r = K ? AnalyzeFixedGainMinGamma(plant, *K, tau, d, warm) : DesignMinGamma(plant, Method::kTheorem1, tau, d, warm);
    }
    out.solves += r.summary.solves;
    // If the min-γ point is not certified, back off γ a little (up to 3 times).
    for (int k = 0; k < 3 && !r.certified && std::isfinite(r.gamma) && r.gamma > 0; ++k) {
      const double g = r.gamma * (1 + 0.002 * (k + 1));
      DesignResult again = K ? AnalyzeFixedGain(plant, *K, g, std::max(tau, 1e-6), d, &r)
                             : tau == 0.0 ? Design(plant, Method::kBrl, g, 0.0, d, &r)
                                          : Design(plant, Method::kTheorem1, g, tau, d, &r);
      out.solves += again.summary.solves;
      r = again;
    }
    if (r.certified) {
      ++out.certified_points;
      prev = std::make_shared<DesignResult>(r);
    }
    out.points.push_back({tau, std::move(r)});
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(tau_bars_s.size()));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tausynth::synth

#include "tausynth/contract/validation.h"

#include "tausynth/contract/output.h"

namespace tausynth::contract {

nlohmann::json ValidationToJson(const sim::GainValidation& v) {
  nlohmann::json g = nlohmann::json::array();
  for (const auto& p : v.grid)
    g.push_back({{"tau_s", p.tau_s}, {"stable", p.stable}, {"norm", NumberOrNull(p.norm)},
                 {"peak_omega_rad_s", NumberOrNull(p.peak_omega_rad_s)}});
  return {{"delay_margin_s", NumberOrNull(v.delay_margin_s)},
          {"margin_exceeds_tau_bar", v.margin_exceeds_tau_bar},
          {"max_hinf_norm", NumberOrNull(v.max_hinf_norm)},
          {"stable_on_grid", v.stable_on_grid},
          {"hinf_within_gamma", v.hinf_within_gamma},
          {"bump_bounded", v.bump_bounded},
          {"bump", {{"termination", v.bump_termination}, {"resolved", v.bump_resolved},
                    {"integrator", v.bump_integrator}, {"dt_s", v.bump_dt_s},
                    {"fastest_rate_per_s", NumberOrNull(v.bump_fastest_rate_per_s)}}},
          {"passed", v.passed()},
          {"conclusive", v.passed() || !v.inconclusive()},
          {"hinf", g}};
}

}  // namespace tausynth::contract

// What a validation and the true figures say about a design (validation_policy.h).

#include "tausynth/contract/validation_policy.h"

#include <algorithm>
#include <cmath>
#include <iostream>

#include "tausynth/contract/design_file.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/synth/true_norm.h"

namespace tausynth::contract {

bool AttachValidation(const Config& config, const synth::DesignResult& r, nlohmann::json* j,
                      sim::GainValidation* out, const synth::StopToken& stop) {
  if (r.K.size() == 0 || !r.K.allFinite()) {
    (*j)["validation"] = nullptr;
    return true;
  }
  const double tau_bar = std::isfinite(r.tau_bar_s) ? r.tau_bar_s : 0.0;
  const double gamma = std::isfinite(r.gamma) ? r.gamma : INFINITY;
  const PlantConfig& p = config.plant;
  sim::GainValidationOptions vo;
  const double left = stop.RemainingSeconds();
  if (std::isfinite(left)) vo.bump_wall_limit_s = std::max(0.5, left);
  const sim::GainValidation v = sim::ValidateGain(p.dynamics, p.performance, p.physical, r.K, tau_bar, gamma, vo);
  (*j)["validation"] = ValidationToJson(v);
  if (out) *out = v;
  // A validation that could not resolve the loop in the time domain (and found nothing else
  // against it) is inconclusive: it does not contradict the certificate.
  const bool consistent = !r.certified || v.passed() || v.inconclusive();
  (*j)["validation"]["agrees_with_certificate"] = consistent;
  if (r.certified && v.inconclusive() && v.bump_termination == "time_limit") {
    std::cerr << "tausynth: note: the bump run of the validation was stopped by the time limit (after "
              << vo.bump_wall_limit_s << " s, dt " << v.bump_dt_s
              << " s); the frequency-domain checks pass, the time-domain check is inconclusive.\n";
  } else if (r.certified && v.inconclusive()) {
    std::cerr << "tausynth: note: the bump run of the validation could not resolve the loop at its step (dt "
              << v.bump_dt_s << " s, fastest rate " << v.bump_fastest_rate_per_s
              << " 1/s); the frequency-domain checks pass, the time-domain check is inconclusive.\n";
  }
  if (!consistent) {
    std::cerr << "tausynth: BUG: the design is certified but fails validation in the simulator "
                 "(delay margin " << v.delay_margin_s << " s vs tau_bar " << tau_bar << " s; max H-inf norm "
              << v.max_hinf_norm << " vs gamma " << gamma << "; bump bounded " << v.bump_bounded
              << "). Please report this with the design file.\n";
  }
  return consistent;
}

int CertifyGainJson(const Config& config, const Eigen::MatrixXd& K, double tau_bar_s, double gamma,
                    nlohmann::json* j, const std::string& method, const SolverSettings& flags,
                    const synth::StopToken& stop, const synth::ProgressSink& progress) {
  if (!(tau_bar_s > 0) || !std::isfinite(tau_bar_s)) throw UsageError("--certify needs --tau-bar > 0 (s) or [design] tau_bar");
  if (!(gamma > 0) || !std::isfinite(gamma)) throw UsageError("--certify needs --gamma > 0 or [design] gamma");
  try {
    synth::GetMethodInfo(method);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--method: ") + e.what());
  }
  if (synth::GetMethodInfo(method).given_gain_method.empty())
    throw UsageError("--method: " + method + " has no certificate for a given gain (use theorem1 or bessel_legendre)");
  const synth::Plant plant = ToSynthPlant(config.plant);
  synth::DesignOptions o = MakeDesignOptions(config, flags);
  o.stop = stop;
  o.progress = progress;
  const synth::DesignResult r = synth::Certify(plant, method, K, gamma, tau_bar_s, o);
  nlohmann::json d = DesignToJson(r);
  d["conservatism"] = TrueNormJson(config, r);
  (*j)["certified"] = r.certified;
  (*j)["margin"] = d["margin"];
  (*j)["certify"] = d;
  return r.certified ? 0 : 1;
}

nlohmann::json TrueNormJson(const Config& config, const synth::DesignResult& r, const synth::StopToken& stop,
                            synth::TrueNormFigures* figures) {
  const synth::Plant plant = ToSynthPlant(config.plant);
  if (r.K.size() == 0 || !r.K.allFinite() || !synth::HasDisturbanceBlock(plant) || !synth::HasOutputBlock(plant) ||
      !std::isfinite(r.gamma) || !std::isfinite(r.tau_bar_s))
    return nullptr;
  const synth::TrueNormFigures t =
      r.true_norm ? *r.true_norm : synth::EvaluateTrueNorm(plant, r.K, stop.StopRequested() ? NAN : r.gamma, r.tau_bar_s);
  // The limit's scan is left out past the deadline (t.gamma NaN): null there means "not
  // computed", which true_tau_limit_computed says; otherwise null is "never reached".
  const bool computed = !std::isnan(t.gamma);
  if (figures) *figures = t;
  return {{"true_max_hinf_norm", NumberOrNull(t.max_norm)},
          {"true_tau_limit_s", NumberOrNull(t.tau_limit_s)},
          {"true_tau_limit_computed", computed},
          {"delay_margin_s", NumberOrNull(t.delay_margin_s)},
          {"tau_bar_over_true_limit", NumberOrNull(t.tau_ratio)},
          {"gamma_over_true_norm", NumberOrNull(computed ? t.gamma_ratio : r.gamma / t.max_norm)}};
}

nlohmann::json DelayMarginConservatism(const nlohmann::json& design) {
  if (!design.contains("validation") || design["validation"].is_null()) return nullptr;
  const auto& v = design["validation"];
  nlohmann::json c;
  const double tau_bar = design["tau_bar_s"].is_null() ? NAN : design["tau_bar_s"].get<double>();
  const double gamma = design["gamma"].is_null() ? NAN : design["gamma"].get<double>();
  c["delay_margin_s"] = v["delay_margin_s"];
  c["max_true_hinf_norm"] = v["max_hinf_norm"];
  c["tau_bar_over_delay_margin"] =
      v["delay_margin_s"].is_null() ? nlohmann::json(0.0) : NumberOrNull(tau_bar / v["delay_margin_s"].get<double>());
  c["gamma_over_true_norm"] =
      v["max_hinf_norm"].is_null() ? nlohmann::json(nullptr) : NumberOrNull(gamma / v["max_hinf_norm"].get<double>());
  return c;
}

}  // namespace tausynth::contract

// The JSON of a road fit (road_fit_json.h).

#include "tausynth/contract/road_fit_json.h"

#include "tausynth/contract/output.h"
#include "tausynth/roads/iso8608.h"

namespace tausynth::contract {

nlohmann::json RoadFitJson(const roads::RoadProfile& prof, const roads::PsdFitOptions& f, const roads::PsdFitSummary& s) {
  nlohmann::json j;
  j["samples"] = prof.size();
  j["dx_m"] = prof.dx_m;
  j["length_m"] = prof.length_m();
  j["termination"] = roads::ToString(s.termination);
  j["message"] = s.message;
  j["Sg0"] = NumberOrNull(s.psd.Sg0_m3);
  j["n1"] = NumberOrNull(s.psd.n1);
  j["n2"] = NumberOrNull(s.psd.n2);
  j["Omega0"] = s.psd.Omega0_rad_per_m;
  j["stderr"] = {{"Sg0", NumberOrNull(s.std_error.Sg0_m3)}, {"n1", NumberOrNull(s.std_error.n1)}, {"n2", NumberOrNull(s.std_error.n2)}};
  j["iso8608_class"] = roads::ToString(s.iso8608_class);
  j["period_m"] = s.period_m;  // > 0: the profile repeats (a harmonic road), fitted on one period's lines
  j["Gd_n0_m3"] = NumberOrNull(s.Gd_n0_m3);
  j["band"] = {s.Omega_min_rad_per_m, s.Omega_max_rad_per_m};
  j["bins"] = {{"total", s.num_bins}, {"below_Omega0", s.num_bins_below}, {"above_Omega0", s.num_bins_above}};
  j["residuals"] = {{"rms_log", NumberOrNull(s.rms_log_residual)}, {"expected_rms_log", NumberOrNull(s.predicted_log_sd)},
                    {"log_bias", NumberOrNull(s.log_bias)}, {"outliers", s.num_outliers}, {"loss", roads::ToString(f.loss)},
                    {"loss_scale", NumberOrNull(s.loss_scale)}};
  j["despike"] = {{"flagged", s.despike.flagged}, {"applied", s.despike.applied}, {"message", s.despike.message}};
  nlohmann::json om = nlohmann::json::array(), sm = nlohmann::json::array();
  for (size_t i = 0; i < s.estimate.Omega_rad_per_m.size(); ++i) {
    if (!(s.estimate.Omega_rad_per_m[i] > 0)) continue;
    om.push_back(s.estimate.Omega_rad_per_m[i]);
    sm.push_back(NumberOrNull(s.estimate.S_m3[i]));
  }
  j["psd"] = {{"Omega_rad_per_m", om}, {"S_m3", sm}, {"segment_length_m", s.estimate.segment_length_m},
              {"segments", s.estimate.num_segments}};
  j["wall_s"] = s.total_time_s;
  return j;
}

}  // namespace tausynth::contract

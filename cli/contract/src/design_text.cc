// The one-line texts of a design (design_text.h).

#include "tausynth/contract/design_text.h"

#include <cstdio>
#include <sstream>

#include "tausynth/contract/common.h"

namespace tausynth::contract {

std::string DesignBrief(const nlohmann::json& d) {
  std::ostringstream s;
  s << d["method"].get<std::string>() << " gamma=" << d["gamma"].dump() << " tau_bar=" << d["tau_bar_s"].dump()
    << " s: " << (d["certified"].get<bool>() ? "CERTIFIED" : "not certified") << ", " << MarginText(d)
    << ", K = " << (d["K"].empty() ? std::string("none (no gain designed)") : d["K"].dump());
  return s.str();
}

std::string MarginText(const nlohmann::json& d) {
  // The one margin users gate on (check --min-margin): the certificate's, recomputed from the
  // matrices; the solver's own figures follow as details.
  const nlohmann::json cm = d.contains("certificate_margin") ? d["certificate_margin"]["scaled"] : nlohmann::json();
  return "certificate margin " + cm.dump() + " (solver margin raw " + d["margin"]["raw"].dump() + ", relative " +
         d["margin"]["relative"].dump() + ")";
}

std::string SearchBrief(const nlohmann::json& j) {
  char b[512];
  const std::string q = j["quantity"].get<std::string>();
  if (q == "frontier") {
    std::snprintf(b, sizeof b, "gamma_min(tau_bar) (%s): %d of %zu points certified, %d solves, %.2f s",
                  j["condition"].get<std::string>().c_str(), j["certified_points"].get<int>(), j["points"].size(),
                  j["solves"].get<int>(), j["wall_s"].get<double>());
    return b;
  }
  const bool tau = q == "tau_bar";
  auto show = [&](const nlohmann::json& v) { return tau ? Ms(v.get<double>(), 3) : std::to_string(v.get<double>()); };
  // Either end of the bracket may be missing: say which, never "not found beyond none".
  const std::string best = j["best_certified"].is_null() ? "no certified point" : "best certified " + show(j["best_certified"]);
  const std::string bound =
      j["not_found_beyond"].is_null() ? "no uncertified point" : "not found beyond " + show(j["not_found_beyond"]);
  std::snprintf(b, sizeof b, "%s (%s, %s): %s, %s; %s, %d probes, %d NLP solves, %.2f s",
                tau ? "largest tau_bar" : "smallest gamma", j["condition"].get<std::string>().c_str(),
                j["algorithm"].get<std::string>().c_str(), best.c_str(), bound.c_str(),
                j["termination"].get<std::string>().c_str(), j["probe_count"].get<int>(), j["solves"].get<int>(),
                j["wall_s"].get<double>());
  return b;
}

}  // namespace tausynth::contract

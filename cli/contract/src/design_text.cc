// The one-line texts of a design (design_text.h).

#include "tausynth/contract/design_text.h"

#include <sstream>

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

}  // namespace tausynth::contract

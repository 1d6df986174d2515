// The text of a search's result (search_print.h).

#include "search_print.h"

#include <cstdio>
#include <string>

#include "command_support.h"
#include "design_flags.h"
#include "tausynth/contract/problem_results.h"

namespace tausynth::cli {

void PrintSearch(const nlohmann::json& j) {
  const std::string q = j["quantity"].get<std::string>();
  if (q == "frontier") {
    std::printf("%s\n", SearchBrief(j).c_str());
    std::printf("%12s %12s %10s %14s %14s\n", "tau_bar", "gamma_min", "certified", "delay margin", "true norm");
    auto num = [](const nlohmann::json& v) {
      if (!v.is_number()) return std::string("-");
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", v.get<double>());
      return std::string(b);
    };
    bool from_right = false;
    for (const auto& p : j["points"]) {
      const auto& c = p["conservatism"];
      const nlohmann::json on = p.value("certified_tau_bar_s", nlohmann::json());
      const bool wider = p["certified"].get<bool>() && on.is_number() && on.get<double>() > p["tau_bar_s"].get<double>();
      from_right = from_right || wider;
      std::printf("%12s %12s %10s %14s %14s\n", Ms(p["tau_bar_s"].get<double>(), 2).c_str(), num(p["gamma_min"]).c_str(),
                  p["certified"].get<bool>() ? (wider ? "yes*" : "yes") : "no",
                  c.is_null() || c["delay_margin_s"].is_null() ? "-" : Ms(c["delay_margin_s"].get<double>(), 1).c_str(),
                  c.is_null() ? "-" : num(c["max_true_hinf_norm"]).c_str());
    }
    if (from_right)
      std::printf("* the design of a larger tau_bar (certified on [0, certified_tau_bar_s] in the JSON, so here too): "
                  "gamma_min is nondecreasing in tau_bar\n");
    if (j.value("diagnosis", nlohmann::json()).is_string())
      std::printf("not certified, no solve run: %s\n", j["diagnosis"].get<std::string>().c_str());
    return;
  }
  std::printf("%s\n", SearchBrief(j).c_str());
  if (j["termination"] != "converged" && j["message"].is_string())
    std::printf("note: %s\n", j["message"].get<std::string>().c_str());
  if (!j["design"].is_null()) std::printf("design: %s\n", DesignBrief(j["design"]).c_str());
  // [controller] / [robust]: the controller, the true worst case, the plant set's claim.
  if (!j["design"].is_null() && j["design"].contains("controller")) std::printf("%s", ProblemText(j["design"]).c_str());
  if (!j["conservatism"].is_null()) {
    const auto& c = j["conservatism"];
    // An infinite delay margin has the ratio 0 in the JSON; the text says what it means.
    const bool every_delay = c.contains("delay_margin_s") && c["delay_margin_s"].is_null() &&
                             c.contains("tau_bar_over_delay_margin") && c["tau_bar_over_delay_margin"] == 0.0;
    std::printf("conservatism: %s, gamma / true norm = %s",
                every_delay ? "delay margin none (stable for every delay)"
                            : ("tau_bar / delay margin = " + c["tau_bar_over_delay_margin"].dump()).c_str(),
                c["gamma_over_true_norm"].dump().c_str());
    if (c.contains("tau_bar_over_true_limit"))
      std::printf(", tau_bar / (delay where the true norm reaches gamma) = %s", c["tau_bar_over_true_limit"].dump().c_str());
    std::printf("\n");
  }
}

}  // namespace tausynth::cli

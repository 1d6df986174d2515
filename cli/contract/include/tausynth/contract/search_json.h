#pragma once
/// \file search_json.h
/// The JSON side of the outer searches behind `tausynth search` (and `reproduce`, and Python): a
/// request becomes synth::SearchOptions, synth runs the search (search.h), and the typed summary
/// becomes JSON here, with the best design validated in sim and its conservatism ratios.

#include <functional>
#include <optional>
#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/stop_token.h"

namespace tausynth::contract {

struct SearchRequest {
  std::optional<Eigen::MatrixXd> K;  ///< set: certify this gain (the method's certificate for a given gain)
  double gamma = 11.0;               ///< for the max-tau_bar search
  double tau_bar_s = 0.026;          ///< for the min-gamma search
  double tau_bar_max_s = 0.052;      ///< frontier range
  int points = 20;                   ///< frontier points
  double tol_s = 1e-4;               ///< tau_bar bracket width
  double rel_tol = 1e-3;             ///< gamma relative bracket width
  synth::BracketAlgorithm algorithm = synth::BracketAlgorithm::kNlopt;
  /// A registered method: theorem1 (default) or bessel_legendre.
  std::string method = "theorem1";
  SolverSettings solver;
  bool validate = true;
  /// Called after every probe (may be empty): the command line prints it.
  std::function<void(const synth::SearchProbe&)> on_probe;
  /// Progress events of the long work (may be empty), and the cancellation.
  synth::ProgressSink progress;
  synth::StopToken stop;
};

/// {"quantity": "tau_bar", "best_certified", "not_found_beyond", "design", "solves" (NLP solves,
///  one per start of every probe), "probe_count" (certified-or-not evaluations), "newton_steps",
///  "wall_s", "termination", "probes", "conservatism"}.
nlohmann::json SearchMaxTauBar(const Config& config, const SearchRequest& req);
/// {"quantity": "gamma", ...}, same fields. At tau_bar = 0 the delay-free optimum (the frontier's
/// point at 0, the BRL; synth::SearchMinGamma): best_certified is the certified gamma,
/// not_found_beyond null.
nlohmann::json SearchMinGamma(const Config& config, const SearchRequest& req);
/// {"quantity": "frontier", "points": [{tau_bar_s, gamma_min, certified, design, validation,
///  conservatism}], "certified_points", "solves", "wall_s"}.
/// progress(done, total) after every point (may be empty).
nlohmann::json Frontier(const Config& config, const SearchRequest& req,
                        const std::function<void(int, int)>& progress = {});
std::string FrontierCsv(const nlohmann::json& frontier);

}  // namespace tausynth::contract

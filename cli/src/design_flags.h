#pragma once
// The solver flags shared by design, search and sweep, and the summary of a certify run
// (the one-line texts of designs: tausynth/contract/design_text.h).

#include <string>

#include <nlohmann/json.hpp>

#include "command_support.h"
#include "flag_checks.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/design_text.h"
#include "contract_names.h"

namespace CLI {
class App;
}

namespace tausynth::cli {

/// The solver settings that were given, checked against their ranges and against `method`
/// (--order and --pieces need bessel_legendre, --ipopt-print-level needs --solver ipopt):
/// UsageError naming the flag.
void CheckSolverFlags(const SolverSettings& flags, const GivenFlags& given, const std::string& method);
/// The solver flags shared by design, search and sweep (--max-iter, --random-starts, --seed,
/// --no-paper-seeds, --ipopt-print-level, --solver, --time-limit, --order, --pieces).
void AddSolverFlags(CLI::App* sub, SolverSettings* flags, bool* no_paper_seeds);

void PrintCertifySummary(const nlohmann::json& j);

/// Where the true norm reaches γ, from a `conservatism` object (TrueNormJson): the delay, "never",
/// or "not computed (time limit)".
std::string TrueLimitText(const nlohmann::json& conservatism);

}  // namespace tausynth::cli

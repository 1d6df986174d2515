#pragma once
// The text of a search's JSON result (search_json.h) for the terminal.

#include <nlohmann/json.hpp>
#include "contract_names.h"

namespace tausynth::cli {

void PrintSearch(const nlohmann::json& j);

}  // namespace tausynth::cli

#pragma once
// What the subcommands share beyond the file contract: progress lines on the terminal.

#include <functional>
#include <string>

#include "tausynth/contract/common.h"
#include "contract_names.h"

namespace tausynth::cli {


/// A progress printer for long runs: "label: done/total" on stderr, at most every ~0.5 s, and a
/// final line. Silent when quiet.
std::function<void(int, int)> ProgressPrinter(const std::string& label, bool quiet);

}  // namespace tausynth::cli

#pragma once
// The command line speaks the file contract (cli/contract): its names, unqualified, in the
// command line's own code.

#include "tausynth/contract/errors.h"

namespace tausynth::contract {}

namespace tausynth::cli {
using namespace tausynth::contract;  // NOLINT(google-build-using-namespace)
}  // namespace tausynth::cli

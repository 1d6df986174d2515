#pragma once
// Output paths are checked before any work: a result that cannot be written is refused at once
// (exit 2), not after an hour of solving, and an output that is one of the command's inputs is
// refused so that no command overwrites its own config or design file.

#include <string>
#include <vector>
#include "contract_names.h"

namespace tausynth::cli {

/// Throws UsageError naming `flag` unless `path` (empty: nothing to check) can be written: not a
/// directory, its folder exists and is writable, an existing file is writable, and it is none of
/// `inputs` (the same file by any name). Creates nothing.
void CheckOutputPath(const std::string& path, const std::string& flag, const std::vector<std::string>& inputs);

/// Throws UsageError naming `flag` when two outputs are the same file.
void CheckDistinctOutputs(const std::string& a, const std::string& flag_a, const std::string& b, const std::string& flag_b);

/// The same file (both exist and are one inode) or the same normalised path.
bool SameFile(const std::string& a, const std::string& b);

}  // namespace tausynth::cli

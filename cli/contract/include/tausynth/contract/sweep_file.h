#pragma once
/// \file sweep_file.h
/// The output file of a running sweep (`tausynth sweep -o`, Python's sweep(out=)): an existing
/// file is continued only when resuming, and only when every line of it is a finished point of
/// this sweep (same grid_hash and options_hash, a point of the grid and the shard, once); the
/// file is locked before it is read, a partial last line (a killed writer) is cut off, and every
/// new point is appended as one fsync'ed line (sweep_io.h).

#include <memory>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "tausynth/contract/sweep_io.h"
#include "tausynth/contract/sweep_plan.h"

namespace tausynth::contract {

struct SweepFile {
  std::set<long> finished;     ///< points an earlier run finished
  long finished_certified = 0; ///< of them, certified
  JsonlFile previous;          ///< what the file held
  std::unique_ptr<JsonlAppender> file;  ///< null without an output path
};

/// Opens `out` ("" = none) for the sweep whose lines carry `header`. Throws UsageError for an
/// existing file without `resume`, InputError naming the line for a line of another sweep.
/// `shard_text` names the shard in messages.
SweepFile OpenSweepFile(const std::string& out, bool resume, const SweepGrid& grid, const nlohmann::json& header,
                        const Shard& shard, const std::string& shard_text);

}  // namespace tausynth::contract

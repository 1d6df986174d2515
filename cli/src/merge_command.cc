// tausynth merge: join the shards of a sweep into one file, in grid order, after checking them
// against the grid of the config: every point once, every line of this sweep (grid_hash) and made
// with the same options (options_hash). Exit 1, writing nothing, when a point is missing,
// duplicated or foreign; the list says which.

#include <cstdio>
#include <iostream>
#include <memory>

#include "app.h"
#include "command_support.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "output_paths.h"
#include "tausynth/contract/sweep_io.h"
#include "tausynth/contract/sweep_plan.h"

namespace tausynth::cli {
namespace {

struct MergeOptions {
  CommonOptions common;
  std::vector<std::string> inputs;
};

int RunMerge(const MergeOptions& o) {
  const Config config = LoadConfig(o.common.config_path);
  std::vector<std::string> inputs = o.inputs;
  inputs.push_back(o.common.config_path);
  CheckOutputPath(o.common.output_path, "-o", inputs);
  const SweepGrid grid(config);
  std::vector<JsonlLine> lines;
  for (const std::string& path : o.inputs) {
    JsonlFile f = ReadJsonl(path);
    if (f.dropped_partial_line && !o.common.quiet)
      std::fprintf(stderr, "merge: %s:%d: a partial last line (a killed sweep) is left out; resume that shard\n",
                   path.c_str(), f.partial_line);
    for (JsonlLine& l : f.lines) lines.push_back(std::move(l));
  }
  const SweepAudit audit = AuditSweep(grid, lines);
  if (!audit.ok()) {
    if (o.common.json) {
      // What is wrong, as JSON on stdout (the merged lines are printed only on success).
      nlohmann::json j = Envelope("merge", config);
      j["merged"] = false;
      j["shards"] = o.inputs;
      j["grid_points"] = grid.size();
      j["grid_hash"] = grid.grid_hash();
      nlohmann::json missing = nlohmann::json::array(), duplicated = nlohmann::json::array(), foreign = nlohmann::json::array();
      for (long i : audit.missing) missing.push_back({{"index", i}, {"point", grid.Point(i)}});
      for (const auto& d : audit.duplicated) duplicated.push_back({{"index", d.index}, {"where", d.where}});
      for (const auto& f : audit.foreign) foreign.push_back({{"where", f.where}, {"reason", f.reason}});
      j["missing"] = missing;
      j["duplicated"] = duplicated;
      j["foreign"] = foreign;
      std::cout << j.dump(2) << "\n" << std::flush;
    }
    std::fprintf(stderr, "merge: the shards do not make the sweep of %s (%ld points); nothing written:\n%s",
                 o.common.config_path.c_str(), grid.size(), audit.Report(grid).c_str());
    return kExitNotCertified;
  }
  std::string text;
  long certified = 0;
  for (const auto& [index, line] : audit.points) {
    text += line->value.dump() + "\n";
    certified += BoolOr(line->value, "certified");
  }
  if (!o.common.output_path.empty()) WriteFileAtomic(o.common.output_path, text);
  if (o.common.output_path.empty() || o.common.json) std::cout << text << std::flush;
  if (!o.common.quiet)
    std::fprintf(stderr, "merge: %zu points from %zu file%s, %ld certified%s%s\n", audit.points.size(), o.inputs.size(),
                 o.inputs.size() > 1 ? "s" : "", certified, o.common.output_path.empty() ? "" : " -> ",
                 o.common.output_path.c_str());
  return kExitOk;
}

}  // namespace

void AddMergeCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand("merge",
      "Join the shards of a sweep, checking that every point is there once\n"
      "Join sweep shards (JSON Lines from `tausynth sweep --shard I/N`) into one file in grid\n"
      "order. Every point of the config's grid must be there exactly once, and every line must\n"
      "belong to this sweep (its grid_hash) and share one options_hash. Otherwise exit 1 with the\n"
      "list of missing, duplicated and foreign points, and nothing is written (with --json the list\n"
      "is also printed on stdout as a JSON object with \"merged\": false). A partial last line of a\n"
      "shard (a killed run) is left out with a note.\n"
      "Example: tausynth merge -c data/examples/sweep.toml out/part-*.jsonl -o sweep.jsonl");
  AddCommonOptions(sub, &o->common, true);
  sub->add_option("shards", o->inputs, "the shards' JSON Lines files")->required();
  sub->callback([run, o]() { *run = [o]() { return RunMerge(*o); }; });
}

}  // namespace tausynth::cli

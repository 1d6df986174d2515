#pragma once
// The `tausynth` command line: one executable, one subcommand per job.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "flag_checks.h"
#include "contract_names.h"

namespace tausynth::cli {

/// Options most commands share.
struct CommonOptions {
  std::string config_path;   ///< --config
  std::string output_path;   ///< -o / --output
  bool json = false;         ///< --json: JSON on stdout
  bool quiet = false;        ///< --quiet: no progress on stderr
  GivenFlags given;          ///< which flags of the subcommand were given
};

/// What the shared options of a subcommand are for.
struct CommonFlagsSpec {
  bool config = true;            ///< has --config
  bool config_required = false;
  bool json = true;              ///< has --json
  bool output = true;            ///< has -o
  /// Help of -o.
  std::string output_help = "write the JSON result to this file (atomically)";
};

/// A subcommand registers its options on `app` and returns the function that runs it (after a
/// successful parse). The function returns the exit code.
using CommandRunner = std::function<int()>;

void AddAnalyzeCommand(CLI::App& app, CommandRunner* run);
void AddSimulateCommand(CLI::App& app, CommandRunner* run);
void AddRmsCommand(CLI::App& app, CommandRunner* run);
void AddTablesCommand(CLI::App& app, CommandRunner* run);
void AddDesignCommand(CLI::App& app, CommandRunner* run);
void AddSearchCommand(CLI::App& app, CommandRunner* run);
void AddRoadCommand(CLI::App& app, CommandRunner* run);
void AddCheckCommand(CLI::App& app, CommandRunner* run);
void AddSweepCommand(CLI::App& app, CommandRunner* run);
void AddMergeCommand(CLI::App& app, CommandRunner* run);
void AddReproduceCommand(CLI::App& app, CommandRunner* run);

/// Adds --config, -o, --json, --quiet to a subcommand (and records which flags it was given).
void AddCommonOptions(CLI::App* sub, CommonOptions* o, bool config_required);
void AddCommonOptions(CLI::App* sub, CommonOptions* o, const CommonFlagsSpec& spec);

/// Parse and run; maps every exception to an exit code and a message on stderr.
int RunApp(int argc, char** argv);

}  // namespace tausynth::cli

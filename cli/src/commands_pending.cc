// Temporary: commands not wired yet.
#include "app.h"
namespace tausynth::cli {
void AddAnalyzeCommand(CLI::App&, CommandRunner*) {}
void AddSimulateCommand(CLI::App&, CommandRunner*) {}
void AddRmsCommand(CLI::App&, CommandRunner*) {}
void AddTablesCommand(CLI::App&, CommandRunner*) {}
void AddDesignCommand(CLI::App&, CommandRunner*) {}
void AddSearchCommand(CLI::App&, CommandRunner*) {}
void AddRoadCommand(CLI::App&, CommandRunner*) {}
void AddCheckCommand(CLI::App&, CommandRunner*) {}
void AddSweepCommand(CLI::App&, CommandRunner*) {}
void AddReproduceCommand(CLI::App&, CommandRunner*) {}
}

#pragma once
// Drawing the paper's figures from the data `tausynth reproduce` writes: the plotting script
// plot_figures.py, run by a Python 3 interpreter with matplotlib.
//
// The script is looked up, in this order, at <dir of the executable>/../share/tausynth/ (an
// installed tausynth: bin/tausynth and share/tausynth/plot_figures.py) and next to the
// executable (the build folder: the build copies scripts/plot_figures.py beside cli/tausynth).
// The interpreter is TAUSYNTH_PYTHON when set (a path, or a name looked up on PATH), else
// python3 on PATH.

#include <string>
#include <vector>

namespace tausynth::cli {

/// How drawing the figures ended.
enum class PlotStatus {
  kDrawn,          ///< every expected PNG was written
  kNoScript,       ///< plot_figures.py was not found (see `message` for where it was looked for)
  kNoInterpreter,  ///< the Python interpreter could not be started
  kNoMatplotlib,   ///< the interpreter has no matplotlib (the script exits with kPlotExitNoMatplotlib)
  kFailed,         ///< the script failed, or some expected PNG is missing
};

/// The script's exit code when matplotlib cannot be imported.
constexpr int kPlotExitNoMatplotlib = 3;

struct PlotOutcome {
  PlotStatus status = PlotStatus::kFailed;
  std::string message;               ///< what went wrong and what to install, empty when drawn
  std::string script;                ///< the script that ran (empty if none was found)
  std::vector<std::string> missing;  ///< expected PNGs that are not there afterwards
};

/// The interpreter to run: TAUSYNTH_PYTHON, or "python3". Throws UsageError if TAUSYNTH_PYTHON is
/// set but empty (a value is used as given or refused).
std::string PlotInterpreter();

/// The plotting script, or "" (then *searched lists the places looked at).
std::string FindPlotScript(std::string* searched);

/// Runs `interpreter script out_dir` and checks that every file of `expected` (names inside
/// out_dir) exists afterwards. The script's stdout (the files it wrote) goes to our stderr, or
/// nowhere when quiet; its stderr stays ours.
PlotOutcome DrawFigures(const std::string& out_dir, const std::vector<std::string>& expected, bool quiet);

}  // namespace tausynth::cli

#include "figure_plotter.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "contract_names.h"

extern char** environ;

namespace tausynth::cli {
namespace {

bool IsFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ExecutableDir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "";
  std::string p(buf, static_cast<size_t>(n));
  const auto slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

constexpr const char* kInstall = "Debian: sudo apt-get install python3 python3-matplotlib";

}  // namespace

std::string PlotInterpreter() {
  const char* env = std::getenv("TAUSYNTH_PYTHON");
  if (env == nullptr) return "python3";
  if (*env == '\0') throw UsageError("TAUSYNTH_PYTHON is set but empty: name a Python 3 interpreter, or unset it for python3");
  return env;
}

std::string FindPlotScript(std::string* searched) {
  const std::string dir = ExecutableDir();
  const std::vector<std::string> places = {dir + "/../share/tausynth/plot_figures.py", dir + "/plot_figures.py"};
  std::string list;
  for (const std::string& p : places) {
    if (IsFile(p)) return p;
    list += (list.empty() ? "" : ", ") + p;
  }
  if (searched) *searched = list;
  return "";
}

PlotOutcome DrawFigures(const std::string& out_dir, const std::vector<std::string>& expected, bool quiet) {
  PlotOutcome r;
  std::string searched;
  r.script = FindPlotScript(&searched);
  if (r.script.empty()) {
    r.status = PlotStatus::kNoScript;
    r.message = "the plotting script plot_figures.py is not installed with this tausynth (looked at " + searched + ")";
    return r;
  }
  const std::string python = PlotInterpreter();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (quiet) posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  else posix_spawn_file_actions_adddup2(&fa, STDERR_FILENO, STDOUT_FILENO);
  std::vector<std::string> args = {python, r.script, out_dir};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, python.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (err != 0) {
    r.status = PlotStatus::kNoInterpreter;
    r.message = "cannot run the Python interpreter '" + python + "' (" + std::strerror(err) +
                "): install Python 3 with matplotlib (" + kInstall + "), or set TAUSYNTH_PYTHON";
    return r;
  }
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  for (const std::string& f : expected)
    if (!IsFile(out_dir + "/" + f)) r.missing.push_back(f);
  if (code == kPlotExitNoMatplotlib) {
    r.status = PlotStatus::kNoMatplotlib;
    r.message = "'" + python + "' has no matplotlib: install the package python3-matplotlib (" + kInstall + ")";
  } else if (code != 0) {
    r.status = PlotStatus::kFailed;
    r.message = "the plotting script " + r.script + " failed (exit " + std::to_string(code) + ", its messages above)";
  } else if (!r.missing.empty()) {
    r.status = PlotStatus::kFailed;
    r.message = "the plotting script " + r.script + " did not write " + std::to_string(r.missing.size()) + " figure(s), e.g. " + r.missing[0];
  } else {
    r.status = PlotStatus::kDrawn;
  }
  return r;
}

}  // namespace tausynth::cli

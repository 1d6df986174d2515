#pragma once
// Running the tausynth executable from a test: exit code, stdout and stderr captured into the
// test's own folder; JSON Lines files read back; sweep lines compared without their wall-clock
// fields ("timing").

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_temp_dir.h"

namespace tausynth::test_support {

struct CliResult {
  int code = -1;
  std::string out, err;
};

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A JSON file written by the executable; null when there is no such file (nothing was written).
inline nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nullptr;
  nlohmann::json j;
  in >> j;
  return j;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

/// Run a shell command with stdout and stderr in `dir`.
inline CliResult RunShell(const TestTempDir& dir, const std::string& command) {
  const std::string out = dir.File("sh_stdout"), err = dir.File("sh_stderr");
  const int st = std::system(("(" + command + ") >" + out + " 2>" + err).c_str());
  CliResult r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

/// Run `tausynth ARGS` (ARGS as a shell fragment) with stdout and stderr in `dir`.
inline CliResult RunCli(const TestTempDir& dir, const std::string& args) {
  const std::string out = dir.File("cli_stdout"), err = dir.File("cli_stderr");
  const std::string cmd = std::string(TAUSYNTH_BINARY) + " " + args + " >" + out + " 2>" + err;
  const int st = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

/// The complete lines of a file (each ending in a newline), and what follows the last newline.
inline std::vector<std::string> CompleteLines(const std::string& text, std::string* rest = nullptr) {
  std::vector<std::string> lines;
  size_t pos = 0;
  for (size_t nl; (nl = text.find('\n', pos)) != std::string::npos; pos = nl + 1) lines.push_back(text.substr(pos, nl - pos));
  if (rest) *rest = text.substr(pos);
  return lines;
}

/// A sweep line without its "timing" object, as canonical text: two runs of the same point must
/// give the same text (every other field is a function of the point and the config).
inline std::string WithoutTiming(const std::string& line) {
  nlohmann::json j = nlohmann::json::parse(line);
  j.erase("timing");
  return j.dump();
}

/// index -> line without timing; duplicates counted in *duplicates.
inline std::map<long, std::string> SweepLines(const std::string& path, int* duplicates = nullptr) {
  std::map<long, std::string> m;
  if (duplicates) *duplicates = 0;
  for (const std::string& l : CompleteLines(Slurp(path))) {
    if (l.empty()) continue;
    const long i = nlohmann::json::parse(l)["point"]["index"].get<long>();
    if (!m.emplace(i, WithoutTiming(l)).second && duplicates) ++*duplicates;
  }
  return m;
}

}  // namespace tausynth::test_support

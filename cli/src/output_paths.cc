#include "output_paths.h"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "tausynth/contract/errors.h"

namespace tausynth::cli {

bool SameFile(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  struct stat sa, sb;
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ec;
  const auto na = std::filesystem::weakly_canonical(a, ec);
  if (ec) return false;
  const auto nb = std::filesystem::weakly_canonical(b, ec);
  return !ec && na == nb;
}

void CheckOutputPath(const std::string& path, const std::string& flag, const std::vector<std::string>& inputs) {
  if (path.empty()) return;
  // "-" is neither a file name nor stdout here: without the flag the result goes to stdout.
  if (path == "-")
    throw UsageError(flag + " -: give a file name; leave " + flag + " out to write to stdout (--json for JSON)");
  for (const std::string& in : inputs)
    if (SameFile(path, in)) throw UsageError(flag + " " + path + ": is an input of this command (" + in + "); refusing to overwrite it");
  struct stat st;
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw UsageError(flag + " " + path + ": is a directory; give a file name");
    if (!S_ISREG(st.st_mode)) return;  // /dev/null, a pipe: written as a stream
    if (::access(path.c_str(), W_OK) != 0) throw UsageError(flag + " " + path + ": the file is not writable");
  }
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  if (::stat(parent.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw UsageError(flag + " " + path + ": the folder " + parent.string() + " does not exist");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw UsageError(flag + " " + path + ": the folder " + parent.string() + " is not writable");
}

void CheckDistinctOutputs(const std::string& a, const std::string& flag_a, const std::string& b, const std::string& flag_b) {
  if (!a.empty() && !b.empty() && SameFile(a, b))
    throw UsageError(flag_a + " and " + flag_b + ": both name " + a + "; give two files");
}

}  // namespace tausynth::cli

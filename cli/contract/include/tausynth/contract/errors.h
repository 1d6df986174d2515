#pragma once
// Error types of the command line and the exit codes of DESIGN.md:
// 0 = ok; 1 = ran, but not certified or a check failed; 2 = bad usage, config or input;
// 3 = internal error; 4 = incomplete: what could be made is written, but part of the result could
// not be obtained (reproduce: the figures, when python3 or matplotlib is missing; simulate: the
// step does not resolve the loop, so the run cannot be trusted at this --dt).

#include <stdexcept>
#include <string>

namespace tausynth::contract {

enum ExitCode : int { kExitOk = 0, kExitNotCertified = 1, kExitBadInput = 2, kExitInternal = 3,
                     kExitIncomplete = 4 };

/// Bad input in a file: names the file, the line (0 when unknown) and the key.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string key, const std::string& message)
      : std::runtime_error(Format(file, line, key, message)),
        file_(std::move(file)), line_(line), key_(std::move(key)) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }

 private:
  static std::string Format(const std::string& file, int line, const std::string& key,
                            const std::string& message) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line);
    s += ": ";
    if (!key.empty()) s += "key '" + key + "': ";
    return s + message;
  }
  std::string file_;
  int line_;
  std::string key_;
};

/// Bad use of the command line (an option's value, a missing option): exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tausynth::contract

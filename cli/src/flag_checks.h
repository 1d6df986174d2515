#pragma once
// Checks of command-line values: a value is used as given or refused (UsageError, exit 2) with a
// message that names the flag and the accepted range; a flag that has no effect in the chosen mode
// is refused, never ignored. Which flags were given comes from CLI11 (App::count), so that no value
// doubles as an "unset" sentinel.

#include <initializer_list>
#include <string>

#include <CLI/CLI.hpp>

#include "tausynth/contract/value_checks.h"
#include "contract_names.h"

namespace tausynth::cli {


/// The flags given to one subcommand.
class GivenFlags {
 public:
  GivenFlags() = default;
  explicit GivenFlags(const CLI::App* app) : app_(app) {}
  /// The flag (e.g. "--gamma") was given at least once.
  bool operator()(const std::string& flag) const;
  /// The first of `flags` that was given, or "" if none.
  std::string AnyOf(std::initializer_list<const char*> flags) const;
  /// Refuse each given flag of `flags` when `allowed` is false: "--seed: has no effect <why>".
  void RefuseUnless(bool allowed, std::initializer_list<const char*> flags, const std::string& why) const;
  /// Refuse giving both flags: "--gain and --gain-file: give one of them".
  void RefuseBoth(const char* a, const char* b, const std::string& why) const;

 private:
  const CLI::App* app_ = nullptr;
};

/// A CLI11 check for an unsigned flag (a seed): the text must be a whole number >= 0 (CLI11
/// would otherwise wrap "-5" into a huge unsigned value).
CLI::Validator NonNegativeInteger();

}  // namespace tausynth::cli

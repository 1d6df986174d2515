#pragma once
// Typed, located access to one TOML table: every error names the file, the line and the full key
// (for example "plant.ms"), and keys that the table does not know are rejected, so that a typo
// never silently falls back to a default.

#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <toml++/toml.h>

namespace tausynth::contract {

class TomlReader {
 public:
  /// `table` may be null (the section is absent): then every optional key takes its default and a
  /// required key reports the section as missing.
  TomlReader(std::string file, std::string section, const toml::table* table, int section_line);

  bool present() const { return table_ != nullptr; }
  bool Has(const std::string& key) const;
  int LineOf(const std::string& key) const;

  double Double(const std::string& key) const;                     // required
  double Double(const std::string& key, double fallback) const;    // optional
  int Int(const std::string& key, int fallback) const;
  std::string String(const std::string& key) const;
  std::string String(const std::string& key, const std::string& fallback) const;
  bool Bool(const std::string& key, bool fallback) const;
  /// A matrix given as an array of rows of numbers: [[1, 2], [3, 4]]. A flat array [1, 2] is one
  /// row. Every row must have the same length; every entry must be finite.
  Eigen::MatrixXd Matrix(const std::string& key) const;
  std::vector<double> DoubleList(const std::string& key) const;

  /// Reject every key not in `known` (after the reads above, pass what the section accepts).
  void RejectUnknown(const std::set<std::string>& known) const;

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  std::string FullKey(const std::string& key) const;

 private:
  const toml::node* Node(const std::string& key) const;
  // The error for a required key that is absent: the section's line, and the key of this
  // section that looks like a misspelling of it (case, '_' or '-' aside, or one edit), if any.
  [[noreturn]] void Missing(const std::string& key) const;
  double NumberOf(const toml::node& node, const std::string& key) const;

  std::string file_;
  std::string section_;
  const toml::table* table_;
  int section_line_;
};

/// Parse a TOML file; a syntax error becomes an InputError with its line.
toml::table ParseTomlFile(const std::string& path);

}  // namespace tausynth::contract

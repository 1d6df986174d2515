#include "tausynth/contract/toml_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/value_checks.h"

namespace tausynth::contract {

TomlReader::TomlReader(std::string file, std::string section, const toml::table* table,
                       int section_line)
    : file_(std::move(file)), section_(std::move(section)), table_(table),
      section_line_(section_line) {}

std::string TomlReader::FullKey(const std::string& key) const {
  if (key.empty()) return section_;  // the section itself: "weights", not "weights."
  return section_.empty() ? key : section_ + "." + key;
}

void TomlReader::Fail(const std::string& key, const std::string& message) const {
  throw InputError(file_, key.empty() ? section_line_ : LineOf(key), FullKey(key), message);
}

const toml::node* TomlReader::Node(const std::string& key) const {
  return table_ ? table_->get(key) : nullptr;
}

bool TomlReader::Has(const std::string& key) const { return Node(key) != nullptr; }

int TomlReader::LineOf(const std::string& key) const {
  const toml::node* n = Node(key);
  if (n && n->source().begin.line > 0) return static_cast<int>(n->source().begin.line);
  return section_line_;
}

double TomlReader::NumberOf(const toml::node& node, const std::string& key) const {
  double v;
  if (auto f = node.as_floating_point()) {
    v = f->get();
  } else if (auto i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    throw InputError(file_, static_cast<int>(node.source().begin.line), FullKey(key),
                     std::string("expected a number, got ") +
                         (node.is_string() ? "a string" : node.is_array() ? "an array"
                                                      : node.is_boolean() ? "a boolean"
                                                      : node.is_table() ? "a table" : "another type"));
  }
  if (!std::isfinite(v))
    throw InputError(file_, static_cast<int>(node.source().begin.line), FullKey(key),
                     "expected a finite number, got " + Fmt(v));
  return v;
}

namespace {

std::string Folded(const std::string& s) {
  std::string f;
  for (char c : s)
    if (c != '_' && c != '-') f += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return f;
}

// Levenshtein distance, capped work for the short keys of a config.
size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> d(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) d[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t prev = d[0];
    d[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t cur = d[j];
      d[j] = std::min({d[j] + 1, d[j - 1] + 1, prev + (a[i - 1] == b[j - 1] ? 0 : 1)});
      prev = cur;
    }
  }
  return d[b.size()];
}

}  // namespace

void TomlReader::Missing(const std::string& key) const {
  std::string hint;
  if (table_)
    for (auto&& [k, v] : *table_) {
      const std::string other(k.str());
      if (other == key) continue;
      if (Folded(other) == Folded(key) || (key.size() > 2 && EditDistance(other, key) <= 1)) {
        hint = "; line " + std::to_string(k.source().begin.line) + " has '" + other + "': a misspelling of '" + key + "'?";
        break;
      }
    }
  throw InputError(file_, section_line_, FullKey(key), "missing required key" + hint);
}

double TomlReader::Double(const std::string& key) const {
  const toml::node* n = Node(key);
  if (!n) {
    if (!table_) Fail("", "missing section [" + section_ + "] (needed for key '" + key + "')");
    Missing(key);
  }
  return NumberOf(*n, key);
}

double TomlReader::Double(const std::string& key, double fallback) const {
  const toml::node* n = Node(key);
  return n ? NumberOf(*n, key) : fallback;
}

int TomlReader::Int(const std::string& key, int fallback) const {
  const toml::node* n = Node(key);
  if (!n) return fallback;
  if (auto i = n->as_integer()) {
    if (i->get() < -2147483647 || i->get() > 2147483647) Fail(key, "integer out of range");
    return static_cast<int>(i->get());
  }
  Fail(key, "expected an integer");
}

std::string TomlReader::String(const std::string& key) const {
  const toml::node* n = Node(key);
  if (!n) {
    if (!table_) Fail("", "missing section [" + section_ + "] (needed for key '" + key + "')");
    Missing(key);
  }
  if (auto s = n->as_string()) return s->get();
  Fail(key, "expected a string");
}

std::string TomlReader::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? String(key) : fallback;
}

bool TomlReader::Bool(const std::string& key, bool fallback) const {
  const toml::node* n = Node(key);
  if (!n) return fallback;
  if (auto b = n->as_boolean()) return b->get();
  Fail(key, "expected true or false");
}

std::vector<double> TomlReader::DoubleList(const std::string& key) const {
  const toml::node* n = Node(key);
  if (!n) Missing(key);
  std::vector<double> out;
  if (auto a = n->as_array()) {
    for (const toml::node& e : *a) out.push_back(NumberOf(e, key));
  } else {
    out.push_back(NumberOf(*n, key));
  }
  return out;
}

Eigen::MatrixXd TomlReader::Matrix(const std::string& key) const {
  const toml::node* n = Node(key);
  if (!n) {
    if (!table_) Fail("", "missing section [" + section_ + "] (needed for key '" + key + "')");
    Missing(key);
  }
  const toml::array* rows = n->as_array();
  if (!rows) Fail(key, "expected a matrix as an array of rows, e.g. [[1.0, 2.0], [3.0, 4.0]]");
  if (rows->empty()) Fail(key, "the matrix is empty");
  std::vector<std::vector<double>> data;
  const bool flat = !(*rows)[0].is_array();
  if (flat) {
    data.emplace_back();
    for (const toml::node& e : *rows) {
      if (e.is_array()) Fail(key, "mixes numbers and rows; write every row as [ ... ]");
      data.back().push_back(NumberOf(e, key));
    }
  } else {
    for (const toml::node& r : *rows) {
      const toml::array* row = r.as_array();
      if (!row)
        throw InputError(file_, static_cast<int>(r.source().begin.line), FullKey(key),
                         "mixes numbers and rows; write every row as [ ... ]");
      data.emplace_back();
      for (const toml::node& e : *row) data.back().push_back(NumberOf(e, key));
      if (data.back().empty())
        throw InputError(file_, static_cast<int>(r.source().begin.line), FullKey(key), "empty row");
      if (data.back().size() != data.front().size())
        throw InputError(file_, static_cast<int>(r.source().begin.line), FullKey(key),
                         "row " + std::to_string(data.size()) + " has " +
                             std::to_string(data.back().size()) + " entries, row 1 has " +
                             std::to_string(data.front().size()));
    }
  }
  Eigen::MatrixXd M(data.size(), data.front().size());
  for (size_t i = 0; i < data.size(); ++i)
    for (size_t j = 0; j < data[i].size(); ++j) M(i, j) = data[i][j];
  return M;
}

void TomlReader::RejectUnknown(const std::set<std::string>& known) const {
  if (!table_) return;
  for (auto&& [k, v] : *table_) {
    const std::string key(k.str());
    if (known.count(key)) continue;
    std::string list;
    for (const auto& s : known) list += (list.empty() ? "" : ", ") + s;
    throw InputError(file_, static_cast<int>(k.source().begin.line), FullKey(key),
                     "unknown key (this section accepts: " + list + ")");
  }
}

toml::table ParseTomlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory, not a TOML config file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the file");
  std::stringstream buf;
  buf << in.rdbuf();
  try {
    return toml::parse(buf.str(), path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line), "",
                     std::string("TOML syntax error: ") + std::string(e.description()));
  }
}

}  // namespace tausynth::contract

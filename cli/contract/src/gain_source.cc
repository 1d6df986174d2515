#include "tausynth/contract/gain_source.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"

namespace tausynth::contract {
namespace {

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n[]");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n[]");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

void CheckShape(const Eigen::MatrixXd& K, const Config& config, const std::string& source) {
  const auto& g = config.plant.dynamics;
  if (K.rows() != g.m() || K.cols() != g.n())
    throw UsageError(source + ": the gain must be m x n = " + std::to_string(g.m()) + "x" +
                     std::to_string(g.n()) + " for this plant (one row per input, ';' between rows), got " +
                     std::to_string(K.rows()) + "x" + std::to_string(K.cols()));
}

}  // namespace

Eigen::MatrixXd ParseGainString(const std::string& text, const std::string& option) {
  const std::string body = Trim(text);
  if (body.empty()) throw UsageError(option + ": empty gain; expected e.g. \"-3292,-6361,-10125,-20\"");
  std::vector<std::vector<double>> rows;
  const std::vector<std::string> row_texts = Split(body, ';');
  for (size_t ri = 0; ri < row_texts.size(); ++ri) {
    const std::string& row_text = row_texts[ri];
    // Entries are separated by commas, or (with no comma in the row) by blanks; an empty entry
    // ("1,,2") is an error, never skipped.
    std::vector<std::string> tokens;
    if (row_text.find(',') != std::string::npos) {
      tokens = Split(row_text, ',');
    } else {
      std::istringstream in(row_text);
      for (std::string t; in >> t;) tokens.push_back(t);
    }
    if (tokens.empty() || (tokens.size() == 1 && Trim(tokens[0]).empty()))
      throw UsageError(option + ": row " + std::to_string(ri + 1) + " is empty in gain \"" + text + "\"");
    std::vector<double> row;
    for (size_t k = 0; k < tokens.size(); ++k) {
      const std::string tok = Trim(tokens[k]);
      if (tok.empty())
        throw UsageError(option + ": entry " + std::to_string(k + 1) + " of row " + std::to_string(ri + 1) +
                         " is empty in gain \"" + text + "\" (entries are separated by ',', rows by ';')");
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || errno == ERANGE)
        throw UsageError(option + ": '" + tok + "' is not a number (gain \"" + text + "\")");
      if (!std::isfinite(v)) throw UsageError(option + ": '" + tok + "' is not finite");
      row.push_back(v);
    }
    if (!rows.empty() && row.size() != rows.front().size())
      throw UsageError(option + ": rows of unequal length in gain \"" + text + "\" (row 1 has " +
                       std::to_string(rows.front().size()) + " entries, row " + std::to_string(ri + 1) + " has " +
                       std::to_string(row.size()) + ")");
    rows.push_back(row);
  }
  Eigen::MatrixXd K(rows.size(), rows.front().size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) K(i, j) = rows[i][j];
  return K;
}

Eigen::MatrixXd ReadGainFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, 0, "", "is a directory, not a design file (--gain-file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", "cannot open the gain file (--gain-file)");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // JSON Lines (a sweep) hold one design a line: which one is meant is not for us to guess.
    const std::string first = text.substr(0, text.find('\n'));
    if (nlohmann::json::accept(first) && text.find_first_not_of(" \t\r\n", first.size()) != std::string::npos)
      throw InputError(path, 0, "", "holds several JSON documents (a sweep's JSON Lines?); --gain-file takes one design file");
    throw InputError(path, 0, "", std::string("not valid JSON (--gain-file takes a design file): ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, 0, "", "expected a JSON object with \"K\" (a design file)");
  const nlohmann::json* k = nullptr;
  if (j.contains("K")) k = &j["K"];
  else if (j.contains("design") && j["design"].is_object() && j["design"].contains("K")) k = &j["design"]["K"];
  if (!k) throw InputError(path, 0, "K", "missing key (a design file holds the gain as \"K\")");
  try {
    Eigen::MatrixXd K = MatrixFromJson(*k, "K");
    if (!K.allFinite()) throw std::invalid_argument("non-finite entry");
    return K;
  } catch (const std::exception& e) {
    throw InputError(path, 0, "K", e.what());
  }
}

std::optional<Eigen::MatrixXd> ResolveGain(const std::string& gain_text, const std::string& gain_file,
                                           const Config& config) {
  if (!gain_text.empty() && !gain_file.empty())
    throw UsageError("--gain and --gain-file: give one of them (both name the gain)");
  if (!gain_text.empty()) {
    Eigen::MatrixXd K = ParseGainString(gain_text);
    CheckShape(K, config, "--gain");
    return K;
  }
  if (!gain_file.empty()) {
    Eigen::MatrixXd K = ReadGainFile(gain_file);
    CheckShape(K, config, gain_file);
    return K;
  }
  return config.gain;
}

Eigen::MatrixXd RequireGain(const std::string& gain_text, const std::string& gain_file,
                            const Config& config) {
  auto K = ResolveGain(gain_text, gain_file, config);
  if (!K) throw UsageError("no gain: give --gain \"k1,k2,...\", --gain-file design.json, or [gain] K in the config");
  return *K;
}

}  // namespace tausynth::contract

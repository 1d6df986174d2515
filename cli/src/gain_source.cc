#include "gain_source.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "errors.h"
#include "output.h"

namespace tausynth::cli {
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
  for (const std::string& row_text : Split(body, ';')) {
    std::vector<double> row;
    std::string r = row_text;
    for (char& c : r)
      if (c == ' ' || c == '\t') c = ',';
    for (const std::string& tok_raw : Split(r, ',')) {
      const std::string tok = Trim(tok_raw);
      if (tok.empty()) continue;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(tok.c_str(), &end);
      if (end == tok.c_str() || *end != '\0' || errno == ERANGE)
        throw UsageError(option + ": '" + tok + "' is not a number (gain \"" + text + "\")");
      if (!std::isfinite(v)) throw UsageError(option + ": '" + tok + "' is not finite");
      row.push_back(v);
    }
    if (row.empty()) throw UsageError(option + ": empty row in gain \"" + text + "\"");
    if (!rows.empty() && row.size() != rows.front().size())
      throw UsageError(option + ": rows of unequal length in gain \"" + text + "\"");
    rows.push_back(row);
  }
  Eigen::MatrixXd K(rows.size(), rows.front().size());
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) K(i, j) = rows[i][j];
  return K;
}

Eigen::MatrixXd ReadGainFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the gain file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
  const nlohmann::json* k = nullptr;
  if (j.contains("K")) k = &j["K"];
  else if (j.contains("design") && j["design"].contains("K")) k = &j["design"]["K"];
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

}  // namespace tausynth::cli

#include "tausynth/contract/output.h"

#include <cmath>
#include <iostream>
#include <stdexcept>

#include "tausynth/contract/config.h"
#include "tausynth/roads/atomic_file.h"

namespace tausynth::contract {

nlohmann::json Versions() {
  return {{"tausynth", TAUSYNTH_VERSION},  {"ipopt", TAUSYNTH_IPOPT_VERSION},
          {"nlopt", TAUSYNTH_NLOPT_VERSION}, {"ceres", TAUSYNTH_CERES_VERSION},
          {"eigen", TAUSYNTH_EIGEN_VERSION}, {"fftw", TAUSYNTH_FFTW_VERSION}};
}

nlohmann::json Envelope(const std::string& command, const Config& config,
                        const std::vector<uint64_t>& seeds) {
  nlohmann::json j;
  j["schema"] = "tausynth." + command + "/1";
  j["tausynth_version"] = TAUSYNTH_VERSION;
  j["versions"] = Versions();
  j["config"] = config.path;
  j["config_hash"] = config.sha256.empty() ? nlohmann::json(nullptr) : nlohmann::json("sha256:" + config.sha256);
  j["seeds"] = seeds;
  return j;
}

nlohmann::json MatrixToJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < M.cols(); ++j) row.push_back(NumberOrNull(M(i, j)));
    rows.push_back(row);
  }
  return rows;
}

Eigen::MatrixXd MatrixFromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.empty()) throw std::invalid_argument(what + ": expected an array of rows");
  const bool flat = !j[0].is_array();
  const size_t rows = flat ? 1 : j.size();
  const size_t cols = flat ? j.size() : j[0].size();
  Eigen::MatrixXd M(rows, cols);
  for (size_t r = 0; r < rows; ++r) {
    const nlohmann::json& row = flat ? j : j[r];
    if (!row.is_array() || row.size() != cols) throw std::invalid_argument(what + ": rows of unequal length");
    for (size_t c = 0; c < cols; ++c) {
      if (!row[c].is_number()) throw std::invalid_argument(what + ": non-numeric entry");
      M(r, c) = row[c].get<double>();
    }
  }
  return M;
}

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void WriteFileAtomic(const std::string& path, const std::string& text) { roads::WriteFileAtomic(path, text); }

void EmitJson(const nlohmann::json& j, const std::string& out_path, bool to_stdout) {
  const std::string text = j.dump(2) + "\n";
  if (!out_path.empty()) WriteFileAtomic(out_path, text);
  else if (to_stdout) std::cout << text << std::flush;
}

}  // namespace tausynth::contract

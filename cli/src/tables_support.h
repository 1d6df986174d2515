#pragma once
// Tables 1-3 as JSON (shared by `tables` and `reproduce`).

#include <cstdint>
#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "tausynth/contract/config.h"
#include "contract_names.h"

namespace tausynth::cli {

struct TablesRequest {
  std::string method = "exact";  ///< "exact", "exact_finite" or "monte_carlo"
  double horizon_s = 0;          ///< exact_finite: T of Eqs. (33)-(35); 0 = [road] T
  int runs = 100;
  int threads = 0;
  uint64_t seed = 1;
  std::string printed_path;      ///< CSV of the printed values
  bool quiet = false;
};

/// {"method", "cells": [{table, quantity, Sg0, tau_s, open_loop, closed_loop, paper_open_loop,
/// paper_closed_loop, closed_loop_difference, open_loop_relative_difference}],
/// "max_abs_closed_loop_difference", "max_open_loop_relative_difference", "wall_s"}.
nlohmann::json ComputeTablesJson(const Config& config, const Eigen::MatrixXd& K, const TablesRequest& req);

void PrintTables(const nlohmann::json& j);

}  // namespace tausynth::cli

#include "tables_support.h"

#include <cmath>
#include <cstdio>

#include "command_support.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/sim/paper_tables.h"

namespace tausynth::cli {

nlohmann::json ComputeTablesJson(const Config& config, const Eigen::MatrixXd& K, const TablesRequest& req) {
  sim::PaperTablesOptions po;
  if (req.method == "exact") po.method = sim::TableMethod::kExact;
  else if (req.method == "exact_finite") po.method = sim::TableMethod::kExactFiniteHorizon;
  else if (req.method == "monte_carlo") po.method = sim::TableMethod::kMonteCarlo;
  else throw UsageError("--method: expected exact, exact_finite or monte_carlo, got '" + req.method + "'");
  if (req.horizon_s < 0 || !std::isfinite(req.horizon_s)) throw UsageError("--horizon: must be >= 0 s");
  po.horizon_s = req.horizon_s;
  po.road = HarmonicRoadFromConfig(config.road);
  po.monte_carlo.runs = req.runs;
  po.monte_carlo.duration_s = config.road.duration_s;
  po.monte_carlo.threads = req.threads;
  po.monte_carlo.base_seed = req.seed;
  po.monte_carlo.simulator.dt_s = config.simulation.dt_s;
  if (po.method == sim::TableMethod::kMonteCarlo) po.progress = ProgressPrinter("tables (Monte Carlo draws)", req.quiet);
  std::string why;
  if (!po.IsValid(&why)) throw UsageError(why);
  std::vector<sim::TableCell> printed;
  try {
    printed = sim::LoadPrintedTables(req.printed_path);
  } catch (const std::exception& e) {
    throw InputError(req.printed_path, 0, "", e.what());
  }
  const sim::PaperTables t = sim::ComputePaperTables(config.plant.dynamics, config.plant.physical, K, po);
  nlohmann::json cells = nlohmann::json::array();
  double worst_closed = 0, worst_open = 0;
  int unstable_cells = 0;
  for (const auto& c : t.cells) {
    // A loop that is unstable at the cell's delay has no RMS: the cell says "unstable", its value
    // is null and it is left out of the differences from print.
    nlohmann::json cell = {{"table", c.table}, {"quantity", c.quantity}, {"Sg0", c.Sg0}, {"tau_s", c.tau_s},
                           {"open_loop", NumberOrNull(c.open_loop)}, {"closed_loop", NumberOrNull(c.closed_loop)},
                           {"open_loop_status", c.open_loop_stable ? "stable" : "unstable"},
                           {"closed_loop_status", c.closed_loop_stable ? "stable" : "unstable"}};
    unstable_cells += (c.closed_loop_stable ? 0 : 1) + (c.open_loop_stable ? 0 : 1);
    const sim::TableCell* p = nullptr;
    for (const auto& q : printed)
      if (q.table == c.table && std::abs(q.Sg0 - c.Sg0) <= 1e-9 * c.Sg0 && std::abs(q.tau_s - c.tau_s) < 1e-9) p = &q;
    if (p) {
      cell["paper_open_loop"] = p->open_loop;
      cell["paper_closed_loop"] = p->closed_loop;
      const double dc = c.closed_loop - p->closed_loop;
      const double dor = (c.open_loop - p->open_loop) / p->open_loop;
      cell["closed_loop_difference"] = NumberOrNull(dc);
      cell["open_loop_relative_difference"] = NumberOrNull(dor);
      if (c.closed_loop_stable) worst_closed = std::max(worst_closed, std::isfinite(dc) ? std::abs(dc) : INFINITY);
      if (c.open_loop_stable) worst_open = std::max(worst_open, std::isfinite(dor) ? std::abs(dor) : INFINITY);
    } else {
      cell["paper_open_loop"] = nullptr;
      cell["paper_closed_loop"] = nullptr;
    }
    cells.push_back(cell);
  }
  nlohmann::json j;
  j["method"] = req.method;
  if (po.method == sim::TableMethod::kExactFiniteHorizon)
    j["horizon_s"] = req.horizon_s > 0 ? req.horizon_s : config.road.duration_s;
  else if (po.method == sim::TableMethod::kMonteCarlo)
    j["horizon_s"] = config.road.duration_s;
  j["K"] = MatrixToJson(K);
  j["units"] = {{"accel", "m/s^2"}, {"susp_defl", "cm"}, {"tyre_defl", "cm"}};
  j["cells"] = cells;
  j["unstable_cells"] = unstable_cells;
  j["max_abs_closed_loop_difference"] = NumberOrNull(worst_closed);
  j["max_open_loop_relative_difference"] = NumberOrNull(worst_open);
  if (po.method == sim::TableMethod::kMonteCarlo) {
    j["runs"] = req.runs;
    j["runs_total"] = t.runs_total;
    j["runs_diverged"] = t.runs_diverged;
  }
  j["wall_s"] = t.wall_s;
  return j;
}

void PrintTables(const nlohmann::json& j) {
  static const char* kTitle[] = {"", "Table 1: RMS sprung-mass acceleration (m/s^2)",
                                 "Table 2: RMS suspension deflection (cm)", "Table 3: RMS tyre deflection (cm)"};
  std::printf("method: %s%s\n", j["method"].get<std::string>().c_str(),
              j.contains("horizon_s") ? (", T = " + j["horizon_s"].dump() + " s").c_str() : " (steady state)");
  int table = 0;
  for (const auto& c : j["cells"]) {
    if (c["table"].get<int>() != table) {
      table = c["table"].get<int>();
      std::printf("\n%s\n%-10s %6s | %8s %8s | %8s %8s %8s\n", kTitle[table], "Sg0", "tau", "open", "paper",
                  "closed", "paper", "diff");
    }
    auto num = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
    auto value = [&](const char* status, const char* key) {
      char b[32];
      if (c.value(status, "stable") != "stable") return std::string("unstable");
      std::snprintf(b, sizeof b, "%8.3f", num(c[key]));
      return std::string(b);
    };
    const bool closed_ok = c.value("closed_loop_status", "stable") == "stable";
    std::printf("%5.0fe-6    %4.0fms | %8s %8.2f | %8s %8.2f %s\n", c["Sg0"].get<double>() * 1e6,
                c["tau_s"].get<double>() * 1e3, value("open_loop_status", "open_loop").c_str(), num(c["paper_open_loop"]),
                value("closed_loop_status", "closed_loop").c_str(), num(c["paper_closed_loop"]),
                closed_ok ? ([&] { char b[32]; std::snprintf(b, sizeof b, "%+8.3f", num(c["closed_loop"]) - num(c["paper_closed_loop"])); return std::string(b); })().c_str()
                          : "       -");
  }
  auto num = [](const nlohmann::json& v) { return v.is_null() ? NAN : v.get<double>(); };
  std::printf("\nlargest |closed loop - print| = %.4f; largest open-loop relative difference = %.1f%%\n",
              num(j["max_abs_closed_loop_difference"]), 100 * num(j["max_open_loop_relative_difference"]));
  if (j.value("unstable_cells", 0) > 0)
    std::printf("%d cell(s) unstable: the loop has no RMS at that delay (exact stability intervals)\n",
                j["unstable_cells"].get<int>());
}

}  // namespace tausynth::cli

// The sweep of the module: the command line's sweep engine (sweep_plan.h) on the config's grid,
// its output file opened, resumed and appended as `tausynth sweep -o` does (sweep_file.h).

#include <algorithm>
#include <thread>

#include "call.h"
#include "request.h"
#include "tausynth/contract/common.h"
#include "tausynth/contract/sweep_file.h"
#include "tausynth/contract/sweep_plan.h"

namespace tausynth::python {
namespace {

using nlohmann::json;

// {"config_path", "out", "resume", "jobs", "shard", "validate", "method", "solver"} -> {"lines"
// (those of this run, when there is no out), "points", "run", "certified", "resumed", "grid_hash"}.
json SweepCommand(const json& req, const CallContext& ctx) {
  contract::Config base = contract::LoadConfig(req.at("config_path").get<std::string>());
  contract::RefuseDesignOnlyKeys(base, "sweep");
  if (req.contains("method") && req["method"].is_string()) base.sweep.method = req["method"];
  const contract::Shard shard = contract::ParseShard(req.value("shard", std::string("0/1")), "shard");
  const contract::SweepGrid grid(base);
  contract::SweepRunOptions run;
  run.solver = SolverOf(req);
  run.validate = req.value("validate", true);
  run.stop = ctx.stop;
  contract::MakeDesignOptions(base, run.solver);  // a bad setting before any work
  const json header = contract::SweepLineHeader(grid, run);
  std::vector<long> mine;
  for (long i = 0; i < grid.size(); ++i)
    if (shard.Contains(i)) mine.push_back(i);
  const std::string out = req.value("out", std::string());
  contract::SweepFile sf = contract::OpenSweepFile(out, req.value("resume", false), grid, header, shard,
                                                   req.value("shard", std::string("0/1")));
  std::vector<long> todo;
  for (long i : mine)
    if (!sf.finished.count(i)) todo.push_back(i);
  const int jobs = static_cast<int>(std::max<long>(1, std::min<long>(req.value("jobs", 1), static_cast<long>(todo.size()))));
  json lines = json::array();
  long certified = sf.finished_certified, done = 0;
  contract::SolveSweepPoints(grid, todo, run, header, jobs, [&](long, const json& line) {
    if (sf.file) sf.file->Append(line.dump() + "\n");
    else lines.push_back(line);
    certified += line.value("certified", false) ? 1 : 0;
    ++done;
    if (ctx.progress) {
      synth::ProgressEvent e;
      e.kind = "point";
      e.detail = "sweep point " + line["point"]["index"].dump();
      e.done = static_cast<int>(done + sf.finished.size());
      e.total = static_cast<int>(mine.size());
      e.certified = line.value("certified", false);
      ctx.progress(e);
    }
  });
  if (ctx.stop.StopRequested()) return json(nullptr);
  return {{"lines", lines}, {"points", mine.size()}, {"run", done}, {"certified", certified},
          {"resumed", sf.finished.size()}, {"grid_hash", grid.grid_hash()}, {"out", out}};
}

}  // namespace

void RegisterSweepCommands() { Register("sweep", SweepCommand); }

}  // namespace tausynth::python

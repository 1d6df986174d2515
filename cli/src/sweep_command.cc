// tausynth sweep: one computation per point of the grid of [sweep] (sweep_plan.h), one JSON line
// per finished point, appended and fsync'ed as soon as the point is done (sweep_io.h), so that a
// killed sweep keeps every finished point and --resume continues it. Points run on --jobs threads;
// a point's line depends on the point and the config alone, never on the threads, the shards, the
// order or an earlier run. --shard I/N runs the points whose index is I mod N (cluster arrays:
// scripts/sweep_slurm.sh); `tausynth merge` joins the shards.

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>
#include <set>
#include <thread>

#include "app.h"
#include "tausynth/contract/problem_config.h"
#include "command_support.h"
#include "progress_reporter.h"
#include "design_flags.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/contract/validation_policy.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "output_paths.h"
#include "tausynth/contract/sweep_file.h"
#include "tausynth/contract/sweep_io.h"
#include "tausynth/contract/method_rules.h"
#include "tausynth/contract/sweep_plan.h"

namespace tausynth::cli {
namespace {

struct SweepOptions {
  CommonOptions common;
  std::string shard = "0/1";
  SolverSettings solver;
  int jobs = 0;  // 0: not given, all cores
  bool resume = false;
  bool no_validate = false;
  bool require_all = false;
  bool no_paper_seeds = false;
  bool dry_run = false;
  std::string method;  ///< empty: [sweep] method, else [design] method
};

int AvailableCores() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

int RunSweep(SweepOptions o) {
  // Every usage and input check comes before the output file is touched.
  const GivenFlags& given = o.common.given;
  if (o.resume && o.common.output_path.empty())
    throw UsageError("--resume needs -o FILE: the JSON Lines file of the sweep to continue");
  given.RefuseUnless(!o.dry_run, {"--jobs", "--resume", "--require-all"}, "with --dry-run (nothing is solved)");
  given.RefuseUnless(o.dry_run || !o.common.output_path.empty(), {"--json"},
                     "without -o (the lines go to stdout already); with -o it also prints them");
  Config base = LoadConfig(o.common.config_path);
  RefuseDesignOnlyKeys(base, "sweep");
  CheckOutputPath(o.common.output_path, "-o", {o.common.config_path});
  if (!o.method.empty()) {
    if (!MethodHasRole(o.method, MethodRole::kDesign))
      throw UsageError("--method: expected " + MethodList(MethodRole::kDesign) + ", got '" + o.method + "'");
    if (base.sweep.fixed_gain && !MethodHasRole(o.method, MethodRole::kCertify))
      throw UsageError("--method " + o.method + ": a fixed-gain sweep ([sweep] fixed_gain = true) analyses the gain by " +
                       MethodList(MethodRole::kCertify) + "; " + o.method + " designs one");
    if (base.sweep.mode != "design" && !MethodHasRole(o.method, MethodRole::kSearch))
      throw UsageError("--method " + o.method + ": mode = \"" + base.sweep.mode + "\" searches with " +
                       MethodList(MethodRole::kSearch));
    base.sweep.method = o.method;
  }
  // [controller] / [robust]: the method must take them (the grid checks the rest, sweep_plan.h).
  if (HasProblemSections(base)) CheckProblemMethod(base, base.sweep.method.empty() ? base.design.method : base.sweep.method, !o.method.empty());
  const Shard shard = ParseShard(o.shard);
  o.solver.paper_seeds = !o.no_paper_seeds;
  const SweepGrid grid(base);
  CheckSolverFlags(o.solver, given, grid.design_method());
  MakeDesignOptions(base, o.solver);  // rejects a bad --solver now
  SweepRunOptions run;
  run.solver = o.solver;
  run.validate = !o.no_validate;
  const nlohmann::json header = SweepLineHeader(grid, run);

  std::vector<long> mine;
  for (long i = 0; i < grid.size(); ++i)
    if (shard.Contains(i)) mine.push_back(i);
  if (o.dry_run) {
    // The grid alone: one line per point of the shard, nothing solved, nothing written.
    if (!o.common.quiet)
      std::fprintf(stderr, "sweep: %ld points in the grid (mode %s, %s, %s), %zu in shard %d/%d\n", grid.size(),
                   grid.mode().c_str(), grid.method().c_str(), grid.grid_hash().c_str(), mine.size(), shard.index,
                   shard.count);
    if (o.common.json)
      for (long i : mine) std::printf("%s\n", grid.Point(i).dump().c_str());
    return kExitOk;
  }

  // What an earlier run of this sweep finished (--resume).
  const std::string& out = o.common.output_path;
  SweepFile sf = OpenSweepFile(out, o.resume, grid, header, shard, o.shard);
  const std::set<long>& finished = sf.finished;
  const long finished_certified = sf.finished_certified;
  const JsonlFile& previous = sf.previous;
  std::unique_ptr<JsonlAppender>& file = sf.file;
  std::vector<long> todo;
  for (long i : mine)
    if (!finished.count(i)) todo.push_back(i);

  const int cores = AvailableCores();
  int jobs = o.jobs > 0 ? o.jobs : cores;
  jobs = static_cast<int>(std::max<long>(1, std::min<long>(jobs, static_cast<long>(todo.size()))));
  if (!o.common.quiet) {
    std::fprintf(stderr, "sweep: %ld points in the grid (mode %s, %s), %zu in shard %d/%d", grid.size(),
                 grid.mode().c_str(), grid.method().c_str(), mine.size(), shard.index, shard.count);
    if (o.resume && !out.empty())
      std::fprintf(stderr, "; %s: %zu finished%s, %zu to run", out.c_str(), finished.size(),
                   previous.dropped_partial_line ? (", a partial last line (line " + std::to_string(previous.partial_line) + ") dropped").c_str() : "",
                   todo.size());
    std::fprintf(stderr, "; %d thread%s\n", jobs, jobs > 1 ? "s" : "");
  }

  SweepProgress progress(static_cast<long>(mine.size()), static_cast<long>(finished.size()), finished_certified,
                         o.common.quiet);
  // Inside the points, at least every 5 s: the solves and probes of every point so far and what
  // runs. A best value belongs to one point's search, and a point's stage (its validation) does
  // not end the sweep's solving: the heartbeat gets neither.
  ProgressReporter work("sweep work", o.common.quiet);
  run.progress = [sink = work.Sink()](const synth::ProgressEvent& e) {
    synth::ProgressEvent w = e;
    w.best = std::numeric_limits<double>::quiet_NaN();
    w.best_name.clear();
    if (w.kind == "stage") w.kind = "point_stage";
    sink(w);
  };
  try {
    SolveSweepPoints(grid, todo, run, header, jobs, [&](long, const nlohmann::json& line) {
      const std::string text = line.dump() + "\n";
      if (file) file->Append(text);
      if (!file || o.common.json) {
        std::fputs(text.c_str(), stdout);
        std::fflush(stdout);
      }
      const nlohmann::json diagnosis = line.value("diagnosis", nlohmann::json());
      if (diagnosis.is_string() && !o.common.quiet)
        std::fprintf(stderr, "sweep: point %s not certified, no solve run: %s\n", line["point"]["index"].dump().c_str(),
                     diagnosis.get<std::string>().c_str());
      progress.Point(BoolOr(line, "certified"));
    });
  } catch (...) {
    work.Finish();
    progress.Finish();
    throw;
  }
  work.Finish();
  progress.Finish();

  const long certified = progress.certified();  // resumed points included, as the progress lines
  if (!o.common.quiet) {
    const double el = progress.elapsed_s();
    std::fprintf(stderr, "sweep: %ld of %zu points certified (%ld run in %.1f s, %.3g points/s on %d thread%s%s)\n",
                 certified, mine.size(), progress.run(), el, el > 0 ? progress.run() / el : 0.0, jobs,
                 jobs > 1 ? "s" : "", finished.empty() ? "" : (", " + std::to_string(finished.size()) + " resumed").c_str());
  }
  return (o.require_all && certified < static_cast<long>(mine.size())) ? kExitNotCertified : kExitOk;
}

}  // namespace

void AddSweepCommand(CLI::App& app, CommandRunner* run) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep",
      "Designs or searches over grids of gamma, alpha, beta, tau_bar, plant parameters (JSON Lines)\n"
      "One computation per point of the grid of the config's [sweep] section: lists of gamma,\n"
      "alpha, beta, tau_bar and of quarter-car parameters (ms, mu, ks, cs, kt, ct); a missing list\n"
      "takes the single value of [design] / [weights] / [plant]. mode = \"design\" (default) designs\n"
      "at each point, \"max_tau_bar\" searches the largest certified tau_bar, \"min_gamma\" the\n"
      "smallest certified gamma; fixed_gain = true analyses [gain] K instead of designing.\n"
      "Each finished point is one JSON line, appended to -o and fsync'ed at once: a killed sweep\n"
      "keeps its finished points and --resume continues it (the file must be this sweep's: same\n"
      "grid_hash and options_hash). Each line carries its coordinates (\"point\"), its plant, the\n"
      "design fields and, apart in \"timing\", its wall-clock times. Points run on --jobs threads;\n"
      "a point's answer does not depend on --jobs, --shard, resuming or the order of points (no\n"
      "warm start across points). --shard I/N runs every N-th point (cluster arrays, see\n"
      "scripts/sweep_slurm.sh); `tausynth merge` joins shards; `tausynth check -c` gates on them.\n"
      "With [controller] (output feedback, structure masks) or [robust] (a plant set) every point\n"
      "designs or searches that problem by bessel_legendre; its line carries the controller and the\n"
      "true worst case.\n"
      "Example: tausynth sweep -c data/examples/sweep.toml -o sweep.jsonl --jobs 2");
  CommonFlagsSpec spec;
  spec.config_required = true;
  spec.output_help =
      "append each finished point to this JSON Lines file, one line per point, fsync'ed as it ends "
      "(default: stdout)";
  AddCommonOptions(sub, &o->common, spec);
  sub->add_option("--method", o->method,
                  "the method (default: [sweep] method, else [design] method):\n" + MethodHelp(MethodRole::kDesign));
  sub->add_option("--shard", o->shard, "I/N: run the points with index % N == I (default 0/1)");
  sub->add_option("--jobs", o->jobs, "points solved at once, on as many threads (default: all cores)")
      ->check(CLI::Validator(
          [](std::string& v) {
            try {
              if (std::stoi(v) >= 1) return std::string();
            } catch (const std::exception&) {
            }
            return "must be a number of threads >= 1, got '" + v + "'";
          },
          "N >= 1"));
  sub->add_flag("--resume", o->resume,
                "continue the sweep in -o: skip its finished points, drop a partial last line, append the rest");
  sub->add_flag("--no-validate", o->no_validate, "skip the simulator validation of each point");
  sub->add_flag("--dry-run", o->dry_run, "check the config and the grid, solve nothing (--json: the points)");
  sub->add_flag("--require-all", o->require_all, "exit 1 unless every point is certified");
  AddSolverFlags(sub, &o->solver, &o->no_paper_seeds);
  sub->callback([run, o]() { *run = [o]() { return RunSweep(*o); }; });
}

}  // namespace tausynth::cli

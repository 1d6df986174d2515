// Sweep throughput on the paper's quarter car: 48 Theorem 1 designs (6 gamma x 8 tau_bar), each
// certified and validated in the simulator, solved by the sweep's own thread pool on 1 and on 2
// threads. Counter points_per_s (wall clock); the speed-up of 2 threads is the ratio of the two,
// on an otherwise idle machine (with the kernel's autogroup scheduling, a busy neighbour session
// caps this process's share of the cores however many threads it runs). process_cpu_s_per_point
// is the CPU time of all threads per point: equal for 1 and 2 threads when nothing is serialised.
#include <benchmark/benchmark.h>

#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tausynth/contract/config.h"
#include "tausynth/contract/sweep_plan.h"

namespace {

using tausynth::contract::SweepGrid;

const SweepGrid& Grid() {
  static const SweepGrid grid = [] {
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("tausynth_sweep_bench_" + std::to_string(::getpid()) + ".toml")).string();
    std::ofstream(path) << "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"theorem1\"\n"
                           "[sweep]\ngamma = [9.0, 10.0, 11.0, 13.0, 15.0, 20.0]\n"
                           "tau_bar = [0.002, 0.005, 0.010, 0.015, 0.020, 0.026, 0.030, 0.035]\n";
    const tausynth::contract::Config config = tausynth::contract::LoadConfig(path);
    std::remove(path.c_str());
    return SweepGrid(config);
  }();
  return grid;
}

void BM_Sweep(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  tausynth::contract::SweepRunOptions run;
  const nlohmann::json header = tausynth::contract::SweepLineHeader(Grid(), run);
  std::vector<long> all;
  for (long i = 0; i < Grid().size(); ++i) all.push_back(i);
  long points = 0, certified = 0;
  double seconds = 0, cpu = 0;
  auto process_cpu = [] {
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  for (auto _ : state) {
    const double c0 = process_cpu();
    const auto t0 = std::chrono::steady_clock::now();
    tausynth::contract::SolveSweepPoints(Grid(), all, run, header, jobs, [&](long, const nlohmann::json& line) {
      ++points;
      certified += line.value("certified", false);
    });
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu += process_cpu() - c0;
  }
  state.counters["process_cpu_s_per_point"] = cpu / points;
  state.counters["points_per_s"] = points / seconds;
  state.counters["certified"] = static_cast<double>(certified) / state.iterations();
}

BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->ArgName("jobs")->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

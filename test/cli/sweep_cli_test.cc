// tausynth sweep and merge end to end: lines streamed and kept through kill -9, --resume equal to
// an uninterrupted run point by point, the same lines whatever --jobs or --shard, the search and
// fixed-gain modes and plant-parameter axes, bad input refused before anything is written, and
// merge failing on missing, duplicated and foreign points.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"

extern char** environ;

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::CompleteLines;
using tausynth::test_support::RunCli;
using tausynth::test_support::Slurp;
using tausynth::test_support::SweepLines;
using tausynth::test_support::TestTempDir;
using tausynth::test_support::WithoutTiming;
using tausynth::test_support::WriteText;

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

// 12 Theorem 1 designs on the paper's quarter car: every one certified, each a fraction of a
// second, so that a kill lands between points and in the middle of them.
const char* kTwelvePoints =
    "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"theorem1\"\n"
    "[sweep]\ngamma = [9.0, 11.0, 15.0]\ntau_bar = [0.005, 0.010, 0.020, 0.026]\n";

bool Exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

class SweepCli : public ::testing::Test {
 protected:
  std::string Config(const std::string& name, const std::string& text) const {
    const std::string p = dir_.File(name);
    WriteText(p, text);
    return p;
  }
  CliResult Run(const std::string& args) const { return RunCli(dir_, args); }
  std::string File(const std::string& name) const { return dir_.File(name); }

  // Start `tausynth sweep ARGS...` without waiting; stdout and stderr into the test's folder.
  pid_t Spawn(const std::vector<std::string>& args) const {
    std::vector<std::string> argv_s = {TAUSYNTH_BINARY, "sweep"};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    const std::string out = File("spawn_stdout"), err = File("spawn_stderr");
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, TAUSYNTH_BINARY, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    EXPECT_EQ(rc, 0);
    return pid;
  }

  // Run a sweep into `out` and SIGKILL it once `after` complete lines are on disk. Returns false
  // if the sweep finished before the kill.
  bool KillAfter(const std::string& config, const std::string& out, int after, const std::string& jobs) const {
    const pid_t pid = Spawn({"-c", config, "-o", out, "--jobs", jobs, "-q", "--resume"});
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
      int st = 0;
      if (::waitpid(pid, &st, WNOHANG) == pid) return false;  // finished first
      if (static_cast<int>(CompleteLines(Slurp(out)).size()) >= after) break;
      if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(300)) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(pid, SIGKILL);
    int st = 0;
    ::waitpid(pid, &st, 0);
    EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);
    return true;
  }

 private:
  const TestTempDir dir_;
};

TEST_F(SweepCli, KillNineKeepsFinishedPointsAndResumeEqualsAnUninterruptedRun) {
  const std::string cfg = Config("sweep.toml", kTwelvePoints);
  const std::string ref = File("reference.jsonl");
  ASSERT_EQ(Run("sweep -c " + cfg + " --jobs 2 -q -o " + ref).code, 0);
  const auto reference = SweepLines(ref);
  ASSERT_EQ(reference.size(), 12u);

  // Several kill points: after the first line, in the middle, near the end; one or two threads.
  struct Kill {
    int after;
    const char* jobs;
  };
  for (const Kill k : {Kill{1, "1"}, Kill{5, "2"}, Kill{10, "1"}, Kill{3, "2"}}) {
    SCOPED_TRACE("kill after " + std::to_string(k.after) + " lines, --jobs " + k.jobs);
    const std::string out = File("killed_" + std::to_string(k.after) + "_" + k.jobs + ".jsonl");
    const bool killed = KillAfter(cfg, out, k.after, k.jobs);
    // Every complete line on disk is a finished point, identical to the uninterrupted run's, and
    // at most the text after the last newline is partial.
    std::string rest;
    const std::vector<std::string> kept = CompleteLines(Slurp(out), &rest);
    EXPECT_GE(static_cast<int>(kept.size()), k.after);
    EXPECT_TRUE(killed) << "the sweep finished before the kill";
    EXPECT_LT(kept.size(), 12u) << "the kill came too late to test anything";
    std::set<long> seen;
    for (const std::string& l : kept) {
      const long i = nlohmann::json::parse(l)["point"]["index"].get<long>();
      EXPECT_TRUE(seen.insert(i).second) << "point " << i << " twice";
      EXPECT_EQ(WithoutTiming(l), reference.at(i)) << "point " << i;
    }
    EXPECT_EQ(rest.find('\n'), std::string::npos);
    const std::string before = Slurp(out).substr(0, Slurp(out).size() - rest.size());

    // --resume: the finished points are kept byte for byte, the others appended.
    const CliResult r = Run("sweep -c " + cfg + " --jobs " + k.jobs + " --resume -o " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(std::to_string(kept.size()) + " finished"), std::string::npos) << r.err;
    const std::string after = Slurp(out);
    EXPECT_EQ(after.substr(0, before.size()), before);
    int duplicates = 0;
    EXPECT_EQ(SweepLines(out, &duplicates), reference);
    EXPECT_EQ(duplicates, 0);
    // A finished sweep resumed again runs nothing and changes nothing.
    ASSERT_EQ(Run("sweep -c " + cfg + " --resume -q -o " + out).code, 0);
    EXPECT_EQ(Slurp(out), after);
  }
}

TEST_F(SweepCli, TwoSweepsNeverWriteOneFile) {
  const std::string cfg = Config("sweep.toml", kTwelvePoints);
  const std::string out = File("shared.jsonl");
  const pid_t first = Spawn({"-c", cfg, "-o", out, "--jobs", "1", "-q"});
  while (CompleteLines(Slurp(out)).empty()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  // The running sweep holds the file's lock: a second one (resuming it) is refused, exit 2.
  const CliResult r = Run("sweep -c " + cfg + " --resume -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(out + ": is being written by another sweep"), std::string::npos) << r.err;
  ::kill(first, SIGKILL);
  int st = 0;
  ::waitpid(first, &st, 0);
  // Once it is gone, the lock is too.
  EXPECT_EQ(Run("sweep -c " + cfg + " --resume -q -o " + out).code, 0);
  EXPECT_EQ(SweepLines(out).size(), 12u);
}

TEST_F(SweepCli, ResumeDropsAPartialLastLine) {
  const std::string cfg = Config("sweep.toml", kTwelvePoints);
  const std::string ref = File("reference.jsonl");
  ASSERT_EQ(Run("sweep -c " + cfg + " -q -o " + ref).code, 0);
  const std::vector<std::string> lines = CompleteLines(Slurp(ref));
  ASSERT_EQ(lines.size(), 12u);
  // Four points, then half of the fifth line (what a writer killed inside write() would leave).
  const std::string out = File("partial.jsonl");
  std::string text;
  for (int i = 0; i < 4; ++i) text += lines[i] + "\n";
  WriteText(out, text + lines[4].substr(0, lines[4].size() / 2));
  const CliResult r = Run("sweep -c " + cfg + " --resume -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("partial last line (line 5) dropped"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out).substr(0, text.size()), text);
  int duplicates = 0;
  EXPECT_EQ(SweepLines(out, &duplicates), SweepLines(ref));
  EXPECT_EQ(duplicates, 0);
}

TEST_F(SweepCli, LinesDoNotDependOnJobsShardsOrOrder) {
  const std::string cfg = Config("sweep.toml", kTwelvePoints);
  const std::string one = File("jobs1.jsonl"), two = File("jobs2.jsonl");
  ASSERT_EQ(Run("sweep -c " + cfg + " --jobs 1 -q -o " + one).code, 0);
  ASSERT_EQ(Run("sweep -c " + cfg + " --jobs 2 -q -o " + two).code, 0);
  const auto reference = SweepLines(one);
  ASSERT_EQ(reference.size(), 12u);
  // Byte-identical lines once "timing" (every wall-clock field) is left out.
  EXPECT_EQ(SweepLines(two), reference);
  for (const std::string& l : CompleteLines(Slurp(two))) {
    const nlohmann::json j = nlohmann::json::parse(l);
    EXPECT_TRUE(j["timing"].contains("wall_s"));
    EXPECT_FALSE(j["solver"].contains("wall_s")) << "a wall-clock field outside timing";
  }
  // Three shards, each run in its own order (the shard's points only), merged: the same lines.
  std::string parts;
  for (int s = 0; s < 3; ++s) {
    const std::string part = File("part-" + std::to_string(s) + ".jsonl");
    ASSERT_EQ(Run("sweep -c " + cfg + " --shard " + std::to_string(s) + "/3 --jobs 2 -q -o " + part).code, 0);
    for (const auto& [i, line] : SweepLines(part)) EXPECT_EQ(i % 3, s) << "point " << i << " in shard " << s;
    parts += " " + part;
  }
  const std::string merged = File("merged.jsonl");
  const CliResult m = Run("merge -c " + cfg + parts + " -o " + merged);
  ASSERT_EQ(m.code, 0) << m.err;
  EXPECT_EQ(SweepLines(merged), reference);
  // merge writes grid order.
  long expect = 0;
  for (const std::string& l : CompleteLines(Slurp(merged)))
    EXPECT_EQ(nlohmann::json::parse(l)["point"]["index"].get<long>(), expect++);
}

TEST_F(SweepCli, EveryLineCarriesItsCoordinatesHashesAndPlant) {
  // Plant-parameter axes (ms, ks) with the default weights: four designs, each on its own plant.
  const std::string cfg = Config("plant.toml",
                                 "[plant]\ntype = \"quarter_car\"\n[design]\ngamma = 11.0\ntau_bar = 0.026\n"
                                 "[sweep]\nms = [900.0, 1100.0]\nks = [40000.0, 45000.0]\n");
  const std::string out = File("plant.jsonl");
  ASSERT_EQ(Run("sweep -c " + cfg + " -q -o " + out).code, 0);
  const std::vector<std::string> lines = CompleteLines(Slurp(out));
  ASSERT_EQ(lines.size(), 4u);
  std::set<std::string> grid_hashes, options_hashes;
  for (const std::string& l : lines) {
    const nlohmann::json j = nlohmann::json::parse(l);
    const nlohmann::json& p = j["point"];
    const long i = p["index"].get<long>();
    // Grid order: ms outermost, then ks (then the single alpha, beta, gamma, tau_bar).
    EXPECT_DOUBLE_EQ(p["ms"].get<double>(), i / 2 ? 1100.0 : 900.0);
    EXPECT_DOUBLE_EQ(p["ks"].get<double>(), i % 2 ? 45000.0 : 40000.0);
    EXPECT_DOUBLE_EQ(p["alpha"].get<double>(), 21.0);
    EXPECT_DOUBLE_EQ(p["beta"].get<double>(), 42.0);
    EXPECT_DOUBLE_EQ(p["gamma"].get<double>(), 11.0);
    EXPECT_DOUBLE_EQ(p["tau_bar_s"].get<double>(), 0.026);
    // The plant it was designed for: A(3,1) = -ks/ms (Eq. 3).
    EXPECT_DOUBLE_EQ(j["plant"]["quarter_car"]["ms"].get<double>(), p["ms"].get<double>());
    EXPECT_NEAR(j["plant"]["A"][2][0].get<double>(), -p["ks"].get<double>() / p["ms"].get<double>(), 1e-12);
    for (const char* k : {"schema", "tausynth_version", "versions", "config_hash", "seeds", "grid_hash", "options_hash",
                          "certified", "method", "gamma", "tau_bar_s", "K", "margin", "certificate", "validation", "timing"})
      EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["schema"], "tausynth.sweep/2");
    EXPECT_TRUE(j["certified"].get<bool>()) << i;
    grid_hashes.insert(j["grid_hash"].get<std::string>());
    options_hashes.insert(j["options_hash"].get<std::string>());
  }
  EXPECT_EQ(grid_hashes.size(), 1u);
  EXPECT_EQ(options_hashes.size(), 1u);
  EXPECT_EQ(Run("check -c " + cfg + " " + out + " -q").code, 0);
}

TEST_F(SweepCli, SearchAndFixedGainModes) {
  // The largest certified tau_bar for each alpha at gamma = 11 (README: 44.05 ms at alpha = 21).
  const std::string max_tau = Config("max_tau.toml",
                                     "[plant]\ntype = \"quarter_car\"\n[sweep]\nmode = \"max_tau_bar\"\ngamma = [11.0]\n"
                                     "alpha = [21.0, 30.0]\n");
  const std::string out = File("max_tau.jsonl");
  ASSERT_EQ(Run("sweep -c " + max_tau + " --no-validate -q -o " + out).code, 0);
  const auto lines = CompleteLines(Slurp(out));
  ASSERT_EQ(lines.size(), 2u);
  double best[2] = {0, 0};
  for (const std::string& l : lines) {
    const nlohmann::json j = nlohmann::json::parse(l);
    const long i = j["point"]["index"].get<long>();
    EXPECT_FALSE(j["point"].contains("tau_bar_s")) << "tau_bar is the result, not a coordinate";
    EXPECT_EQ(j["search"]["quantity"], "tau_bar");
    ASSERT_TRUE(j["certified"].get<bool>());
    best[i] = j["search"]["best_certified"].get<double>();
    EXPECT_DOUBLE_EQ(j["tau_bar_s"].get<double>(), best[i]);  // the design at the best tau_bar
    EXPECT_GT(j["search"]["not_found_beyond"].get<double>(), best[i]);
    EXPECT_TRUE(j["timing"].contains("search_wall_s"));
  }
  EXPECT_NEAR(best[0], 0.04405, 2e-4);
  // A heavier weight on the suspension deflection costs delay robustness at the same gamma.
  EXPECT_LT(best[1], best[0]);
  EXPECT_EQ(Run("check -c " + max_tau + " " + out + " -q").code, 0);

  // Controller I by Theorem 1 with K fixed (an LMI): certified to 36.76 ms at gamma = 11, not
  // beyond 36.85 ms (README), so 10 and 26 ms are certified and 40 ms is not.
  const std::string fixed = Config("fixed.toml",
                                   "[plant]\ntype = \"quarter_car\"\n[gain]\nK = [[-3292.0, -6361.0, -10125.0, -20.0]]\n"
                                   "[design]\ngamma = 11.0\n[sweep]\nfixed_gain = true\ntau_bar = [0.010, 0.026, 0.040]\n");
  const std::string fout = File("fixed.jsonl");
  ASSERT_EQ(Run("sweep -c " + fixed + " -q -o " + fout).code, 0);
  for (const auto& [i, l] : SweepLines(fout)) {
    const nlohmann::json j = nlohmann::json::parse(l);
    EXPECT_EQ(j["method"], "fixed_gain");
    EXPECT_EQ(j["K"], nlohmann::json::parse("[[-3292.0, -6361.0, -10125.0, -20.0]]"));
    EXPECT_EQ(j["certified"].get<bool>(), i < 2) << i;
  }
  EXPECT_EQ(Run("sweep -c " + fixed + " --require-all -q -o " + File("fixed2.jsonl")).code, 1);

  // The smallest certified gamma at 26 ms (README: 8.567, not found below 8.563).
  const std::string min_gamma =
      Config("min_gamma.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nmode = \"min_gamma\"\ntau_bar = [0.026]\n");
  const std::string gout = File("min_gamma.jsonl");
  ASSERT_EQ(Run("sweep -c " + min_gamma + " --no-validate -q -o " + gout).code, 0);
  const nlohmann::json g = nlohmann::json::parse(CompleteLines(Slurp(gout)).at(0));
  EXPECT_FALSE(g["point"].contains("gamma"));
  EXPECT_EQ(g["search"]["quantity"], "gamma");
  EXPECT_NEAR(g["search"]["best_certified"].get<double>(), 8.567, 0.02);
}

TEST_F(SweepCli, ResumeRefusesAnotherSweepsFile) {
  const std::string cfg = Config("sweep.toml",
                                 "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\n[sweep]\ngamma = [9.0, 11.0]\n");
  const std::string other = Config("other.toml",
                                   "[plant]\ntype = \"quarter_car\"\nms = 900.0\n[design]\nmethod = \"brl\"\n[sweep]\ngamma = [9.0, 11.0]\n");
  const std::string out = File("sweep.jsonl");
  ASSERT_EQ(Run("sweep -c " + other + " --shard 0/2 --no-validate -q -o " + out).code, 0);
  const std::string before = Slurp(out);
  // Another plant: exit 2, file:line:key in the message, the file untouched.
  CliResult r = Run("sweep -c " + cfg + " --shard 0/2 --no-validate --resume -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(out + ":1: key 'grid_hash': the file belongs to another sweep"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out), before);
  // Other options that change a result (validation on, another seed).
  r = Run("sweep -c " + other + " --shard 0/2 --resume -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(out + ":1: key 'options_hash'"), std::string::npos) << r.err;
  r = Run("sweep -c " + other + " --shard 0/2 --no-validate --seed 7 --resume -o " + out);
  EXPECT_EQ(r.code, 2);
  // Another shard of the same sweep.
  r = Run("sweep -c " + other + " --shard 1/2 --no-validate --resume -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(out + ":1: key 'point': point 0 is not in shard 1/2"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out), before);
  // A line that is not JSON in the middle is bad input too (only the last line may be partial).
  WriteText(File("garbled.jsonl"), before + "{not json\n" + before);
  r = Run("sweep -c " + other + " --shard 0/2 --no-validate --resume -o " + File("garbled.jsonl"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(File("garbled.jsonl") + ":2: not valid JSON"), std::string::npos) << r.err;
  // The same sweep resumes (nothing left to do).
  r = Run("sweep -c " + other + " --shard 0/2 --no-validate --resume -o " + out);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Slurp(out), before);
}

TEST_F(SweepCli, BadInputIsExitTwoAndWritesNothing) {
  const std::string good = Config("good.toml",
                                  "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\n[sweep]\ngamma = [9.0, 11.0]\n");
  const std::string out = File("never_written.jsonl");
  auto bad = [&](const std::string& args, const std::string& fragment) {
    const CliResult r = Run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(fragment), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_FALSE(Exists(out)) << "output written by: " << args;
  };
  bad("sweep -c " + good + " --jobs 0 -o " + out, "--jobs");
  bad("sweep -c " + good + " --jobs -3 -o " + out, "--jobs");
  bad("sweep -c " + good + " --resume", "--resume needs -o");
  bad("sweep -c " + good + " --shard 2/2 -o " + out, "--shard");
  bad("sweep -c " + good + " --solver simplex -o " + out, "--solver");
  const std::string dup = Config("dup.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\ngamma = [9.0, 11.0, 9]\n");
  bad("sweep -c " + dup + " -o " + out, dup + ":4: key 'sweep.gamma': duplicate value 9.0");
  const std::string mixed = Config("mixed.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\n\ntau_bar = [0.01, \"26 ms\"]\n");
  bad("sweep -c " + mixed + " -o " + out, mixed + ":5: key 'sweep.tau_bar': expected a number");
  const std::string nested = Config("nested.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nalpha = [[21.0]]\n");
  bad("sweep -c " + nested + " -o " + out, nested + ":4: key 'sweep.alpha': expected a number");
  const std::string empty = Config("empty.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nks = []\n");
  bad("sweep -c " + empty + " -o " + out, empty + ":4: key 'sweep.ks': empty list");
  const std::string mass = Config("mass.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nms = [900.0, 0.0]\n");
  bad("sweep -c " + mass + " -o " + out, mass + ":4: key 'sweep.ms': must be a finite number > 0");
  const std::string mode = Config("mode.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nmode = \"max_gamma\"\n");
  bad("sweep -c " + mode + " -o " + out, mode + ":4: key 'sweep.mode': unknown mode");
  const std::string both = Config("both.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nmode = \"max_tau_bar\"\ntau_bar = [0.01]\n");
  bad("sweep -c " + both + " -o " + out, both + ":5: key 'sweep.tau_bar'");
  const std::string matrices = Config("matrices.toml", Slurp(kSrc + "/data/examples/scalar_unstable.toml") + "\n[sweep]\nks = [1.0]\n");
  bad("sweep -c " + matrices + " -o " + out, "key 'sweep.ks': plant parameter sweeps need [plant] type = \"quarter_car\"");
  const std::string nogain = Config("nogain.toml", "[plant]\ntype = \"quarter_car\"\n[sweep]\nfixed_gain = true\n");
  bad("sweep -c " + nogain + " -o " + out, nogain + ":4: key 'sweep.fixed_gain': needs the gain in [gain] K");
  // An existing file is never overwritten without --resume.
  WriteText(out, "precious\n");
  const CliResult r = Run("sweep -c " + good + " -o " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give --resume"), std::string::npos) << r.err;
  EXPECT_EQ(Slurp(out), "precious\n");
}

TEST_F(SweepCli, MergeFailsOnMissingDuplicatedAndForeignPoints) {
  const std::string cfg = Config("sweep.toml",
                                 "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\n[sweep]\ngamma = [9.0, 11.0, 15.0]\n");
  const std::string other = Config("other.toml",
                                   "[plant]\ntype = \"quarter_car\"\nks = 40000.0\n[design]\nmethod = \"brl\"\n"
                                   "[sweep]\ngamma = [9.0, 11.0, 15.0]\n");
  std::string parts[3];
  for (int s = 0; s < 3; ++s) {
    parts[s] = File("part-" + std::to_string(s) + ".jsonl");
    ASSERT_EQ(Run("sweep -c " + cfg + " --shard " + std::to_string(s) + "/3 --no-validate -q -o " + parts[s]).code, 0);
  }
  const std::string foreign = File("foreign.jsonl");
  ASSERT_EQ(Run("sweep -c " + other + " --shard 1/3 --no-validate -q -o " + foreign).code, 0);
  const std::string out = File("merged.jsonl");
  // Missing: shard 2 left out.
  CliResult r = Run("merge -c " + cfg + " " + parts[0] + " " + parts[1] + " -o " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("missing point 2 (alpha=21.0 beta=42.0 gamma=15.0 tau_bar_s=0.026)"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(out));
  // Duplicated: shard 1 twice.
  r = Run("merge -c " + cfg + " " + parts[0] + " " + parts[1] + " " + parts[2] + " " + parts[1] + " -o " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("duplicated point 1 (alpha=21.0 beta=42.0 gamma=11.0 tau_bar_s=0.026): " + parts[1] + ":1 " +
                       parts[1] + ":1"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(out));
  // Foreign: shard 1 from another config (another ks).
  r = Run("merge -c " + cfg + " " + parts[0] + " " + foreign + " " + parts[2] + " -o " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("foreign line " + foreign + ":1: from another sweep"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing point 1"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(out));
  // Foreign: made with other options.
  const std::string seeded = File("seeded.jsonl");
  ASSERT_EQ(Run("sweep -c " + cfg + " --shard 1/3 -q -o " + seeded).code, 0);  // validation on
  r = Run("merge -c " + cfg + " " + parts[0] + " " + seeded + " " + parts[2] + " " + parts[0] + " -o " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("foreign line " + seeded + ":1: made with other command-line options"), std::string::npos) << r.err;
  // All three: the whole sweep, in grid order.
  r = Run("merge -c " + cfg + " " + parts[2] + " " + parts[0] + " " + parts[1] + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(SweepLines(out).size(), 3u);
}

TEST_F(SweepCli, ProgressLinesOnStderrWhenNotATerminal) {
  const std::string cfg = Config("sweep.toml",
                                 "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\n[sweep]\ngamma = [9.0, 11.0]\n");
  const CliResult r = Run("sweep -c " + cfg + " --no-validate -o " + File("p.jsonl"));
  ASSERT_EQ(r.code, 0);
  // Plain lines (no carriage returns) with the count, the rate and the ETA.
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweep: 2/2 points (100%), 2 certified,"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("points/s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("done"), std::string::npos) << r.err;
}

}  // namespace

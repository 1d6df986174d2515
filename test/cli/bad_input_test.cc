// Bad input, table-driven, through the executable: every command, every flag that takes a value,
// every config key type. Each case must end with exit 2, a message that names the flag (or
// file:line and key) after the common "tausynth: error:" prefix, no output file, and every input
// file unchanged. A value is used as given or refused; a flag with no effect is refused.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../common/cli_run.h"
#include "../common/test_temp_dir.h"

namespace {

using tausynth::test_support::CliResult;
using tausynth::test_support::RunCli;
using tausynth::test_support::Slurp;
using tausynth::test_support::TestTempDir;
using tausynth::test_support::WriteText;

const std::string kSrc = TAUSYNTH_SOURCE_DIR;

struct BadInput {
  std::string name;      // the test's name
  std::string args;      // {qc} {design} ... are files in the test's folder (see Placeholders)
  std::string fragment;  // must appear in stderr (placeholders allowed)
  std::string toml;      // if not empty: written to {cfg}
};

std::ostream& operator<<(std::ostream& os, const BadInput& c) { return os << c.name; }

// A quarter car whose [design] asks for brl (no tau_bar to search).
const char* kBrlConfig = "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"brl\"\ngamma = 11.0\ntau_bar = 0.026\n";

std::string Replace(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [k, v] : vars)
    for (size_t p; (p = s.find(k)) != std::string::npos;) s.replace(p, k.size(), v);
  return s;
}

// The files of a folder (recursively) and their bytes.
std::map<std::string, std::string> Snapshot(const std::string& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) m[e.path().string()] = Slurp(e.path().string());
  return m;
}

// A design file (brl: fast) and another command's result, made once per process.
const std::string& DesignText() {
  static const std::string text = [] {
    const std::string dir = std::filesystem::temp_directory_path() / ("tausynth_bad_input_design_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string out = dir + "/d.json";
    const int st = std::system((std::string(TAUSYNTH_BINARY) + " design -q --method brl -c " + kSrc +
                                "/data/quarter_car.toml -o " + out + " >/dev/null 2>&1").c_str());
    EXPECT_EQ(WEXITSTATUS(st), 0);
    std::string t = Slurp(out);
    std::filesystem::remove_all(dir);
    return t;
  }();
  return text;
}

// Another command's result (check takes designs, search results and sweeps, not an analysis).
const std::string& AnalyzeText() {
  static const std::string text = [] {
    const std::string dir = std::filesystem::temp_directory_path() / ("tausynth_bad_input_analyze_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string out = dir + "/s.json";
    const int st = std::system((std::string(TAUSYNTH_BINARY) + " analyze -q -c " + kSrc +
                                "/data/quarter_car.toml -o " + out + " >/dev/null 2>&1").c_str());
    EXPECT_EQ(WEXITSTATUS(st), 0);
    std::string t = Slurp(out);
    std::filesystem::remove_all(dir);
    return t;
  }();
  return text;
}

// A design file with one field replaced (as raw JSON text).
std::string EditedDesign(const std::string& key, const std::string& raw_value) {
  nlohmann::json d = nlohmann::json::parse(DesignText());
  d[key] = nlohmann::json::parse(raw_value);
  return d.dump(1);
}

class BadInputCli : public ::testing::TestWithParam<BadInput> {
 protected:
  // Inputs in the test's folder, so that the check "no input changed" covers every one.
  std::map<std::string, std::string> Placeholders() const {
    const std::string d = dir_.path();
    std::map<std::string, std::string> v = {
        {"{dir}", d},
        {"{qc}", d + "/qc.toml"},
        {"{brl}", d + "/brl.toml"},
        {"{sweepcfg}", d + "/sweep.toml"},
        {"{design}", d + "/design.json"},
        {"{lines}", d + "/two_designs.jsonl"},
        {"{analysis}", d + "/analysis.json"},
        {"{profile}", d + "/profile.csv"},
        {"{cfg}", d + "/cfg.toml"},
        {"{out}", d + "/out.json"},
        {"{csv}", d + "/out.csv"},
        {"{junit}", d + "/report.xml"},
    };
    for (const char* k : {"tau_string", "gamma_string", "gamma_negative", "method_foo", "overflow", "K_string"})
      v[std::string("{design_") + k + "}"] = d + "/design_" + k + ".json";
    return v;
  }
  void WriteInputs(const BadInput& c) const {
    const auto v = Placeholders();
    WriteText(v.at("{qc}"), Slurp(kSrc + "/data/quarter_car.toml"));
    WriteText(v.at("{brl}"), kBrlConfig);
    WriteText(v.at("{sweepcfg}"), Slurp(kSrc + "/data/examples/sweep.toml"));
    WriteText(v.at("{profile}"), "distance_m,elevation_m\n0,0\n0.5,0.001\n1,0.002\n1.5,0.0\n2,-0.001\n");
    if (!c.toml.empty()) WriteText(v.at("{cfg}"), c.toml);
    const bool design = c.args.find("{design") != std::string::npos || c.args.find("{lines}") != std::string::npos;
    if (design) {
      WriteText(v.at("{design}"), DesignText());
      const std::string line = nlohmann::json::parse(DesignText()).dump();
      WriteText(v.at("{lines}"), line + "\n" + line + "\n");
      WriteText(v.at("{design_tau_string}"), EditedDesign("tau_bar_s", "\"0.026\""));
      WriteText(v.at("{design_gamma_string}"), EditedDesign("gamma", "\"11\""));
      WriteText(v.at("{design_gamma_negative}"), EditedDesign("gamma", "-11"));
      WriteText(v.at("{design_method_foo}"), EditedDesign("method", "\"foo\""));
      WriteText(v.at("{design_K_string}"), EditedDesign("K", "[[\"a\", 1, 2, 3]]"));
      // An entry beyond a double: the JSON text itself, not a parsed value.
      std::string t = EditedDesign("K", "[[123456789, 1, 2, 3]]");
      t.replace(t.find("123456789"), 9, "1e999");
      WriteText(v.at("{design_overflow}"), t);
    }
    if (c.args.find("{analysis}") != std::string::npos) WriteText(v.at("{analysis}"), AnalyzeText());
  }
  TestTempDir dir_;
};

TEST_P(BadInputCli, ExitTwoNamesTheFlagWritesNothingChangesNothing) {
  const BadInput& c = GetParam();
  WriteInputs(c);
  const auto vars = Placeholders();
  const auto before = Snapshot(dir_.path());
  const std::string args = Replace(c.args, vars);
  const CliResult r = RunCli(dir_, args);
  EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
  EXPECT_EQ(r.err.rfind("tausynth: error: ", 0), 0u) << "stderr: " << r.err;
  const std::string fragment = Replace(c.fragment, vars);
  EXPECT_NE(r.err.find(fragment), std::string::npos) << "expected '" << fragment << "' in stderr: " << r.err;
  EXPECT_EQ(r.err.find("internal"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 2000u) << "an overlong message: " << r.err;
  // No output written, and every input as it was.
  auto after = Snapshot(dir_.path());
  after.erase(dir_.File("cli_stdout"));
  after.erase(dir_.File("cli_stderr"));
  for (const auto& [path, bytes] : after) {
    auto it = before.find(path);
    EXPECT_TRUE(it != before.end()) << "output left behind: " << path;
    if (it != before.end()) EXPECT_TRUE(it->second == bytes) << "input changed: " << path;
  }
  EXPECT_EQ(after.size(), before.size());
}

const std::vector<BadInput> kCases = {
    // CLI11's own errors, in the common form.
    {"UnknownFlag", "analyze -c {qc} --bogus -o {out}", "tausynth: error: The following argument was not expected: --bogus"},
    {"MissingValue", "analyze -c {qc} --certify --gamma", "tausynth: error: --gamma"},
    {"IntegerNotANumber", "analyze -c {qc} --points abc -o {out}", "--points"},
    {"NoCommand", "", "A subcommand is required"},
    {"UnknownCommand", "desing -c {qc}", "desing"},
    // analyze.
    {"AnalyzeGammaWithoutCertify", "analyze -c {qc} --gamma 11 -o {out}", "--gamma: has no effect without --certify"},
    {"AnalyzeTauBarWithoutCertify", "analyze -c {qc} --tau-bar 0.02 -o {out}", "--tau-bar: has no effect without --certify"},
    {"AnalyzeMethodWithoutCertify", "analyze -c {qc} --method bessel_legendre -o {out}", "--method: has no effect without --certify"},
    {"AnalyzeNegativeGamma", "analyze -c {qc} --certify --gamma -1 -o {out}", "--gamma: must be a finite number in (0, 1e+12]"},
    {"AnalyzeNegativeTauBar", "analyze -c {qc} --certify --tau-bar -0.01 -o {out}", "--tau-bar: must be a delay > 0 s"},
    {"AnalyzeZeroTauBar", "analyze -c {qc} --certify --tau-bar 0 -o {out}", "--tau-bar: must be a delay > 0 s"},
    {"AnalyzeUnknownMethod", "analyze -c {qc} --certify --method foo -o {out}", "--method: expected theorem1 or bessel_legendre"},
    {"AnalyzeOrderWithTheorem1", "analyze -c {qc} --certify --order 2 -o {out}", "--order: has no effect with method theorem1"},
    {"AnalyzeZeroPoints", "analyze -c {qc} --points 0 -o {out}", "--points: must be an integer in [1, 10000], got 0"},
    {"AnalyzePointsWithTau", "analyze -c {qc} --tau 0.01 --points 5 -o {out}", "--points: has no effect with --tau"},
    {"AnalyzeNegativeTauMax", "analyze -c {qc} --tau-max -1 -o {out}", "--tau-max: must be a delay > 0 s"},
    {"AnalyzeNegativeTau", "analyze -c {qc} --tau 0.01,-0.02 -o {out}", "--tau: delays must be finite and >= 0"},
    {"AnalyzeEmptyGainEntry", "analyze -c {qc} --gain 1,,2,3,4 -o {out}", "--gain: entry 2 of row 1 is empty"},
    {"AnalyzeTrailingComma", "analyze -c {qc} --gain 1,2,3,4, -o {out}", "--gain: entry 5 of row 1 is empty"},
    {"AnalyzeGainNotANumber", "analyze -c {qc} --gain abc -o {out}", "--gain: 'abc' is not a number"},
    {"AnalyzeGainWrongShape", "analyze -c {qc} --gain 1,2,3 -o {out}", "the gain must be m x n = 1x4"},
    {"AnalyzeGainAndGainFile", "analyze -c {qc} --gain 1,2,3,4 --gain-file {design} -o {out}", "--gain and --gain-file: give one of them"},
    {"AnalyzeGainFileDirectory", "analyze -c {qc} --gain-file {dir} -o {out}", "{dir}: is a directory"},
    {"AnalyzeGainFileJsonLines", "analyze -c {qc} --gain-file {lines} -o {out}", "holds several JSON documents"},
    {"AnalyzeGainFileMissing", "analyze -c {qc} --gain-file {dir}/none.json -o {out}", "{dir}/none.json: cannot open"},
    {"AnalyzeConfigDirectory", "analyze -c {dir} -o {out}", "{dir}: is a directory, not a TOML config"},
    {"AnalyzeOutputIsTheConfig", "analyze -c {qc} -o {qc}", "-o {qc}: is an input of this command"},
    {"AnalyzeOutputFolderMissing", "analyze -c {qc} -o {dir}/no_such_folder/x.json", "the folder {dir}/no_such_folder does not exist"},
    {"AnalyzeOutputIsADirectory", "analyze -c {qc} -o {dir}", "-o {dir}: is a directory"},
    // simulate.
    {"SimulateZeroDt", "simulate -c {qc} --dt 0 -o {csv}", "--dt: must be in (0, 0.1] s, got 0"},
    {"SimulateNegativeDt", "simulate -c {qc} --dt -0.001 -o {csv}", "--dt: must be in (0, 0.1] s, got -0.001"},
    {"SimulateTinyDtMemory", "simulate -c {qc} --road bump --dt 1e-9 -o {csv}", "GB (more than the"},
    {"SimulateZeroTEnd", "simulate -c {qc} --t-end 0 -o {csv}", "--t-end: must be a finite number > 0 s"},
    {"SimulateZeroStride", "simulate -c {qc} --stride 0 -o {csv}", "--stride: must be an integer"},
    {"SimulateSeedOnABump", "simulate -c {qc} --road bump --seed 3 -o {csv}", "--seed: has no effect on a bump road"},
    {"SimulateNegativeSeed", "simulate -c {qc} --seed -4 -o {csv}", "--seed: must be an integer"},
    {"SimulateGainWithOpenLoop", "simulate -c {qc} --open-loop --gain 1,2,3,4 -o {csv}", "--gain: has no effect with --open-loop"},
    {"SimulateNegativeTau", "simulate -c {qc} --tau -0.01 -o {csv}", "--tau: must be a delay >= 0 s"},
    {"SimulateUnknownRoad", "simulate -c {qc} --road cobbles -o {csv}", "--road: unknown road type 'cobbles'"},
    {"SimulateOutputIsTheConfig", "simulate -c {qc} -o {qc}", "-o {qc}: is an input"},
    // rms.
    {"RmsZeroRuns", "rms -c {qc} --method monte_carlo --runs 0 -o {out}", "--runs: must be an integer in [1, 1000000], got 0"},
    {"RmsNegativeRuns", "rms -c {qc} --method monte_carlo --runs -3 -o {out}", "--runs: must be an integer in [1, 1000000], got -3"},
    {"RmsRunsWithExact", "rms -c {qc} --method exact --runs 10 -o {out}", "--runs: has no effect with --method exact"},
    {"RmsSeedWithExact", "rms -c {qc} --seed 2 -o {out}", "--seed: has no effect with --method exact"},
    {"RmsDtWithExact", "rms -c {qc} --dt 0.001 -o {out}", "--dt: has no effect with --method exact"},
    {"RmsThreadsWithExact", "rms -c {qc} --threads 2 -o {out}", "--threads: has no effect with --method exact"},
    {"RmsUnknownMethod", "rms -c {qc} --method foo -o {out}", "--method: expected exact or monte_carlo, got 'foo'"},
    {"RmsNegativeThreads", "rms -c {qc} --method monte_carlo --threads -1 -o {out}", "--threads: must be an integer"},
    {"RmsZeroDt", "rms -c {qc} --method monte_carlo --dt 0 -o {out}", "--dt: must be in (0, 0.1] s"},
    {"RmsNegativeTau", "rms -c {qc} --tau 0,-1 -o {out}", "--tau: delays must be finite and >= 0"},
    // tables.
    {"TablesZeroHorizon", "tables -c {qc} --method exact_finite --horizon 0 -o {out}", "--horizon: must be a finite number > 0 s"},
    {"TablesHorizonWithoutExactFinite", "tables -c {qc} --horizon 5 -o {out}", "--horizon: has no effect without --method exact_finite"},
    {"TablesNegativeTolerance", "tables -c {qc} --tolerance -1 -o {out}", "--tolerance: must be a finite number >= 0"},
    {"TablesRunsWithoutMonteCarlo", "tables -c {qc} --runs 10 -o {out}", "--runs: has no effect without --method monte_carlo"},
    {"TablesZeroRuns", "tables -c {qc} --method monte_carlo --runs 0 -o {out}", "--runs: must be an integer"},
    {"TablesUnknownMethod", "tables -c {qc} --method foo -o {out}", "--method: expected exact, exact_finite or monte_carlo"},
    {"TablesMissingPrinted", "tables -c {qc} --printed {dir}/none.csv -o {out}", "{dir}/none.csv"},
    // design.
    {"DesignNegativeGamma", "design -c {qc} --gamma -11 -o {out}", "--gamma: must be a finite number in (0, 1e+12]"},
    {"DesignZeroGamma", "design -c {qc} --gamma 0 -o {out}", "--gamma: must be a finite number in (0, 1e+12]"},
    {"DesignNegativeTauBar", "design -c {qc} --tau-bar -0.01 -o {out}", "--tau-bar: must be a delay > 0 s, got -0.01"},
    {"DesignZeroTauBarTheorem1", "design -c {qc} --tau-bar 0 -o {out}", "--tau-bar: theorem1 needs tau_bar > 0 s; use --method brl for no delay"},
    {"DesignHugeTauBar", "design -c {qc} --tau-bar 1e300 -o {out}", "--tau-bar: delays are in seconds, at most 10 s; 1e+300 s"},
    {"DesignBrlWithADelay", "design -c {qc} --method brl --tau-bar 0.026 -o {out}", "--tau-bar: method brl is delay-free"},
    {"DesignUnknownMethod", "design -c {qc} --method foo -o {out}", "--method: expected theorem1, brl or bessel_legendre, got 'foo'"},
    {"DesignNegativeMaxIter", "design -c {qc} --max-iter -5 -o {out}", "--max-iter: must be an integer in [1, 1000000], got -5"},
    {"DesignZeroMaxIter", "design -c {qc} --max-iter 0 -o {out}", "--max-iter: must be an integer in [1, 1000000], got 0"},
    {"DesignNegativeRandomStarts", "design -c {qc} --random-starts -1 -o {out}", "--random-starts: must be an integer"},
    {"DesignNegativeTimeLimit", "design -c {qc} --time-limit -1 -o {out}", "--time-limit: must be a finite number >= 0"},
    {"DesignUnknownSolver", "design -c {qc} --solver foo -o {out}", "--solver: expected auto or one of barrier, ipopt, csdp, dsdp, sdpa, got 'foo'"},
    {"DesignPrintLevelWithBarrier", "design -c {qc} --ipopt-print-level 5 -o {out}", "--ipopt-print-level: has no effect without --solver ipopt"},
    {"DesignPrintLevelOutOfRange", "design -c {qc} --solver ipopt --ipopt-print-level 13 -o {out}", "--ipopt-print-level: must be an integer in [0, 12]"},
    {"DesignOrderWithTheorem1", "design -c {qc} --order 2 -o {out}", "--order: has no effect with method theorem1"},
    {"DesignNegativePieces", "design -c {qc} --method bessel_legendre --pieces -1 -o {out}", "--pieces: must be an integer in [0, 64]"},
    {"DesignNegativeMinMargin", "design -c {qc} --min-margin -1e-6 -o {out}", "--min-margin: must be a finite number >= 0"},
    {"DesignGammaWithMinGamma", "design -c {qc} --min-gamma --gamma 5 -o {out}", "--gamma: has no effect with --min-gamma"},
    {"DesignNegativeSeed", "design -c {qc} --seed -3 -o {out}", "--seed: must be a whole number in [0, 2^64), got '-3'"},
    {"DesignOutputIsTheConfig", "design -c {qc} -o {qc}", "-o {qc}: is an input of this command"},
    {"DesignOutputDash", "design -c {qc} -o -", "-o -: give a file name; leave -o out to write to stdout"},
    {"DesignMemoryLimitZero", "design -c {qc} --memory-limit 0 -o {out}", "--memory-limit: expected GB > 0"},
    {"DesignMemoryLimitTooSmall", "design -c {qc} --memory-limit 1e-6 -o {out}",
     "more than the 1e-06 GB memory limit; raise it (tausynth: --memory-limit GB)"},
    {"SearchMemoryLimitTooSmall", "search -c {qc} --max-tau-bar --gamma 11 --memory-limit 1e-6 -o {out}",
     "more than the 1e-06 GB memory limit"},
    // search.
    {"SearchNegativeTauBar", "search -c {qc} --min-gamma --tau-bar -0.01 -o {out}", "--tau-bar: must be a delay >= 0 s, got -0.01"},
    {"SearchZeroGamma", "search -c {qc} --max-tau-bar --gamma 0 -o {out}", "--gamma: must be a finite number in (0, 1e+12]"},
    {"SearchNegativeGamma", "search -c {qc} --max-tau-bar --gamma -1 -o {out}", "--gamma: must be a finite number in (0, 1e+12]"},
    {"SearchNegativeTauBarMax", "search -c {qc} --frontier --tau-bar-max -1 -o {out}", "--tau-bar-max: must be a delay > 0 s, got -1"},
    {"SearchZeroTauBarMax", "search -c {qc} --frontier --tau-bar-max 0 -o {out}", "--tau-bar-max: must be a delay > 0 s, got 0"},
    {"SearchGainWithoutFixedGain", "search -c {qc} --max-tau-bar --gain abc -o {out}", "--gain: has no effect without --fixed-gain"},
    {"SearchGainFileWithoutFixedGain", "search -c {qc} --max-tau-bar --gain-file {dir}/none.json -o {out}", "--gain-file: has no effect without --fixed-gain"},
    {"SearchCsvWithoutFrontier", "search -c {qc} --max-tau-bar --csv {csv} -o {out}", "--csv: has no effect with --max-tau-bar"},
    {"SearchGammaWithMinGamma", "search -c {qc} --min-gamma --gamma 11 -o {out}", "--gamma: has no effect with --min-gamma"},
    {"SearchTauBarWithMaxTauBar", "search -c {qc} --max-tau-bar --tau-bar 0.01 -o {out}", "--tau-bar: has no effect with --max-tau-bar"},
    {"SearchPointsWithMinGamma", "search -c {qc} --min-gamma --points 5 -o {out}", "--points: has no effect with --min-gamma"},
    {"SearchZeroTol", "search -c {qc} --max-tau-bar --tol 0 -o {out}", "--tol: must be in (0, 1] s, got 0"},
    {"SearchNegativeRelTol", "search -c {qc} --min-gamma --rel-tol -1 -o {out}", "--rel-tol: must be in (0, 1], got -1"},
    {"SearchOnePoint", "search -c {qc} --frontier --points 1 -o {out}", "--points: must be an integer in [2, 1000], got 1"},
    {"SearchTwoModes", "search -c {qc} --max-tau-bar --min-gamma -o {out}", "give exactly one of --max-tau-bar, --min-gamma, --frontier"},
    {"SearchBrlConfig", "search -c {brl} --max-tau-bar -o {out}", "{brl}:4: key 'design.method': search --max-tau-bar searches with theorem1 or bessel_legendre"},
    {"SearchUnknownAlgorithm", "search -c {qc} --max-tau-bar --algorithm foo -o {out}", "--algorithm: expected nlopt or bisection, got 'foo'"},
    {"SearchCsvIsTheConfig", "search -c {qc} --frontier --csv {qc} -o {out}", "--csv {qc}: is an input"},
    {"SearchOutputFolderMissing", "search -c {qc} --max-tau-bar -o {dir}/no_such_folder/x.json", "-o {dir}/no_such_folder/x.json: the folder"},
    {"SearchOutputAndCsvTheSame", "search -c {qc} --frontier --csv {out} -o {out}", "-o and --csv: both name"},
    // check.
    {"CheckNegativeMinMargin", "check {design} --min-margin -1 -o {out}", "--min-margin: must be a finite number >= 0"},
    {"CheckNegativeEps", "check {design} --eps -1 -o {out}", "--eps: must be in (0, 0.1], got -1"},
    {"CheckZeroEps", "check {design} --eps 0 -o {out}", "--eps: must be in (0, 0.1], got 0"},
    {"CheckDropWithoutBaseline", "check {design} --max-margin-drop 0.1 -o {out}", "--max-margin-drop: has no effect without --baseline"},
    {"CheckOutputIsTheDesign", "check {design} -o {design}", "-o {design}: is an input"},
    {"CheckJunitFolderMissing", "check {design} --junit {dir}/no_such_folder/r.xml", "--junit {dir}/no_such_folder/r.xml: the folder"},
    {"CheckOutputAndJunitTheSame", "check {design} -o {out} --junit {out}", "-o and --junit: both name"},
    {"CheckAnAnalysis", "check {analysis} -o {out}", "{analysis}: key 'schema': is a `tausynth analyze` result"},
    {"CheckTauBarAString", "check {design_tau_string} -o {out}", "{design_tau_string}: key 'tau_bar_s': must be a number (s), got \"0.026\""},
    {"CheckGammaAString", "check {design_gamma_string} -o {out}", "{design_gamma_string}: key 'gamma': must be a number, got \"11\""},
    {"CheckNegativeGamma", "check {design_gamma_negative} -o {out}", "key 'gamma': must be a finite number > 0, got -11"},
    {"CheckUnknownMethod", "check {design_method_foo} -o {out}", "key 'method': 'foo' is not a method"},
    {"CheckOverflowingEntry", "check {design_overflow} -o {out}", "number overflow"},
    {"CheckGainEntryAString", "check {design_K_string} -o {out}", "key 'K': K: non-numeric entry"},
    {"CheckMissingFile", "check {dir}/none.json -o {out}", "{dir}/none.json: cannot open"},
    {"CheckADirectory", "check {dir} -o {out}", "{dir}: is a directory"},
    // road.
    {"RoadGenerateIsoAndSg0", "road generate --iso C --Sg0 1 -o {csv}", "--Sg0: has no effect with --iso"},
    {"RoadGenerateJson", "road generate --json", "--json"},
    {"RoadGenerateConfig", "road generate -c {qc} -o {csv}", "-c"},
    {"RoadGenerateV0WithoutTime", "road generate --v0 10 -o {csv}", "--v0: has no effect without --time"},
    {"RoadGenerateLengthWithTime", "road generate --time --length 10 -o {csv}", "--length: has no effect with --time"},
    {"RoadGenerateZeroDt", "road generate --time --dt 0 -o {csv}", "--dt: must be a finite number > 0 s"},
    {"RoadGenerateZeroDx", "road generate --dx 0 -o {csv}", "--dx: must be a finite number > 0 m"},
    {"RoadGenerateTooManySamples", "road generate --length 1e9 --dx 1e-3 -o {csv}", "samples (at most 1e8)"},
    {"RoadGenerateNegativeSg0", "road generate --Sg0 -1 -o {csv}", "--Sg0: must be a finite number > 0 m^3"},
    {"RoadGenerateUnknownIso", "road generate --iso Z -o {csv}", "--iso: expected a class A-H, got 'Z'"},
    {"RoadGenerateNegativeSeed", "road generate --seed -1 -o {csv}", "--seed: must be a whole number"},
    {"RoadGenerateZeroNf", "road generate --time --Nf 0 -o {csv}", "--Nf: must be an integer"},
    {"RoadFitTinySegment", "road fit {profile} --segment 0.01 -o {out}", "--segment"},
    {"RoadFitNegativeSegment", "road fit {profile} --segment -5 -o {out}", "--segment: must be a finite number > 0 m"},
    {"RoadFitUnknownLoss", "road fit {profile} --loss foo -o {out}", "--loss: expected huber, cauchy or none"},
    {"RoadFitBandOneValue", "road fit {profile} --band 1 -o {out}", "--band: expected LO,HI"},
    {"RoadFitUnknownColumns", "road fit {profile} --columns foo -o {out}", "--columns: expected auto, distance or time"},
    {"RoadFitNegativeV0", "road fit {profile} --v0 -1 -o {out}", "--v0: must be a finite number > 0 m/s"},
    {"RoadFitOutputIsTheProfile", "road fit {profile} -o {profile}", "-o {profile}: is an input"},
    {"RoadFitMissingProfile", "road fit {dir}/none.csv -o {out}", "{dir}/none.csv"},
    {"RoadFitNoDespikeWithoutLoss", "road fit {profile} --loss none --no-despike -o {out}", "--no-despike: has no effect with --loss none"},
    // sweep, merge, reproduce.
    {"SweepOutputFolderMissing", "sweep -c {sweepcfg} -o {dir}/no_such_folder/x.jsonl", "-o {dir}/no_such_folder/x.jsonl: the folder"},
    {"SweepOutputIsADirectory", "sweep -c {sweepcfg} -o {dir}", "-o {dir}: is a directory"},
    {"SweepOutputIsTheConfig", "sweep -c {sweepcfg} -o {sweepcfg}", "is an input of this command"},
    {"SweepJsonWithoutOutput", "sweep -c {sweepcfg} --json", "--json: has no effect without -o"},
    {"SweepZeroJobs", "sweep -c {sweepcfg} --jobs 0 -o {out}", "--jobs"},
    {"SweepBadShard", "sweep -c {sweepcfg} --shard 3/2 -o {out}", "--shard: expected I/N with 0 <= I < N"},
    {"SweepJobsWithDryRun", "sweep -c {sweepcfg} --dry-run --jobs 2", "--jobs: has no effect with --dry-run"},
    {"SweepOrderWithTheorem1", "sweep -c {sweepcfg} --order 2 -o {out}", "--order: has no effect with method"},
    {"MergeOutputIsAShard", "merge -c {sweepcfg} {lines} -o {lines}", "-o {lines}: is an input"},
    {"MergeWithoutConfig", "merge {lines} -o {out}", "--config is required"},
    {"ReproduceZeroRuns", "reproduce -q --out {dir}/rep --runs 0", "--runs: must be an integer in [1, 1000000], got 0"},
    {"ReproduceParentMissing", "reproduce -q --out {dir}/no_such_folder/rep", "--out {dir}/no_such_folder/rep: its parent folder"},
    {"ReproduceOnePoint", "reproduce -q --out {dir}/rep --frontier-points 1", "--frontier-points: must be an integer in [2, 1000]"},
    {"ReproducePointsWithSkipSearch", "reproduce -q --out {dir}/rep --skip-search --frontier-points 5", "--frontier-points: has no effect with --skip-search"},
    {"ReproduceJson", "reproduce -q --out {dir}/rep --json", "--json"},
    // Config keys of every type: file:line and the full key.
    {"KeyNumberIsAString", "analyze -c {cfg} --gain 1,2,3,4 -o {out}", "{cfg}:3: key 'plant.ms': expected a number, got a string",
     "[plant]\ntype = \"quarter_car\"\nms = \"heavy\"\n"},
    {"KeyStringIsANumber", "design -c {cfg} -o {out}", "{cfg}:4: key 'design.method': expected a string",
     "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = 3\n"},
    {"KeyIntegerIsAFloat", "design -c {cfg} -o {out}", "{cfg}:5: key 'design.order': expected an integer",
     "[plant]\ntype = \"quarter_car\"\n[design]\nmethod = \"bessel_legendre\"\norder = 2.5\n"},
    {"KeyBooleanIsAString", "sweep -c {cfg} -o {out}", "{cfg}:5: key 'sweep.fixed_gain': expected true or false",
     "[plant]\ntype = \"quarter_car\"\n[sweep]\ngamma = [9.0, 11.0]\nfixed_gain = \"yes\"\n"},
    {"KeyMatrixRowsUnequal", "analyze -c {cfg} -o {out}", "key 'gain.K'",
     "[plant]\ntype = \"quarter_car\"\n[gain]\nK = [[1.0, 2.0], [3.0]]\n"},
    {"KeyListDuplicate", "sweep -c {cfg} -o {out}", "{cfg}:4: key 'sweep.gamma': duplicate value 11",
     "[plant]\ntype = \"quarter_car\"\n[sweep]\ngamma = [11.0, 11.0]\n"},
    {"KeyNegativeGamma", "design -c {cfg} -o {out}", "{cfg}:4: key 'design.gamma': must be a finite number in (0, 1e+12]",
     "[plant]\ntype = \"quarter_car\"\n[design]\ngamma = -1.0\n"},
    {"KeyHugeTauBar", "design -c {cfg} -o {out}", "{cfg}:4: key 'design.tau_bar': is in seconds, at most 10; 1e+300 s",
     "[plant]\ntype = \"quarter_car\"\n[design]\ntau_bar = 1e300\n"},
    {"KeyNegativeMinMargin", "design -c {cfg} -o {out}", "{cfg}:4: key 'design.min_margin': must be a certificate margin >= 0",
     "[plant]\ntype = \"quarter_car\"\n[design]\nmin_margin = -1.0\n"},
    {"KeyMinMarginInSearch", "search -c {cfg} --max-tau-bar -o {out}", "{cfg}:4: key 'design.min_margin': is used by `design` only",
     "[plant]\ntype = \"quarter_car\"\n[design]\nmin_margin = 1e-6\n"},
    {"KeyMinMarginInSweep", "sweep -c {cfg} -o {out}", "{cfg}:4: key 'design.min_margin': is used by `design` only",
     "[plant]\ntype = \"quarter_car\"\n[design]\nmin_margin = 1e-6\n[sweep]\ngamma = [11.0]\n"},
    {"KeyZeroTauBarForTheorem1", "design -c {cfg} -o {out}", "{cfg}:4: key 'design.tau_bar': theorem1 needs tau_bar > 0 s",
     "[plant]\ntype = \"quarter_car\"\n[design]\ntau_bar = 0.0\n"},
    {"KeyZeroDt", "simulate -c {cfg} --gain 1,2,3,4 -o {csv}", "{cfg}:4: key 'simulation.dt': must be in (0, 0.1] s",
     "[plant]\ntype = \"quarter_car\"\n[simulation]\ndt = 0.0\n"},
    {"KeyNegativeSeed", "simulate -c {cfg} --gain 1,2,3,4 -o {csv}", "{cfg}:4: key 'simulation.seed': must be >= 0",
     "[plant]\ntype = \"quarter_car\"\n[simulation]\nseed = -1\n"},
    {"KeyZeroRuns", "rms -c {cfg} --gain 1,2,3,4 -o {out}", "{cfg}:4: key 'simulation.runs': must be >= 1",
     "[plant]\ntype = \"quarter_car\"\n[simulation]\nruns = 0\n"},
    {"KeyZeroHarmonics", "rms -c {cfg} --gain 1,2,3,4 -o {out}", "{cfg}:5: key 'road.Nf'",
     "[plant]\ntype = \"quarter_car\"\n[road]\ntype = \"random\"\nNf = 0\n"},
    {"KeyZeroWeight", "design -c {cfg} -o {out}", "{cfg}:4: key 'weights.alpha': must be > 0",
     "[plant]\ntype = \"quarter_car\"\n[weights]\nalpha = 0.0\n"},
    {"KeyUnknown", "design -c {cfg} -o {out}", "{cfg}:4: key 'design.gama': unknown key",
     "[plant]\ntype = \"quarter_car\"\n[design]\ngama = 11.0\n"},
    {"KeyUnknownSection", "design -c {cfg} -o {out}", "{cfg}:3: key 'foo': unknown section",
     "[plant]\ntype = \"quarter_car\"\n[foo]\nx = 1\n"},
    {"KeyTomlSyntax", "design -c {cfg} -o {out}", "{cfg}:3: TOML syntax error",
     "[plant]\ntype = \"quarter_car\"\nms = = 3\n"},
    {"KeyMatrixShape", "analyze -c {cfg} --gain 1,2 -o {out}", "{cfg}:4: key 'plant.B2'",
     "[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [0.0, 0.0]]\nB2 = [[0.0], [1.0], [1.0]]\n"},
    {"KeyMissingPlantType", "design -c {cfg} -o {out}", "{cfg}:1: key 'plant.type': missing required key", "[plant]\nms = 300.0\n"},
    {"KeyMisspeltRequired", "analyze -c {cfg} --gain 1,2 -o {out}",
     "{cfg}:1: key 'plant.B2': missing required key; line 4 has 'B_2': a misspelling of 'B2'?",
     "[plant]\ntype = \"matrices\"\nA = [[0.0, 1.0], [0.0, 0.0]]\nB_2 = [[0.0], [1.0]]\n"},
    {"KeyUnknownRoadType", "rms -c {cfg} --gain 1,2,3,4 -o {out}", "{cfg}:4: key 'road.type': unknown road type",
     "[plant]\ntype = \"quarter_car\"\n[road]\ntype = \"gravel\"\n"},
    {"KeyNonFiniteNumber", "design -c {cfg} -o {out}", "{cfg}:3: key 'plant.ks': expected a finite number, got inf",
     "[plant]\ntype = \"quarter_car\"\nks = inf\n"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadInputCli, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadInput>& i) { return i.param.name; });

// The table covers the minimum: at least 60 cases.
TEST(BadInputTable, HasAtLeastSixtyCases) { EXPECT_GE(kCases.size(), 60u); }

}  // namespace

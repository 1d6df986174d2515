#pragma once
// `tausynth design --method brl --min-gamma` on a config, run as a user would (the executable,
// its JSON on stdout), for the tests of the example plants: does a file design and certify.

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace tausynth::test_support {

struct BrlMinGammaRun {
  int code = -1;
  bool certified = false;
  double gamma = 0.0;
  double certificate_margin = 0.0;  ///< certificate_margin.scaled
  std::string backend;              ///< solver.backend: the backend that ran
};

/// The delay-free minimal γ of `config` (without the simulator's validation, which is not what
/// these tests check), run in the test's own folder.
inline BrlMinGammaRun RunBrlMinGamma(const TestTempDir& dir, const std::string& config) {
  const CliResult r = RunCli(dir, "design -c " + config + " --method brl --min-gamma --no-validate --json -q");
  BrlMinGammaRun run;
  run.code = r.code;
  if (r.code != 0 && r.code != 1) {
    ADD_FAILURE() << "design exited with " << r.code << ": " << r.err;
    return run;
  }
  const nlohmann::json j = nlohmann::json::parse(r.out);
  run.certified = j.at("certified").get<bool>();
  run.gamma = j.at("gamma").get<double>();
  run.certificate_margin = j.at("certificate_margin").at("scaled").get<double>();
  run.backend = j.at("solver").at("backend").get<std::string>();
  return run;
}

}  // namespace tausynth::test_support

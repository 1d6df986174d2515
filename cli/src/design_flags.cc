// The solver flags and the text of designs (design_flags.h).

#include "design_flags.h"

#include <cmath>
#include <cstdio>

#include <CLI/CLI.hpp>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/method_rules.h"
#include "tausynth/contract/output.h"

namespace tausynth::cli {

void CheckSolverFlags(const SolverSettings& f, const GivenFlags& given, const std::string& method) {
  // Ranges first, each named by its flag (synth's own messages name its internal fields).
  if (given("--max-iter")) CheckIntRange(f.max_iterations, 1, 1000000, "--max-iter");
  if (given("--random-starts")) CheckIntRange(f.random_starts, 0, 1000, "--random-starts");
  if (given("--ipopt-print-level")) CheckIntRange(f.print_level, 0, 12, "--ipopt-print-level");
  if (given("--time-limit")) CheckNonNegative(f.time_limit_s, "--time-limit", "s (0 = none)");
  if (given("--memory-limit") && !(*f.memory_limit_gb > 0.0 && std::isfinite(*f.memory_limit_gb)))
    throw UsageError("--memory-limit: expected GB > 0, got " + std::to_string(*f.memory_limit_gb));
  if (given("--order")) CheckIntRange(f.order, 0, 12, "--order");
  if (given("--pieces")) CheckIntRange(f.pieces, 0, 64, "--pieces");
  if (given("--solver") && f.solver != "auto") ParseSolver(f.solver);
  // Flags that would change nothing.
  given.RefuseUnless(f.solver == "ipopt", {"--ipopt-print-level"},
                     "without --solver ipopt (the barrier and the SDP solvers print nothing)");
  given.RefuseUnless(FindMethodInfo(method) && FindMethodInfo(method)->has_order_and_pieces, {"--order", "--pieces"},
                     "with method " + method + " (the order and the pieces are those of the bessel_legendre hierarchy)");
}

void AddSolverFlags(CLI::App* sub, SolverSettings* f, bool* no_paper_seeds) {
  sub->add_option("--max-iter", f->max_iterations,
                  "iteration limit per backend solve, >= 1 (default 300): Newton steps of a barrier solve (each\n"
                  "half-step of Theorem 1's alternation is one), Ipopt iterations of an NLP, interior-point\n"
                  "iterations of an SDP solver's solve");
  sub->add_option("--random-starts", f->random_starts, "seeded random starts after the BRL and paper seeds, >= 0 (default 2)");
  sub->add_option("--seed", f->seed, "seed of the random starts, >= 0 (default 1)")->check(NonNegativeInteger());
  sub->add_flag("--no-paper-seeds", *no_paper_seeds, "do not start from the published gains (quarter car)");
  sub->add_option("--ipopt-print-level", f->print_level, "Ipopt's own output, 0-12 (default 0; needs --solver ipopt)");
  sub->add_option("--time-limit", f->time_limit_s,
                  "wall-clock limit in s (0 = none, the default; Ipopt's own share is CPU time): design ends with\n"
                  "termination time_limit and"
                  " the best point so far; search: of the whole search (the bracket so far; exit 4, incomplete,\n"
                  "if it stopped before the bracket closed); sweep: of each point");
  sub->add_option("--memory-limit", f->memory_limit_gb,
                  "GB one backend solve may need, > 0 (default 4.29 = 4 GiB, or half the RAM if less): each\n"
                  "solve's memory is estimated before it runs and a larger one is refused (exit 2) with its figure");
  sub->add_option("--solver", f->solver,
                  "auto (default: csdp for plants of " + std::to_string(kAutoSdpStates) + " states or more when this build has it,\n"
                  "else barrier; the file's solver.backend says which ran, for Theorem 1's alternation its solver.message),\n"
                  "barrier (LMI log-barrier Newton,\n"
                  "Theorem 1 by alternating convex steps), ipopt\n"
                  "(Ipopt on the nonlinear program: each LMI G < 0 as G + t I + S S^T = 0 over Cholesky factors\n"
                  "of the positive-definite variables and slack factors S, maximising the margin t), or an SDP\n"
                  "solver on the LMIs as a block SDP (Theorem 1 by alternating convex steps): csdp (CSDP), dsdp\n"
                  "(DSDP 5), sdpa (SDPA 7; not interruptible inside a solve: --time-limit is checked between\n"
                  "solves). This build: " + SolverAvailability());
  sub->add_option("--order", f->order, "bessel_legendre: order N of the hierarchy, 0-12 (default: [design] order, else 3)");
  sub->add_option("--pieces", f->pieces,
                  "bessel_legendre: pieces of [0, tau_bar], 0 = automatic, 0-64 (default: [design] pieces, else 0)");
}

void PrintCertifySummary(const nlohmann::json& j) {
  const auto& c = j["certify"];
  const std::string what = c.contains("order")
                               ? "Bessel-Legendre (order " + c["order"].dump() + ", " + c["pieces"].dump() + " pieces)"
                               : "Theorem 1";
  std::printf("%s with K fixed at gamma = %g, tau_bar = %s: %s, %s; %s %s\n", what.c_str(), c["gamma"].get<double>(),
              Ms(c["tau_bar_s"].get<double>(), 3).c_str(), c["certified"].get<bool>() ? "CERTIFIED" : "not certified",
              MarginText(c).c_str(), c["solver"]["backend"].get<std::string>().c_str(),
              c["solver"]["termination"].get<std::string>().c_str());
  if (c.contains("conservatism") && !c["conservatism"].is_null()) {
    const auto& k = c["conservatism"];
    std::printf("true figures: norm reaches gamma at tau = %s (tau_bar / that = %s), max norm on [0, tau_bar] %s "
                "(gamma / that = %s)\n",
                TrueLimitText(k).c_str(),
                k["tau_bar_over_true_limit"].dump().c_str(), k["true_max_hinf_norm"].dump().c_str(),
                k["gamma_over_true_norm"].dump().c_str());
  }
}

std::string TrueLimitText(const nlohmann::json& c) {
  if (!c["true_tau_limit_s"].is_null()) return Ms(c["true_tau_limit_s"].get<double>(), 3);
  return c.value("true_tau_limit_computed", true) ? "never" : "not computed (time limit)";
}

}  // namespace tausynth::cli

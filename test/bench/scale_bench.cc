// scale_bench: how the operations of tausynth grow with the number of states n, on seeded random
// plants of n = 4, 8, 12, 16, 24, 30 states (2–4 inputs) and on the physical example plants
// (data/examples: the half car, 8 states; with a seat and actuator lags, 12; the full car with
// lags, 18). For each plant and operation: wall time, backend iterations (Newton steps or Ipopt
// iterations), backend solves, peak memory (max RSS of the child process that ran it) and
// whether it certified. Then per size the medians and, over the sizes, the fitted growth
// exponent b of median time ~ a n^b.
//
// Operations (the points are chosen so that each question has a certified answer):
//  - brl_min_gamma: the BRL optimum γ*;
//  - theorem1_design: Theorem 1 at a feasible point (γ_f, τ̄_f), one where Theorem 1 with the
//    BRL gain fixed certifies (found first, not timed);
//  - theorem1_min_gamma at τ̄_f, theorem1_max_tau_bar at γ_f;
//  - theorem1_fixed_gain: Theorem 1 with the BRL gain (at 1.2 γ*) fixed at (γ_f, τ̄_f), one convex
//    solve: the K-fixed half-step of Theorem 1's alternation (and the point's certificate);
//  - bl_certificate_N1/2/3: the Bessel–Legendre certificate of the BRL gain at 1.2 γ*, one piece
//    [0, τ̄] with τ̄ half its delay margin, at γ = 1.1 × its true worst-case norm on [0, τ̄];
//  - bl_design: the bessel_legendre design at (γ_f, τ̄_f).
//
// Usage: scale_bench [--sizes 4,8,12] [--count 20] [--ops brl_min_gamma,bl_certificate_N1,...]
//                    [--physical] [--no-random] [--time-limit 120] [--solvers barrier,ipopt,csdp,...]
// Each operation runs in a forked child (its own peak RSS, and a crash cannot end the bench),
// under --time-limit (the library's own limit: a stopped operation reports time_limit), once per
// solver of --solvers (--solver: one; the backends of solver_types.h), on the same points (found
// once per plant with the backend of --solver auto). Side by side of the backends, e.g.:
//   scale_bench --sizes 4,8,12,16 --count 5 --solvers barrier,ipopt,csdp,dsdp,sdpa \
//     --ops brl_min_gamma,theorem1_fixed_gain,bl_certificate_N1,bl_certificate_N2
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "tausynth/contract/config.h"
#include "tausynth/contract/design_file.h"
#include "tausynth/synth/design.h"
#include "tausynth/synth/search.h"
#include "tausynth/synth/true_norm.h"

namespace {

using tausynth::synth::DesignOptions;
using tausynth::synth::DesignResult;
using tausynth::synth::Plant;
using Clock = std::chrono::steady_clock;

// A seeded random plant of n states and m inputs: A Gaussian, shifted so that its spectral
// abscissa is drawn in [−0.5, 0.5] (stable and mildly unstable plants), B1 one or two
// disturbances, z = [C x (2 rows); 0.1 u] (the control weighted, so that gains stay bounded).
Plant ScalePlant(int n, int index) {
  std::mt19937_64 rng(4099ull * n + 131ull * index + 17);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_int_distribution<int> Um(2, 4), Up(1, 2);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  const int m = std::min(Um(rng), n), p = Up(rng);
  auto rnd = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) M(i, j) = N(rng);
    return M;
  };
  Plant pl;
  pl.A = rnd(n, n) / std::sqrt(static_cast<double>(n));
  Eigen::EigenSolver<Eigen::MatrixXd> es(pl.A, false);
  pl.A += (U(rng) - es.eigenvalues().real().maxCoeff()) * Eigen::MatrixXd::Identity(n, n);
  pl.B1 = rnd(n, p);
  pl.B2 = rnd(n, m);
  pl.C1 = Eigen::MatrixXd::Zero(2 + m, n);
  pl.C1.topRows(2) = rnd(2, n);
  pl.D12 = Eigen::MatrixXd::Zero(2 + m, m);
  pl.D12.bottomRows(m) = 0.1 * Eigen::MatrixXd::Identity(m, m);
  return pl;
}

struct Named {
  std::string name;
  Plant plant;
};

// What one operation did, passed from the child to the parent.
struct Outcome {
  double wall_s = 0;
  int iterations = 0;
  int solves = 0;
  int certified = 0;
  int time_limit = 0;
  double value = NAN;  // γ or τ̄ the operation found
  char status[48] = {0};
};

struct Row {
  std::string solver;
  std::string plant;
  int n = 0;
  std::string op;
  Outcome o;
  double rss_mb = 0;
  bool crashed = false;
};

// The points of the operations of one plant (computed once, in the parent, untimed).
struct Points {
  bool ok = false;
  double gamma_brl = NAN;
  Eigen::MatrixXd K_brl;     // the BRL gain at 1.2 γ*
  double gamma_f = NAN, tau_f = NAN;  // Theorem 1 is feasible here
  double bl_gamma = NAN, bl_tau = NAN;
  std::string why;
};

// The points of a plant; the Theorem 1 point (a fixed-gain certificate search, minutes at 24
// states) only when an operation needs it (theorem1_point).
Points FindPoints(const Plant& p, const DesignOptions& o, bool theorem1_point) {
  Points pt;
  const DesignResult opt = tausynth::synth::DesignMinGamma(p, "brl", 0.0, o);
  if (!opt.certified) {
    pt.why = "BRL min gamma not certified";
    return pt;
  }
  pt.gamma_brl = opt.gamma;
  const DesignResult kb = tausynth::synth::Design(p, "brl", 1.2 * opt.gamma, 0.0, o);
  if (!kb.certified) {
    pt.why = "BRL design at 1.2 gamma* not certified";
    return pt;
  }
  pt.K_brl = kb.K;
  const tausynth::synth::TrueNormFigures f0 = tausynth::synth::EvaluateTrueNorm(p, kb.K, NAN, 0.0, 2);
  const double dm = std::isfinite(f0.delay_margin_s) ? f0.delay_margin_s : 1.0;
  // The Bessel–Legendre point: half the delay margin, 1.1 × the true norm on [0, τ̄].
  pt.bl_tau = 0.5 * dm;
  const double worst = tausynth::synth::EvaluateTrueNorm(p, kb.K, NAN, pt.bl_tau, 11).max_norm;
  pt.bl_gamma = 1.1 * worst;
  if (!theorem1_point) {
    pt.ok = std::isfinite(pt.bl_gamma);
    if (!pt.ok) pt.why = "no Bessel-Legendre point";
    return pt;
  }
  // The Theorem 1 point: where Theorem 1 with K_b fixed certifies (τ̄ from a tenth of the margin
  // down, γ from twice the true norm up).
  for (double frac : {0.1, 0.03, 0.01, 0.003}) {
    const double tau = frac * dm;
    const double g = 2.0 * tausynth::synth::EvaluateTrueNorm(p, kb.K, NAN, tau, 5).max_norm;
    for (double up : {1.0, 3.0, 10.0}) {
      if (tausynth::synth::Certify(p, "fixed_gain", kb.K, up * g, tau, o).certified) {
        pt.gamma_f = up * g;
        pt.tau_f = tau;
        pt.ok = true;
        return pt;
      }
    }
  }
  pt.why = "Theorem 1 with the BRL gain fixed certifies no point tried";
  pt.ok = std::isfinite(pt.bl_gamma);
  return pt;
}

Outcome RunOp(const std::string& op, const Plant& p, const Points& pt, DesignOptions o) {
  Outcome out;
  const auto t0 = Clock::now();
  auto fill = [&](const DesignResult& r, double value) {
    out.iterations = r.summary.newton_steps + r.summary.ipopt_iterations;
    out.solves = r.summary.solves;
    out.certified = r.certified;
    out.time_limit = r.summary.termination == tausynth::synth::SolveTermination::kTimeLimit;
    out.value = value;
    std::snprintf(out.status, sizeof out.status, "%s", tausynth::synth::ToString(r.summary.termination).c_str());
  };
  auto fill_search = [&](const tausynth::synth::SearchSummary& s) {
    out.iterations = static_cast<int>(s.newton_steps);
    out.solves = s.solves;
    out.certified = s.has_certified;
    out.time_limit = s.termination == tausynth::synth::BracketTermination::kTimeLimit;
    out.value = s.has_certified ? s.best_certified : NAN;
    std::snprintf(out.status, sizeof out.status, "%s", tausynth::synth::ToString(s.termination));
  };
  if (op == "brl_min_gamma") {
    const DesignResult r = tausynth::synth::DesignMinGamma(p, "brl", 0.0, o);
    fill(r, r.gamma);
  } else if (op == "theorem1_design") {
    const DesignResult r = tausynth::synth::Design(p, "theorem1", pt.gamma_f, pt.tau_f, o);
    fill(r, r.gamma);
  } else if (op == "theorem1_fixed_gain") {
    const DesignResult r = tausynth::synth::Certify(p, "fixed_gain", pt.K_brl, pt.gamma_f, pt.tau_f, o);
    fill(r, r.gamma);
  } else if (op == "theorem1_min_gamma") {
    const DesignResult r = tausynth::synth::DesignMinGamma(p, "theorem1", pt.tau_f, o);
    fill(r, r.gamma);
  } else if (op == "theorem1_max_tau_bar") {
    tausynth::synth::SearchOptions so;
    so.time_limit_s = o.time_limit_s;
    o.time_limit_s = 0.0;
    so.design = o;
    fill_search(tausynth::synth::SearchMaxTauBar(p, pt.gamma_f, so));
  } else if (op.rfind("bl_certificate_N", 0) == 0) {
    o.order = std::stoi(op.substr(16));
    o.pieces = 1;
    const DesignResult r = tausynth::synth::Certify(p, "bessel_legendre", pt.K_brl, pt.bl_gamma, pt.bl_tau, o);
    fill(r, r.tau_bar_s);
  } else if (op == "bl_design") {
    const DesignResult r = tausynth::synth::Design(p, "bessel_legendre", pt.gamma_f, pt.tau_f, o);
    fill(r, r.gamma);
  }
  out.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

// Runs op in a forked child; its peak RSS from wait4.
Row RunInChild(const Named& pl, const std::string& op, const Points& pt, const DesignOptions& o) {
  Row row;
  row.plant = pl.name;
  row.n = pl.plant.n();
  row.op = op;
  int fd[2];
  if (::pipe(fd) != 0) {
    row.crashed = true;
    return row;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fd[0]);
    Outcome out;
    try {
      out = RunOp(op, pl.plant, pt, o);
    } catch (const std::exception& e) {
      std::snprintf(out.status, sizeof out.status, "threw: %.38s", e.what());
    }
    const ssize_t w = ::write(fd[1], &out, sizeof out);
    ::_exit(w == static_cast<ssize_t>(sizeof out) ? 0 : 1);
  }
  ::close(fd[1]);
  Outcome out;
  const ssize_t got = ::read(fd[0], &out, sizeof out);
  ::close(fd[0]);
  int status = 0;
  struct rusage ru;
  ::wait4(pid, &status, 0, &ru);
  row.rss_mb = ru.ru_maxrss / 1024.0;
  row.crashed = got != static_cast<ssize_t>(sizeof out) || !WIFEXITED(status);
  row.o = out;
  return row;
}

double Median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string t;
  while (std::getline(ss, t, ',')) out.push_back(t);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {4, 8, 12, 16, 24, 30};
  int count = 20;
  bool physical = false, random = true;
  double limit = 120.0;
  std::vector<std::string> solvers = {"barrier"};
  std::vector<std::string> ops = {"brl_min_gamma",     "theorem1_design",   "theorem1_min_gamma",
                                  "theorem1_max_tau_bar", "bl_certificate_N1", "bl_certificate_N2",
                                  "bl_certificate_N3", "bl_design"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "scale_bench: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--sizes") {
      sizes.clear();
      for (const auto& s : Split(next())) sizes.push_back(std::stoi(s));
    } else if (a == "--count") {
      count = std::stoi(next());
    } else if (a == "--ops") {
      ops = Split(next());
    } else if (a == "--physical") {
      physical = true;
    } else if (a == "--no-random") {
      random = false;
    } else if (a == "--time-limit") {
      limit = std::stod(next());
    } else if (a == "--solver") {
      solvers = {next()};
    } else if (a == "--solvers") {
      solvers = Split(next());
    } else {
      std::fprintf(stderr, "usage: scale_bench [--sizes 4,8] [--count N] [--ops a,b] [--physical] [--no-random] "
                           "[--time-limit S] [--solvers barrier,ipopt,csdp,dsdp,sdpa]\n");
      return 2;
    }
  }
  std::vector<DesignOptions> options;
  for (const std::string& name : solvers) {
    DesignOptions o;
    o.time_limit_s = limit;
    try {
      o.backend = tausynth::synth::BackendFromString(name);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "scale_bench: --solvers: %s\n", e.what());
      return 2;
    }
    if (!tausynth::synth::BackendAvailable(o.backend)) {
      std::fprintf(stderr, "scale_bench: --solvers: %s is not in this build\n", name.c_str());
      return 2;
    }
    options.push_back(o);
  }
  std::vector<Named> plants;
  if (random)
    for (int n : sizes)
      for (int k = 0; k < count; ++k) plants.push_back({"random_n" + std::to_string(n) + "_" + std::to_string(k), ScalePlant(n, k)});
  if (physical) {
    for (const char* f : {"half_car", "half_car_seat_lags", "full_car_lags"}) {
      const auto config = tausynth::contract::LoadConfig(std::string(TAUSYNTH_SOURCE_DIR) + "/data/examples/" + f + ".toml");
      plants.push_back({f, tausynth::contract::ToSynthPlant(config.plant)});
    }
  }
  std::printf("%-8s %-26s %3s %-22s %10s %8s %7s %8s %9s %-16s %s\n", "solver", "plant", "n", "operation", "wall_s",
              "iters", "solves", "rss_MB", "certified", "status", "value");
  std::vector<Row> rows;
  auto needs_theorem1_point = [](const std::string& op) { return op.rfind("theorem1_", 0) == 0 || op == "bl_design"; };
  const bool theorem1_point = std::any_of(ops.begin(), ops.end(), needs_theorem1_point);
  for (const Named& pl : plants) {
    // Found with the backend that --solver auto takes (CSDP from 12 states when built): the
    // barrier's point search at 24 and 30 states takes longer than the operations.
    DesignOptions po;
    if (pl.plant.n() >= tausynth::contract::kAutoSdpStates &&
        tausynth::synth::BackendAvailable(tausynth::synth::Backend::kCsdp))
      po.backend = tausynth::synth::Backend::kCsdp;
    const Points pt = FindPoints(pl.plant, po, theorem1_point);
    for (const std::string& op : ops) {
      const bool needs_t1 = needs_theorem1_point(op);
      if (!pt.ok || (needs_t1 && !std::isfinite(pt.tau_f))) {
        std::printf("%-26s %3d %-22s skipped: %s\n", pl.name.c_str(), pl.plant.n(), op.c_str(), pt.why.c_str());
        continue;
      }
      for (size_t si = 0; si < solvers.size(); ++si) {
        Row r = RunInChild(pl, op, pt, options[si]);
        r.solver = solvers[si];
        rows.push_back(r);
        std::printf("%-8s %-26s %3d %-22s %10.3f %8d %7d %8.1f %9s %-16s %.6g\n", r.solver.c_str(), r.plant.c_str(),
                    r.n, r.op.c_str(), r.o.wall_s, r.o.iterations, r.o.solves, r.rss_mb,
                    r.crashed ? "CRASHED" : r.o.certified ? "yes" : "no", r.o.status, r.o.value);
        std::fflush(stdout);
      }
    }
  }
  // Per operation and size: medians, certified share, and the fitted growth exponent.
  std::printf("\n%-8s %-22s %3s %6s %12s %10s %10s %10s\n", "solver", "operation", "n", "runs", "median_s",
              "certified", "median_it", "max_rss_MB");
  for (const std::string& op : ops)
  for (const std::string& solver : solvers) {
    std::vector<double> ln, lt;
    for (int n : sizes) {
      std::vector<double> t, it;
      int cert = 0, runs = 0;
      double rss = 0;
      for (const Row& r : rows)
        if (r.op == op && r.solver == solver && r.n == n && r.plant.rfind("random_", 0) == 0) {
          ++runs;
          t.push_back(r.o.wall_s);
          it.push_back(r.o.iterations);
          cert += r.o.certified;
          rss = std::max(rss, r.rss_mb);
        }
      if (runs == 0) continue;
      const double med = Median(t);
      std::printf("%-8s %-22s %3d %6d %12.4f %9.0f%% %10.0f %10.1f\n", solver.c_str(), op.c_str(), n, runs, med,
                  100.0 * cert / runs, Median(it), rss);
      if (med > 0) {
        ln.push_back(std::log(n));
        lt.push_back(std::log(med));
      }
    }
    if (ln.size() >= 2) {
      const double mx = std::accumulate(ln.begin(), ln.end(), 0.0) / ln.size();
      const double my = std::accumulate(lt.begin(), lt.end(), 0.0) / lt.size();
      double sxy = 0, sxx = 0;
      for (size_t i = 0; i < ln.size(); ++i) {
        sxy += (ln[i] - mx) * (lt[i] - my);
        sxx += (ln[i] - mx) * (ln[i] - mx);
      }
      std::printf("%-8s %-22s growth exponent b = %.2f (median time ~ n^b over n = %d..%d)\n", solver.c_str(),
                  op.c_str(), sxy / sxx, sizes.front(), sizes.back());
    }
  }
  return 0;
}

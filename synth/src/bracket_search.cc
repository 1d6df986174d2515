#include "tausynth/synth/bracket_search.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <nlopt.h>

namespace tausynth::synth {

const char* ToString(BracketTermination t) {
  switch (t) {
    case BracketTermination::kNotRun: return "not_run";
    case BracketTermination::kConverged: return "converged";
    case BracketTermination::kNoCertifiedPoint: return "no_certified_point";
    case BracketTermination::kAllCertified: return "all_certified";
    case BracketTermination::kSolveLimit: return "solve_limit";
  }
  return "unknown";
}

const char* ToString(BracketAlgorithm a) {
  return a == BracketAlgorithm::kNlopt ? "nlopt" : "bisection";
}

bool FromString(const std::string& s, BracketAlgorithm* a) {
  if (s == "nlopt") *a = BracketAlgorithm::kNlopt;
  else if (s == "bisection") *a = BracketAlgorithm::kBisection;
  else return false;
  return true;
}

bool BracketSearchOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(good) || !std::isfinite(bad) || !std::isfinite(limit)) return fail("good, bad, limit must be finite");
  if (good == bad) return fail("good and bad must differ");
  if (!(growth > 1.0)) return fail("growth must be > 1");
  if (!(abs_tol >= 0) || !(rel_tol >= 0) || (abs_tol == 0 && rel_tol == 0))
    return fail("abs_tol, rel_tol must be >= 0 and not both 0");
  if (max_solves < 2) return fail("max_solves must be >= 2");
  return true;
}

double BracketSearchSummary::Width() const {
  return (has_certified && has_bound) ? std::abs(not_found_beyond - best_certified) : INFINITY;
}

std::string BracketSearchSummary::BriefReport() const {
  std::ostringstream s;
  s << ToString(termination) << ": best certified ";
  if (has_certified) s << best_certified; else s << "none";
  s << ", not found beyond ";
  if (has_bound) s << not_found_beyond; else s << "none";
  s << " (" << solves << " solves, " << wall_s << " s)";
  return s.str();
}

namespace {

// The search in a normalised coordinate y in which larger is always the goal:
// kLargest: y = x; kSmallest: y = −x.
struct Search {
  const BracketOracle* oracle;
  BracketGoal goal;
  const BracketSearchOptions* opt;
  BracketSearchSummary* sum;
  double good_y = 0, bad_y = 0;  // good certified, bad not
  bool have_good = false, have_bad = false;
  nlopt_opt nl = nullptr;

  double ToX(double y) const { return goal == BracketGoal::kLargest ? y : -y; }

  int poor_steps = 0;  // NLopt steps that did not halve the bracket

  BracketProbe Probe(double y) {
    const double x = ToX(y);
    // A value already probed (COBYLA may return to one) costs no second solve.
    for (const auto& q : sum->probes)
      if (std::abs(q.value - x) <= 1e-12 * std::max(1.0, std::abs(x))) return q.result;
    BracketProbe p = (*oracle)(x);
    sum->solves++;
    sum->probes.push_back({x, p});
    if (p.certified) {
      if (!have_good || y > good_y) { good_y = y; have_good = true; }
      // A certified point at or beyond the old bound (a non-monotone oracle): that bound is void.
      if (have_bad && bad_y <= good_y) have_bad = false;
    } else if (!have_bad || y < bad_y) {
      // Only a point above the best certified one bounds the bracket.
      if (!have_good || y > good_y) { bad_y = y; have_bad = true; }
    }
    return p;
  }

  double Tol() const { return opt->abs_tol + opt->rel_tol * std::abs(good_y); }
  bool Closed() const { return have_good && have_bad && (bad_y - good_y) <= Tol(); }
  bool OutOfSolves() const { return sum->solves >= opt->max_solves; }
};

double NloptObjective(unsigned, const double* y, double* grad, void*) {
  if (grad) grad[0] = 1.0;
  return y[0];  // maximise y
}

double NloptConstraint(unsigned, const double* y, double* grad, void* data) {
  auto* s = static_cast<Search*>(data);
  if (grad) grad[0] = 0.0;  // unused: COBYLA is derivative-free
  s->sum->nlopt_evaluations++;
  const double width_before = s->have_bad ? s->bad_y - s->good_y : INFINITY;
  const BracketProbe p = s->Probe(y[0]);
  const double width_after = s->have_bad ? s->bad_y - s->good_y : INFINITY;
  // An uncertified step that does not at least halve the bracket did worse than bisection would
  // have; after two (a margin without information beyond the edge) bisection takes over.
  if (!p.certified && !(width_after <= 0.5 * width_before)) s->poor_steps++;
  if (s->Closed() || s->OutOfSolves() || s->poor_steps >= 2) nlopt_force_stop(s->nl);
  // Constraint c(y) <= 0 means feasible: c = −margin, but a certified point is feasible
  // whatever its margin says, and an uncertified one is not.
  double c = -p.margin;
  if (!std::isfinite(c)) c = p.certified ? -1e-12 : 1.0;
  if (p.certified && c > 0) c = -1e-12;
  if (!p.certified && c <= 0) c = 1e-12;
  return c;
}

}  // namespace

BracketSearchSummary BracketSearch(const BracketOracle& oracle, BracketGoal goal,
                                   const BracketSearchOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("BracketSearchOptions: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  BracketSearchSummary sum;
  Search s{&oracle, goal, &options, &sum};
  const double sign = goal == BracketGoal::kLargest ? 1.0 : -1.0;
  double y_good = sign * options.good, y_bad = sign * options.bad, y_limit = sign * options.limit;
  if (y_bad < y_good) throw std::invalid_argument("BracketSearchOptions: bad must lie beyond good in the direction of the goal");
  y_limit = std::max(y_limit, y_bad);

  auto finish = [&](BracketTermination t, const std::string& msg) {
    sum.termination = t;
    sum.message = msg;
    sum.has_certified = s.have_good;
    sum.best_certified = s.ToX(s.good_y);
    sum.has_bound = s.have_bad;
    sum.not_found_beyond = s.ToX(s.bad_y);
    sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return sum;
  };

  // 1. The good end must be certified.
  if (!s.Probe(y_good).certified)
    return finish(BracketTermination::kNoCertifiedPoint, "the starting value was not certified");
  // 2. The bad end; extend while it is certified.
  while (s.Probe(y_bad).certified) {
    if (y_bad >= y_limit) return finish(BracketTermination::kAllCertified, "certified up to the range limit");
    if (s.OutOfSolves()) return finish(BracketTermination::kSolveLimit, "solve limit during range extension");
    y_bad = std::min(y_limit, s.good_y + (y_bad - y_good) * options.growth);
  }

  // 3. NLopt (COBYLA) inside the bracket.
  if (options.algorithm == BracketAlgorithm::kNlopt && !s.Closed() && !s.OutOfSolves()) {
    s.nl = nlopt_create(NLOPT_LN_COBYLA, 1);
    const double lb = s.good_y, ub = s.bad_y;
    nlopt_set_lower_bounds(s.nl, &lb);
    nlopt_set_upper_bounds(s.nl, &ub);
    nlopt_set_max_objective(s.nl, NloptObjective, nullptr);
    nlopt_add_inequality_constraint(s.nl, NloptConstraint, &s, 0.0);
    const double xtol = 0.25 * options.abs_tol + 0.25 * options.rel_tol * std::abs(lb);
    nlopt_set_xtol_abs1(s.nl, xtol);
    nlopt_set_maxeval(s.nl, options.max_solves - sum.solves);
    const double step = 0.25 * (ub - lb);
    nlopt_set_initial_step(s.nl, &step);
    // Start at the secant estimate between the two ends, if margins allow, else the midpoint.
    const BracketProbe& pg = sum.probes.front().result;
    const BracketProbe& pb = sum.probes.back().result;
    double y0 = 0.5 * (lb + ub);
    if (pg.margin > 0 && pb.margin < 0 && std::isfinite(pg.margin) && std::isfinite(pb.margin)) {
      const double r = lb + (ub - lb) * pg.margin / (pg.margin - pb.margin);
      y0 = std::min(ub - 0.05 * (ub - lb), std::max(lb + 0.05 * (ub - lb), r));
    }
    double fval = 0;
    const nlopt_result rc = nlopt_optimize(s.nl, &y0, &fval);
    sum.nlopt_result = nlopt_result_to_string(rc);
    nlopt_destroy(s.nl);
    s.nl = nullptr;
  }

  // 4. Safeguarded bisection closes what is left (for kBisection: all of it).
  const double extension = y_bad - y_good;
  while (!s.Closed()) {
    if (s.OutOfSolves()) return finish(BracketTermination::kSolveLimit, "solve limit reached before the tolerance");
    if (!s.have_bad) {
      if (s.good_y >= y_limit) return finish(BracketTermination::kAllCertified, "certified up to the range limit");
      s.Probe(std::min(y_limit, s.good_y + extension));
      continue;
    }
    s.Probe(0.5 * (s.good_y + s.bad_y));
  }
  return finish(BracketTermination::kConverged, "bracket closed to the tolerance");
}

}  // namespace tausynth::synth

#include "tausynth/synth/bracket_search.h"

#include <algorithm>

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
    case BracketTermination::kTimeLimit: return "time_limit";
    case BracketTermination::kCancelled: return "cancelled";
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
  if (!(time_limit_s >= 0.0) || !std::isfinite(time_limit_s)) return fail("time_limit_s must be >= 0");
  if (poor_steps_limit < 1) return fail("poor_steps_limit must be >= 1");
  if (!std::isnan(good_known_margin) && !(good_known_margin > 0.0 && std::isfinite(good_known_margin)))
    return fail("good_known_margin must be NaN or a finite value > 0");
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

// A margin below this fraction of the largest |margin| probed carries no information.
constexpr double kInformative = 1e-6;

// The search in a normalised coordinate y in which larger is always the goal:
// kLargest: y = x; kSmallest: y = −x.
struct Search {
  const BracketOracle* oracle;
  BracketGoal goal;
  const BracketSearchOptions* opt;
  BracketSearchSummary* sum;
  double good_y = 0, bad_y = 0;  // good certified, bad not
  double good_margin = NAN, bad_margin = NAN;  // the oracle's margins there
  bool have_good = false, have_bad = false;
  nlopt_opt nl = nullptr;

  double ToX(double y) const { return goal == BracketGoal::kLargest ? y : -y; }

  int poor_steps = 0;  // NLopt steps that did not halve the bracket

  BracketProbe Probe(double y) {
    const double x = ToX(y);
    // A value already probed (COBYLA may return to one) costs no second solve.
    for (const auto& q : sum->probes)
      if (!q.result.interrupted && std::abs(q.value - x) <= 1e-12 * std::max(1.0, std::abs(x))) return q.result;
    BracketProbe p = (*oracle)(x);
    sum->solves++;
    sum->probes.push_back({x, p});
    // A probe that the stop cut short proves nothing when it did not certify: it neither
    // bounds the bracket nor steers it, and the search ends (OutOfTime).
    if (p.interrupted && !p.certified) {
      interrupted = true;
      return p;
    }
    if (p.certified) {
      if (!have_good || y > good_y) { good_y = y; good_margin = p.margin; have_good = true; }
      // A certified point at or beyond the old bound (a non-monotone oracle): that bound is void.
      if (have_bad && bad_y <= good_y) have_bad = false;
    } else if (!have_bad || y < bad_y) {
      // Only a point above the best certified one bounds the bracket.
      if (!have_good || y > good_y) { bad_y = y; bad_margin = p.margin; have_bad = true; }
    }
    return p;
  }

  // The largest |margin| of any probe: the scale against which a margin is "vanishingly small".
  double MarginScale() const {
    double m = 0.0;
    for (const auto& q : sum->probes)
      if (!q.result.interrupted && std::isfinite(q.result.margin)) m = std::max(m, std::abs(q.result.margin));
    return m;
  }
  // Margins of both ends that carry information for interpolation: neither is at the noise
  // level of the probes' margins (a degenerate NLP's "−0" beyond the edge, or the end that set
  // the threshold).
  bool Informative(double fg, double fu) const {
    const double floor = kInformative * MarginScale();
    return std::abs(fg) > floor && std::abs(fu) > floor;
  }

  // The margin level that separates certified from uncertified probes: 0, or the largest
  // positive margin seen at an uncertified probe (the certificate is stricter than t > 0).
  double Threshold() const {
    double th = 0.0;
    for (const auto& q : sum->probes)
      if (!q.result.certified && !q.result.interrupted && std::isfinite(q.result.margin)) th = std::max(th, q.result.margin);
    return th;
  }
  // The margin relative to the threshold, its sign forced to agree with the certificate.
  double Shifted(const BracketProbe& p, double th) const {
    double f = std::isfinite(p.margin) ? p.margin - th : (p.certified ? 0.0 : -1.0);
    constexpr double kTiny = 1e-300;
    return p.certified ? std::max(f, kTiny) : std::min(f, -kTiny);
  }

  double Tol() const { return opt->abs_tol + opt->rel_tol * std::abs(good_y); }
  bool Closed() const { return have_good && have_bad && (bad_y - good_y) <= Tol(); }
  bool OutOfSolves() const { return sum->solves >= opt->max_solves; }
  // The deadline (none when time_limit_s = 0).
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  bool interrupted = false;  // a probe was cut short by the stop (BracketProbe::interrupted)
  bool OutOfTime() const { return interrupted || std::chrono::steady_clock::now() >= deadline; }
};

// Brent's method for a zero of the margin, one probe at a time (R. P. Brent, Algorithms for
// Minimization without Derivatives, 1973, ch. 4): b is the latest end, c the opposite end (the
// margins of b and c differ in sign), a the previous b; d, e the last two steps.
struct BrentState {
  bool ready = false;
  double a = 0, fa = 0, b = 0, fb = 0, c = 0, fc = 0, d = 0, e = 0;

  bool Matches(double g, double u) const {
    return ready && ((b == g && c == u) || (b == u && c == g));
  }
  void Reset(double g, double mg, double u, double mu) {
    b = g; fb = mg; c = u; fc = mu;
    a = c; fa = fc;
    d = e = b - a;
    ready = true;
  }
  // The next point; step is the smallest step taken.
  double Next(double step) {
    if (std::abs(fc) < std::abs(fb)) {  // b is the end with the smaller margin
      a = b; b = c; c = a;
      fa = fb; fb = fc; fc = fa;
    }
    const double xm = 0.5 * (c - b);
    if (std::abs(e) >= step && std::abs(fa) > std::abs(fb)) {
      double p, q, r;
      const double sr = fb / fa;
      if (a == c) {  // secant
        p = 2.0 * xm * sr;
        q = 1.0 - sr;
      } else {       // inverse quadratic interpolation
        q = fa / fc;
        r = fb / fc;
        p = sr * (2.0 * xm * q * (q - r) - (b - a) * (r - 1.0));
        q = (q - 1.0) * (r - 1.0) * (sr - 1.0);
      }
      if (p > 0.0) q = -q; else p = -p;
      if (2.0 * p < std::min(3.0 * xm * q - std::abs(step * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a = b;
    fa = fb;
    return b + (std::abs(d) > step ? d : std::copysign(step, xm));
  }
  void Update(double y, double fy) {
    d = y - a;  // the step actually taken (the caller may have moved the point)
    b = y;
    fb = fy;
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      e = d = b - a;
    }
  }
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
  if (!(width_after <= 0.5 * width_before)) s->poor_steps++;
  if (s->Closed() || s->OutOfSolves() || s->OutOfTime() || s->poor_steps >= s->opt->poor_steps_limit)
    nlopt_force_stop(s->nl);
  // Constraint c(y) <= 0 means feasible: c = −(margin − threshold), with the sign of the
  // certificate (a certified point is feasible whatever its margin says, an uncertified one not).
  return -s->Shifted(p, s->Threshold());
}

}  // namespace

BracketSearchSummary BracketSearch(const BracketOracle& oracle, BracketGoal goal,
                                   const BracketSearchOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("BracketSearchOptions: " + why);
  const auto t0 = std::chrono::steady_clock::now();
  BracketSearchSummary sum;
  Search s{&oracle, goal, &options, &sum};
  if (options.time_limit_s > 0.0)
    s.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                          std::chrono::duration<double>(options.time_limit_s));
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

  // 1. The good end must be certified (or be known to be, from an earlier search).
  if (std::isfinite(options.good_known_margin)) {
    s.good_y = y_good;
    s.good_margin = options.good_known_margin;
    s.have_good = true;
  } else if (!s.Probe(y_good).certified) {
    if (s.interrupted) return finish(BracketTermination::kTimeLimit, "stopped during the first probe");
    return finish(BracketTermination::kNoCertifiedPoint, "the starting value was not certified");
  }
  // 2. The bad end; extend while it is certified.
  while (s.Probe(y_bad).certified || s.interrupted) {
    if (s.interrupted) return finish(BracketTermination::kTimeLimit, "stopped during range extension");
    if (y_bad >= y_limit) return finish(BracketTermination::kAllCertified, "certified up to the range limit");
    if (s.OutOfSolves()) return finish(BracketTermination::kSolveLimit, "solve limit during range extension");
    if (s.OutOfTime()) return finish(BracketTermination::kTimeLimit, "time limit during range extension");
    y_bad = std::min(y_limit, s.good_y + (y_bad - y_good) * options.growth);
  }

  // 3. NLopt (COBYLA) inside the bracket.
  if (options.algorithm == BracketAlgorithm::kNlopt && !s.Closed() && !s.OutOfSolves() && !s.OutOfTime()) {
    s.nl = nlopt_create(NLOPT_LN_COBYLA, 1);
    const double lb = s.good_y, ub = s.bad_y;
    nlopt_set_lower_bounds(s.nl, &lb);
    nlopt_set_upper_bounds(s.nl, &ub);
    nlopt_set_max_objective(s.nl, NloptObjective, nullptr);
    nlopt_add_inequality_constraint(s.nl, NloptConstraint, &s, 0.0);
    const double xtol = 0.25 * options.abs_tol + 0.25 * options.rel_tol * std::abs(lb);
    nlopt_set_xtol_abs1(s.nl, xtol);
    nlopt_set_maxeval(s.nl, options.max_solves - sum.solves);
    if (options.time_limit_s > 0.0)
      nlopt_set_maxtime(s.nl, std::max(1e-3, std::chrono::duration<double>(s.deadline - std::chrono::steady_clock::now()).count()));
    const double step = 0.25 * (ub - lb);
    nlopt_set_initial_step(s.nl, &step);
    // Start at the secant estimate between the two ends, if margins allow, else the midpoint.
    const BracketProbe& pg = sum.probes.front().result;
    const BracketProbe& pb = sum.probes.back().result;
    double y0 = 0.5 * (lb + ub);
    if (pg.margin > 0 && pb.margin < 0 && std::isfinite(pg.margin) && std::isfinite(pb.margin) &&
        s.Informative(pg.margin, pb.margin)) {
      const double r = lb + (ub - lb) * pg.margin / (pg.margin - pb.margin);
      y0 = std::min(ub - 0.05 * (ub - lb), std::max(lb + 0.05 * (ub - lb), r));
    }
    double fval = 0;
    const nlopt_result rc = nlopt_optimize(s.nl, &y0, &fval);
    sum.nlopt_result = nlopt_result_to_string(rc);
    nlopt_destroy(s.nl);
    s.nl = nullptr;
  }

  // 4. What is left (for kBisection: all of it). kBisection halves the bracket; kNlopt takes
  // Brent's steps on the margins of the probes (inverse quadratic or secant interpolation,
  // safeguarded by bisection). Once the bracket is within twice the tolerance a step is placed
  // so that either outcome closes it.
  const double extension = y_bad - y_good;
  const bool brent = options.algorithm == BracketAlgorithm::kNlopt;
  BrentState bs;
  double bs_threshold = 0.0;
  double width_two_ago = INFINITY, width_one_ago = INFINITY;
  while (!s.Closed()) {
    if (s.OutOfSolves()) return finish(BracketTermination::kSolveLimit, "solve limit reached before the tolerance");
    if (s.OutOfTime()) return finish(BracketTermination::kTimeLimit, "time limit reached before the tolerance");
    if (!s.have_bad) {
      if (s.good_y >= y_limit) return finish(BracketTermination::kAllCertified, "certified up to the range limit");
      s.Probe(std::min(y_limit, s.good_y + extension));
      continue;
    }
    const double g = s.good_y, u = s.bad_y, tol = s.Tol();
    double y = 0.5 * (g + u);
    const double th = s.Threshold();
    const bool margins = std::isfinite(s.good_margin) && std::isfinite(s.bad_margin);
    // Interpolation needs margins of both signs that say something (an end whose margin is
    // vanishingly small, as a degenerate NLP gives, only drags the interpolant to it), and it
    // must have halved the bracket over the last two steps.
    const double fg = s.Shifted({true, s.good_margin}, th), fu = s.Shifted({false, s.bad_margin}, th);
    const bool informative = margins && s.Informative(fg, fu);
    const bool progressing = !(u - g > 0.5 * width_two_ago);
    if (brent && informative && progressing) {
      if (!bs.Matches(g, u) || th != bs_threshold) {
        bs.Reset(g, fg, u, fu);
        bs_threshold = th;
      }
      y = bs.Next(0.9 * tol);
      if (u - g <= 2.0 * tol) y = std::min(std::max(y, u - tol), g + tol);
      y = std::min(std::max(y, g + 1e-3 * (u - g)), u - 1e-3 * (u - g));
    } else {
      bs.ready = false;
    }
    width_two_ago = width_one_ago;
    width_one_ago = u - g;
    const BracketProbe p = s.Probe(y);
    if (bs.ready) bs.Update(y, s.Shifted(p, bs_threshold));
  }
  return finish(BracketTermination::kConverged, "bracket closed to the tolerance");
}

}  // namespace tausynth::synth

// The frontier γ_min(τ̄) (search.h): one min-γ point per τ̄, each continued from the last
// certified one, by the method's FrontierPoint (method.h); τ̄ = 0 is the delay-free optimum of
// the method's delay-free counterpart (the BRL; NOTES.md item 10: Theorem 1 at τ̄ → 0 differs),
// or, for a given gain, its certificate at a tiny τ̄ (every certificate for a given gain needs
// τ̄ > 0).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "diagnosis.h"
#include "methods/lmi_driver.h"
#include "methods/method.h"
#include "tausynth/synth/search.h"

namespace tausynth::synth {

std::string FrontierSummary::BriefReport() const {
  char buf[200];
  std::snprintf(buf, sizeof buf, "frontier (%s): %d of %zu points certified, %d solves, %.2f s", condition.c_str(),
                certified_points, points.size(), solves, wall_s);
  return buf;
}

namespace {

// γ_min(τ̄) is nondecreasing: a controller certified on [0, τ̄₂] is certified on every
// [0, τ̄₁] ⊂ [0, τ̄₂] at the same γ (the claim is for every constant delay in the interval). The
// forward pass of a local method can stall above its right neighbour; then, from the largest τ̄
// down, a point above its certified right neighbour is solved again from that neighbour's design
// (a continuation from the right), and if that is not better the neighbour's design stands for
// it (its design keeps its own τ̄_s, the interval it is certified on). τ̄ = 0 is the delay-free
// optimum, never above.
void Monotone(const Method& m, const Plant& plant, const Eigen::MatrixXd* K, const DesignOptions& d,
              const StopToken& stop, FrontierSummary* out) {
  std::vector<size_t> order(out->points.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return out->points[a].tau_bar_s < out->points[b].tau_bar_s; });
  for (size_t k = order.size(); k-- > 1;) {
    FrontierPoint& right = out->points[order[k]];
    FrontierPoint& here = out->points[order[k - 1]];
    if (!(here.tau_bar_s > 0.0) || !right.design.certified) continue;
    if (here.design.certified && here.design.gamma <= right.design.gamma) continue;
    const bool was_certified = here.design.certified;
    bool improved = false;
    if (!stop.StopRequested()) {
      MethodCall c;
      c.plant = &plant;
      c.gain = K;
      c.options = &d;
      c.stop = stop;
      c.tau_bar_s = here.tau_bar_s;
      c.warm = &right.design;
      int spent = 0;
      DesignResult again = m.FrontierPoint(c, &spent);
      if (again.certified && again.gamma <= right.design.gamma) {
        here.design = std::move(again);
        improved = true;
      }
    }
    if (!improved) here.design = right.design;
    if (!was_certified) ++out->certified_points;
  }
}

}  // namespace

FrontierSummary Frontier(const Plant& plant, const std::vector<double>& tau_bars_s, const SearchOptions& o,
                         const std::function<void(int, int)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  ThrowIfInvalid(plant);
  std::string why;
  if (!o.IsValid(&why)) throw std::invalid_argument(why);
  if (plant.IsPureStability())
    throw std::invalid_argument("frontier: the plant has no H-infinity channel (B1 = 0, C1 = D12 = 0)");
  if (tau_bars_s.empty()) throw std::invalid_argument("frontier: no tau_bar given");
  for (size_t i = 0; i < tau_bars_s.size(); ++i) {
    const double t = tau_bars_s[i];
    if (!(t >= 0.0) || !std::isfinite(t)) throw std::invalid_argument("frontier: every tau_bar must be >= 0 and finite");
    for (size_t j = 0; j < i; ++j)
      if (tau_bars_s[j] == t)
        throw std::invalid_argument("frontier: tau_bar " + std::to_string(t) + " s is given twice (an empty range?)");
  }
  const std::optional<Eigen::MatrixXd>& K = o.fixed_gain;
  if (K && (K->rows() != plant.m() || K->cols() != plant.n()))
    throw std::invalid_argument("options.fixed_gain must be m x n");
  const Method& m = K ? FindGivenGainMethod(o.method) : FindMethod(o.method);
  const Method* delay_free = nullptr;
  if (!K) {
    if (m.info().delay_free_method.empty())
      throw std::invalid_argument("frontier: method " + m.info().name + " has no delay-free counterpart");
    delay_free = &FindMethod(m.info().delay_free_method);
  }
  const StopToken stop = o.stop.WithTimeLimit(o.time_limit_s);
  DesignOptions d = o.design;
  d.stop = stop;
  // One "solve" progress event per backend solve (lmi_driver.h): the frontier's count is theirs.
  auto solves = std::make_shared<std::atomic<int>>(0);
  d.progress = [inner = o.design.progress, solves](const ProgressEvent& e) {
    if (e.kind == "solve") ++*solves;
    if (inner) inner(e);
  };
  FrontierSummary out;
  out.condition = m.info().name;
  std::shared_ptr<DesignResult> prev;
  // A plant that no gain (or not the given one) stabilises: every point says why, no solve run.
  const Controller given = K ? Controller::State(*K) : Controller();
  const std::optional<DesignResult> diagnosed =
      Diagnosed(Problem::Of(plant), m.info().name, std::numeric_limits<double>::quiet_NaN(), 0.0, o.design, K ? &given : nullptr);
  for (size_t i = 0; i < tau_bars_s.size(); ++i) {
    if (stop.StopRequested()) {
      out.time_limit = true;
      break;
    }
    const double tau = tau_bars_s[i];
    MethodCall c;
    c.plant = &plant;
    c.gain = K ? &*K : nullptr;
    c.options = &d;
    c.stop = stop;
    DesignResult r;
    if (diagnosed) {
      r = *diagnosed;
      r.tau_bar_s = tau;
    } else if (tau == 0.0) {
      // The delay-free optimum; a given gain's certificate needs τ̄ > 0, so it is taken at 1 µs.
      c.tau_bar_s = K ? 1e-6 : 0.0;
      r = (K ? m : *delay_free).FrontierPoint(c, &out.solves);
    } else {
      c.tau_bar_s = tau;
      // Continue from the last certified point of this method (a delay-free point starts afresh).
      c.warm = prev && prev->method == m.info().name ? prev.get() : nullptr;
      r = m.FrontierPoint(c, &out.solves);
    }
    if (r.certified) {
      ++out.certified_points;
      prev = std::make_shared<DesignResult>(r);
    }
    if (o.design.progress) {
      ProgressEvent ev;
      ev.kind = "point";
      char b[160];
      std::snprintf(b, sizeof b, "frontier point %zu of %zu: tau_bar = %.6g s, gamma_min %.6g (%s)", i + 1,
                    tau_bars_s.size(), tau, r.gamma, r.certified ? "certified" : "not certified");
      ev.detail = b;
      ev.done = static_cast<int>(i + 1);
      ev.total = static_cast<int>(tau_bars_s.size());
      ev.certified = r.certified;
      ev.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      o.design.progress(ev);
    }
    out.points.push_back({tau, std::move(r)});
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(tau_bars_s.size()));
  }
  Monotone(m, plant, K ? &*K : nullptr, d, stop, &out);
  out.solves = solves->load();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tausynth::synth

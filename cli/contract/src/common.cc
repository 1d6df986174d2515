// Small pieces every front end uses (common.h).

#include "tausynth/contract/common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "tausynth/contract/errors.h"

namespace tausynth::contract {

Config LoadConfigOrDefault(const std::string& path) {
  return path.empty() ? DefaultConfig() : LoadConfig(path);
}

void RefuseDesignOnlyKeys(const Config& config, const std::string& command) {
  if (config.design.min_margin_line > 0)
    throw InputError(config.path, config.design.min_margin_line, "design.min_margin",
                     "is used by `design` only (" + command +
                         " does not target a margin; gate its results with `check --min-margin`)");
}

void CheckDelays(const std::vector<double>& tau_s, const std::string& option) {
  for (double t : tau_s) {
    if (!std::isfinite(t) || t < 0) throw UsageError(option + ": delays must be finite and >= 0 (seconds)");
    if (t > 100) throw UsageError(option + ": delays are in seconds; " + std::to_string(t) + " s looks like milliseconds");
  }
}

std::vector<double> Linspace(double lo, double hi, int count) {
  if (count <= 1) return {lo};
  std::vector<double> v(count);
  for (int i = 0; i < count; ++i) v[i] = lo + (hi - lo) * i / (count - 1);
  return v;
}

roads::HarmonicRoadParams HarmonicRoadFromConfig(const RoadConfig& road) {
  roads::HarmonicRoadParams p;
  p.psd = road.psd;
  p.v0_m_per_s = road.speed_m_s;
  p.length_m = road.segment_length_m;
  p.harmonics = road.harmonics;
  return p;
}

std::string DataDir() { return TAUSYNTH_DATA_DIR; }

std::string FormatNumber(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string Ms(double seconds, int digits) {
  if (!std::isfinite(seconds)) return seconds > 0 ? "inf" : "nan";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  // Below 1 ms, enough decimals for two significant digits (a 41 µs margin is not "0.0 ms").
  const double ms = seconds * 1e3;
  const int small = ms != 0.0 && std::abs(ms) < 1.0 ? 1 - static_cast<int>(std::floor(std::log10(std::abs(ms)))) : 0;
  s.precision(std::min(std::max(digits, small), 12));
  s << ms << " ms";
  return s.str();
}

}  // namespace tausynth::contract

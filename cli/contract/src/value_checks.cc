// Checks of given values (value_checks.h).

#include "tausynth/contract/value_checks.h"

#include <cmath>
#include <cstdio>

#include "tausynth/contract/errors.h"
#include "tausynth/synth/design.h"

namespace tausynth::contract {

std::string Fmt(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

namespace {
std::string WithUnit(const std::string& unit) { return unit.empty() ? "" : " " + unit; }
}  // namespace

double CheckPositive(double v, const std::string& flag, const std::string& unit) {
  if (!(v > 0) || !std::isfinite(v)) throw UsageError(flag + ": must be a finite number > 0" + WithUnit(unit) + ", got " + Fmt(v));
  return v;
}

double CheckNonNegative(double v, const std::string& flag, const std::string& unit) {
  if (!(v >= 0) || !std::isfinite(v))
    throw UsageError(flag + ": must be a finite number >= 0" + WithUnit(unit) + ", got " + Fmt(v));
  return v;
}

double CheckInRange(double v, double lo, double hi, const std::string& flag, const std::string& unit) {
  if (!(v > lo) || !(v <= hi))
    throw UsageError(flag + ": must be in (" + Fmt(lo) + ", " + Fmt(hi) + "]" + WithUnit(unit) + ", got " + Fmt(v));
  return v;
}

long CheckIntRange(long v, long lo, long hi, const std::string& flag) {
  if (v < lo || v > hi) {
    const std::string range = hi == std::numeric_limits<int>::max() ? ">= " + std::to_string(lo)
                                                                     : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    throw UsageError(flag + ": must be an integer " + range + ", got " + std::to_string(v));
  }
  return v;
}

std::string GammaRange() {
  return "must be a finite number in (0, " + Fmt(synth::kMaxGamma) +
         "]: far above the plant's own norms the conditions lose every digit of their stability part "
         "(rescale the plant's w or z if its norms are that large)";
}

double CheckGamma(double v, const std::string& flag) {
  if (!(v > 0) || !(v <= synth::kMaxGamma)) throw UsageError(flag + ": " + GammaRange() + ", got " + Fmt(v));
  return v;
}

double CheckDelay(double v, const std::string& flag, bool allow_zero) {
  if (!std::isfinite(v) || (allow_zero ? !(v >= 0) : !(v > 0)))
    throw UsageError(flag + ": must be a delay " + (allow_zero ? ">= 0" : "> 0") + " s, got " + Fmt(v));
  if (v > 10) throw UsageError(flag + ": delays are in seconds, at most 10 s; " + Fmt(v) + " s looks like milliseconds");
  return v;
}

}  // namespace tausynth::contract

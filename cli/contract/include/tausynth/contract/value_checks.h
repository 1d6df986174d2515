#pragma once
/// \file value_checks.h
/// Checks of given values: a value is used as given or refused (UsageError, exit 2 on the command
/// line, ValueError in Python) with a message that names the flag or argument and the accepted
/// range.

#include <string>

namespace tausynth::contract {

/// A number as users write it (%g, never 300 digits).
std::string Fmt(double v);

/// Range checks: each throws UsageError "FLAG: must be RANGE UNIT, got VALUE".
double CheckPositive(double v, const std::string& flag, const std::string& unit = "");       ///< finite, > 0
double CheckNonNegative(double v, const std::string& flag, const std::string& unit = "");    ///< finite, >= 0
double CheckInRange(double v, double lo_exclusive, double hi_inclusive, const std::string& flag,
                    const std::string& unit = "");                                            ///< (lo, hi]
long CheckIntRange(long v, long lo, long hi, const std::string& flag);                        ///< [lo, hi]
/// An H-inf level: finite, > 0, at most synth::kMaxGamma (design.h: above it the conditions are
/// ill-conditioned). `flag` is a flag or a "file:line: key" prefix.
double CheckGamma(double v, const std::string& flag);
/// The message of CheckGamma's range (for config keys, which name their own line).
std::string GammaRange();
/// A delay bound or delay in seconds: finite, >= 0 (or > 0), at most 10 s (larger looks like ms).
double CheckDelay(double v, const std::string& flag, bool allow_zero);

}  // namespace tausynth::contract

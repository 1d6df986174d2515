#pragma once
/// \file pi.h
/// π, defined once for every library and test (roads is the lowest library: sim, synth and the
/// cli see it through it).

namespace tausynth::roads {

/// π to double precision.
inline constexpr double kPi = 3.14159265358979323846;
/// 2π (exact: doubling is exact in binary).
inline constexpr double kTwoPi = 2.0 * kPi;

}  // namespace tausynth::roads

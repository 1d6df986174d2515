#pragma once
// The disturbance that simulate / rms / tables drive the plant with, from [road] or --road:
// the bump of Eq. (30), the random road of Eq. (32) (seeded), or a measured profile (CSV of
// distance and elevation, driven at speed v0). For the quarter car w = ż_r (../shared/paper/NOTES.md item 7).

#include <cstdint>
#include <string>

#include <Eigen/Dense>

#include "tausynth/contract/config.h"
#include "tausynth/roads/road_profile.h"
#include "tausynth/sim/simulator.h"

namespace tausynth::contract {

struct RoadInput {
  std::string type;            ///< "bump", "random", "profile"
  sim::Disturbance w;          ///< road velocity (first disturbance; others zero)
  Eigen::VectorXd zr_m;        ///< road elevation sampled on the output grid (for the CSV)
  double default_duration_s;   ///< bump: 3 s; random: T; profile: its length / v0
  uint64_t seed = 0;           ///< random road only
  /// Set when `type` overrides a [road] section of another type: the road then takes its own
  /// default parameters (named here, with their values), not that section's; for the user.
  std::string note;
};

/// Build the road for a plant with p disturbances, sampled at dt/2 (the simulator needs the
/// half steps) over duration_s (0 = the road's default). `type` overrides config.road.type if
/// not empty.
RoadInput MakeRoadInput(const Config& config, const std::string& type, double dt_s, double duration_s,
                        uint64_t seed, int output_stride);

/// The road of a measured profile driven at v0 (m/s), as MakeRoadInput builds it for type
/// "profile" (the profile's samples given, not read from [road] file).
RoadInput ProfileRoadInput(const roads::RoadProfile& profile, double v0_m_per_s, int p, double dt_s, double duration_s,
                           int output_stride);

}  // namespace tausynth::contract

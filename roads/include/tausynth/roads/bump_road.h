#pragma once
/// \file bump_road.h
/// The isolated bump of Eq. (30):
///   z_r(t) = (a/2) (1 − cos(2π v0 t / l))   for 0 <= t <= l/v0,   0 otherwise,
/// and its time derivative, the road velocity w(t) = ż_r(t) that drives the plant (../shared/paper/NOTES.md item 7):
///   w(t) = (a/2) (2π v0 / l) sin(2π v0 t / l)   for 0 <= t <= l/v0,   0 otherwise.
/// Both are continuous; w has a kink at the two ends of the bump.

#include <string>

namespace tausynth::roads {

/// Parameters of Eq. (30). Defaults are the paper's (Section 5.1): a = 0.1 m, l = 2 m,
/// v0 = 45 km/h = 12.5 m/s.
struct BumpRoadParams {
  double height_m = 0.1;       ///< a, bump height
  double length_m = 2.0;       ///< l, bump length along the road
  double v0_m_per_s = 12.5;    ///< forward speed of the vehicle
  /// All three finite and > 0.
  bool IsValid(std::string* why) const;
};

/// The bump as a function of time.
class BumpRoad {
 public:
  /// Throws std::invalid_argument (naming the field) if the parameters are invalid.
  explicit BumpRoad(const BumpRoadParams& params);

  const BumpRoadParams& params() const { return params_; }
  /// Time taken to cross the bump, l / v0, in s.
  double duration_s() const { return duration_s_; }
  /// Road elevation z_r(t), m. Zero for t < 0 and t > l/v0.
  double zr_m(double t_s) const;
  /// Road velocity w(t) = ż_r(t), m/s. Zero for t < 0 and t > l/v0.
  double w_m_per_s(double t_s) const;

 private:
  BumpRoadParams params_;
  double duration_s_;
  double omega_rad_s_;  // 2π v0 / l
};

}  // namespace tausynth::roads

#include "tausynth/roads/bump_road.h"

#include <cmath>
#include <stdexcept>

#include "tausynth/roads/pi.h"

namespace tausynth::roads {

bool BumpRoadParams::IsValid(std::string* why) const {
  auto bad = [&](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0.0) {
      if (why) *why = std::string(name) + " must be a finite number > 0";
      return true;
    }
    return false;
  };
  return !(bad("height_m", height_m) || bad("length_m", length_m) || bad("v0_m_per_s", v0_m_per_s));
}

BumpRoad::BumpRoad(const BumpRoadParams& params) : params_(params) {
  std::string why;
  if (!params.IsValid(&why)) throw std::invalid_argument("BumpRoadParams: " + why);
  duration_s_ = params.length_m / params.v0_m_per_s;
  omega_rad_s_ = 2.0 * kPi * params.v0_m_per_s / params.length_m;
}

double BumpRoad::zr_m(double t) const {
  if (t < 0.0 || t > duration_s_) return 0.0;
  return 0.5 * params_.height_m * (1.0 - std::cos(omega_rad_s_ * t));  // Eq. (30)
}

double BumpRoad::w_m_per_s(double t) const {
  if (t < 0.0 || t > duration_s_) return 0.0;
  return 0.5 * params_.height_m * omega_rad_s_ * std::sin(omega_rad_s_ * t);  // d/dt of Eq. (30)
}

}  // namespace tausynth::roads

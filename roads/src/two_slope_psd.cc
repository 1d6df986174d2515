#include "tausynth/roads/two_slope_psd.h"

#include <cmath>

namespace tausynth::roads {

double TwoSlopePsd::operator()(double Omega) const {
  if (!(Omega > 0.0)) return 0.0;
  const double r = Omega / Omega0_rad_per_m;
  return Sg0_m3 * std::pow(r, Omega <= Omega0_rad_per_m ? -n1 : -n2);  // Eq. (31)
}

bool TwoSlopePsd::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(Sg0_m3) || Sg0_m3 <= 0) return fail("Sg0 must be a finite number > 0 (m^3)");
  if (!std::isfinite(Omega0_rad_per_m) || Omega0_rad_per_m <= 0) return fail("Omega0 must be a finite number > 0 (rad/m)");
  if (!std::isfinite(n1)) return fail("n1 must be finite");
  if (!std::isfinite(n2)) return fail("n2 must be finite");
  return true;
}

}  // namespace tausynth::roads

#pragma once
/// \file two_slope_psd.h
/// The paper's road displacement PSD, Eq. (31):
///   S_g(Ω) = S_g(Ω0) (Ω/Ω0)^(−n1) for Ω <= Ω0,   S_g(Ω0) (Ω/Ω0)^(−n2) for Ω >= Ω0.
/// Units (../shared/paper/NOTES.md item 2): Ω, Ω0 spatial angular frequency in rad/m; S_g in m³ (m² per rad/m).

#include <string>

namespace tausynth::roads {

struct TwoSlopePsd {
  double Sg0_m3 = 256e-6;                            ///< S_g(Ω0), m³ (paper, Section 5.2)
  double n1 = 2.0;                                   ///< slope below Ω0
  double n2 = 1.5;                                   ///< slope above Ω0
  double Omega0_rad_per_m = 0.15915494309189535;     ///< Ω0 = 1/(2π) rad/m

  /// S_g(Ω) in m³ for Ω > 0 (rad/m). Ω <= 0 gives 0.
  double operator()(double Omega_rad_per_m) const;
  /// Sg0 > 0, Ω0 > 0, slopes finite.
  bool IsValid(std::string* why) const;
};

}  // namespace tausynth::roads

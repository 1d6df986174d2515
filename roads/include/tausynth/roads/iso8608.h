#pragma once
/// \file iso8608.h
/// ISO 8608 road roughness classes A–H, and conversions between ISO 8608's parameterisation and
/// the paper's (Eq. 31).
///
/// ISO 8608 gives the displacement PSD per spatial frequency n (cycle/m):
///   G_d(n) = G_d(n0) (n/n0)^(−w),   n0 = 0.1 cycle/m,  waviness w = 2,  G_d in m³ (m² per cycle/m).
/// Class reference values G_d(n0): A 16e−6, B 64e−6, C 256e−6, D 1024e−6, E 4096e−6,
/// F 16384e−6, G 65536e−6, H 262144e−6 m³ (each a factor 4 above the previous one). Each reference
/// value is the geometric mean of its class range; the class bounds are the geometric means
/// between neighbouring reference values (×/÷ 2), e.g. class A spans [8e−6, 32e−6) m³.
///
/// The paper's Eq. (31) uses the angular spatial frequency Ω = 2πn (rad/m) and S_g(Ω) in m³
/// (m² per rad/m, ../shared/paper/NOTES.md item 2). Both describe the same variance, ∫G_d dn = ∫S_g dΩ, so
///   S_g(Ω) = G_d(Ω/2π) / (2π).
///
/// Paper convention (../shared/paper/NOTES.md item 4). The paper calls S_g(Ω0) = 16, 64, 256, 1024 × 10⁻⁶ m³ at
/// Ω0 = 1/(2π) rad/m road "grades" B, C, D, E. Those numbers are ISO 8608's reference values of
/// classes A–D, but ISO applies them to G_d at n0 = 0.1 cycle/m (Ω = 0.628 rad/m, and per cycle/m),
/// not to S_g at Ω = 0.159 rad/m. The two do not describe the same road: a paper "grade D" road
/// (S_g(Ω0) = 256e−6 m³, n2 = 1.5) has G_d(n0) = 2π·S_g(2π·0.1) = 2π·256e−6·(0.628/0.159)^−1.5
/// ≈ 2.05e−4 m³, i.e. ISO class C. PaperRoadPsd() reproduces the paper as printed; Iso8608Psd()
/// and ClassifyIso8608() follow the standard.

#include <string>
#include <utility>

#include "tausynth/roads/two_slope_psd.h"

namespace tausynth::roads {

/// ISO 8608 reference spatial frequency n0, cycle/m.
inline constexpr double kIso8608N0_cycles_per_m = 0.1;
/// ISO 8608 waviness w (the slope of G_d on both sides of n0).
inline constexpr double kIso8608Waviness = 2.0;
/// The paper's reference frequency Ω0 = 1/(2π) rad/m (Eq. 31).
inline constexpr double kPaperOmega0_rad_per_m = 0.15915494309189535;

/// ISO 8608 road classes, from very good (A) to very poor (H).
enum class Iso8608Class { kA, kB, kC, kD, kE, kF, kG, kH };
inline constexpr int kNumIso8608Classes = 8;

/// "A" … "H".
std::string ToString(Iso8608Class c);
/// Accepts "A" … "H" (case-insensitive, optionally prefixed "k" as in "kA").
/// Throws std::invalid_argument for anything else.
Iso8608Class Iso8608ClassFromString(const std::string& s);
/// The class with index 0 (A) … 7 (H). Throws std::invalid_argument outside [0, 7].
Iso8608Class Iso8608ClassFromIndex(int index);
inline int Iso8608ClassIndex(Iso8608Class c) { return static_cast<int>(c); }

/// The reference value G_d(n0) of a class, m³ (16e−6 · 4^index).
double Iso8608Gd0_m3(Iso8608Class c);
/// The class range [lower, upper) of G_d(n0), m³: the geometric means with the neighbouring
/// reference values (reference / 2, reference · 2). A's lower and H's upper bound follow the
/// same rule (8e−6 and 524288e−6 m³); ClassifyIso8608 still maps anything below A to A and
/// anything above H to H.
std::pair<double, double> Iso8608Bounds_m3(Iso8608Class c);
/// The class whose range holds G_d(n0) (m³). Values below class A's range give A, above H's give H.
/// Throws std::invalid_argument unless Gd_n0_m3 is finite and > 0.
Iso8608Class ClassifyIso8608(double Gd_n0_m3);

/// ISO 8608 displacement PSD of a class, G_d(n) = G_d(n0) (n/n0)^(−w), m³, for n > 0 (cycle/m).
double Iso8608Gd_m3(Iso8608Class c, double n_cycles_per_m);

/// Ω (rad/m) = 2π n (cycle/m).
double OmegaFromN(double n_cycles_per_m);
/// n (cycle/m) = Ω (rad/m) / 2π.
double NFromOmega(double Omega_rad_per_m);
/// S_g (m³ per rad/m, Eq. 31 convention) from G_d (m³ per cycle/m) at the same frequency:
/// S_g(Ω) = G_d(n) / (2π).
double SgFromGd(double Gd_m3);
/// G_d (per cycle/m) from S_g (per rad/m): G_d(n) = 2π S_g(2πn).
double GdFromSg(double Sg_m3);

/// An ISO 8608 class as the paper's two-slope PSD (Eq. 31): n1 = n2 = w = 2 and
/// S_g(Ω0) = G_d(n0)/(2π) · (Ω0 / (2π n0))^(−w), so that the two agree at every frequency.
/// Throws std::invalid_argument unless Omega0_rad_per_m is finite and > 0.
TwoSlopePsd Iso8608Psd(Iso8608Class c, double Omega0_rad_per_m = kPaperOmega0_rad_per_m);
/// G_d(n0) of any Eq. (31) PSD, m³: 2π · psd(2π n0). Throws std::invalid_argument for an
/// invalid psd.
double Iso8608Gd0_m3(const TwoSlopePsd& psd);
/// The ISO 8608 class of any Eq. (31) PSD, judged (as the standard does) by G_d(n0).
Iso8608Class ClassifyIso8608(const TwoSlopePsd& psd);

/// The paper's road "grades" (Section 5.2, labelled after ISO 2631 by the paper), as printed:
/// grade B 16e−6, C 64e−6, D 256e−6, E 1024e−6 m³ of S_g at Ω0 = 1/(2π) rad/m, n1 = 2,
/// n2 = 1.5. These are NOT ISO 8608 classes (see the file comment). Accepts 'B' … 'E'
/// (case-insensitive); throws std::invalid_argument otherwise.
TwoSlopePsd PaperRoadPsd(char paper_grade);

}  // namespace tausynth::roads

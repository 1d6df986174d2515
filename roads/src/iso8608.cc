#include "tausynth/roads/iso8608.h"

#include <cctype>
#include <cmath>
#include <stdexcept>

#include "tausynth/roads/pi.h"

namespace tausynth::roads {
namespace {
constexpr double kGdA_m3 = 16e-6;  // class A reference; each next class is ×4
}  // namespace

std::string ToString(Iso8608Class c) {
  const int i = Iso8608ClassIndex(c);
  if (i < 0 || i >= kNumIso8608Classes) return "?";
  return std::string(1, static_cast<char>('A' + i));
}

Iso8608Class Iso8608ClassFromIndex(int index) {
  if (index < 0 || index >= kNumIso8608Classes)
    throw std::invalid_argument("Iso8608Class index must be in [0, 7], got " + std::to_string(index));
  return static_cast<Iso8608Class>(index);
}

Iso8608Class Iso8608ClassFromString(const std::string& s) {
  std::string t = s;
  if (t.size() == 2 && (t[0] == 'k' || t[0] == 'K')) t = t.substr(1);
  if (t.size() == 1) {
    const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(t[0])));
    if (u >= 'A' && u <= 'H') return static_cast<Iso8608Class>(u - 'A');
  }
  throw std::invalid_argument("unknown ISO 8608 class '" + s + "' (expected A ... H)");
}

double Iso8608Gd0_m3(Iso8608Class c) {
  return kGdA_m3 * std::pow(4.0, Iso8608ClassIndex(Iso8608ClassFromIndex(Iso8608ClassIndex(c))));
}

std::pair<double, double> Iso8608Bounds_m3(Iso8608Class c) {
  // Geometric mean of neighbours a factor 4 apart: a factor 2 either way.
  const double g = Iso8608Gd0_m3(c);
  return {g / 2.0, g * 2.0};
}

Iso8608Class ClassifyIso8608(double Gd_n0_m3) {
  if (!std::isfinite(Gd_n0_m3) || Gd_n0_m3 <= 0)
    throw std::invalid_argument("ClassifyIso8608: Gd_n0_m3 must be finite and > 0");
  // index = round(log4(G/G_A)) puts the bounds at G_A·4^(k±1/2) = reference ×/÷ 2.
  // floor(x + 0.5) makes each range closed below, open above.
  const double x = std::log(Gd_n0_m3 / kGdA_m3) / std::log(4.0);
  int k = static_cast<int>(std::floor(x + 0.5));
  // Guard the exact bounds against rounding in the logarithms.
  if (k >= 0 && k < kNumIso8608Classes) {
    const auto b = Iso8608Bounds_m3(static_cast<Iso8608Class>(k));
    if (Gd_n0_m3 < b.first) --k;
    else if (Gd_n0_m3 >= b.second) ++k;
  }
  if (k < 0) k = 0;
  if (k >= kNumIso8608Classes) k = kNumIso8608Classes - 1;
  return static_cast<Iso8608Class>(k);
}

double Iso8608Gd_m3(Iso8608Class c, double n) {
  if (!(n > 0)) return 0.0;
  return Iso8608Gd0_m3(c) * std::pow(n / kIso8608N0_cycles_per_m, -kIso8608Waviness);
}

double OmegaFromN(double n) { return kTwoPi * n; }
double NFromOmega(double Omega) { return Omega / kTwoPi; }
double SgFromGd(double Gd) { return Gd / kTwoPi; }
double GdFromSg(double Sg) { return Sg * kTwoPi; }

TwoSlopePsd Iso8608Psd(Iso8608Class c, double Omega0) {
  if (!std::isfinite(Omega0) || Omega0 <= 0)
    throw std::invalid_argument("Iso8608Psd: Omega0_rad_per_m must be finite and > 0");
  TwoSlopePsd p;
  p.n1 = kIso8608Waviness;
  p.n2 = kIso8608Waviness;
  p.Omega0_rad_per_m = Omega0;
  const double Omega_iso0 = OmegaFromN(kIso8608N0_cycles_per_m);
  // S_g(Ω0) = G_d(Ω0/2π)/(2π) = G_d(n0)/(2π) · (Ω0/Ω_iso0)^(−w).
  p.Sg0_m3 = SgFromGd(Iso8608Gd0_m3(c)) * std::pow(Omega0 / Omega_iso0, -kIso8608Waviness);
  return p;
}

double Iso8608Gd0_m3(const TwoSlopePsd& psd) {
  std::string why;
  if (!psd.IsValid(&why)) throw std::invalid_argument("Iso8608Gd0_m3: psd: " + why);
  return GdFromSg(psd(OmegaFromN(kIso8608N0_cycles_per_m)));
}

Iso8608Class ClassifyIso8608(const TwoSlopePsd& psd) { return ClassifyIso8608(Iso8608Gd0_m3(psd)); }

TwoSlopePsd PaperRoadPsd(char grade) {
  const char u = static_cast<char>(std::toupper(static_cast<unsigned char>(grade)));
  if (u < 'B' || u > 'E')
    throw std::invalid_argument(std::string("PaperRoadPsd: paper_grade must be B, C, D or E, got '") +
                                grade + "'");
  TwoSlopePsd p;  // n1 = 2, n2 = 1.5, Ω0 = 1/(2π): Section 5.2
  p.Sg0_m3 = 16e-6 * std::pow(4.0, u - 'B');
  p.n1 = 2.0;
  p.n2 = 1.5;
  p.Omega0_rad_per_m = kPaperOmega0_rad_per_m;
  return p;
}

}  // namespace tausynth::roads

#include "tausynth/roads/harmonic_road.h"

#include <cmath>
#include <complex>
#include <cstdio>
#include <iomanip>
#include <mutex>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fftw3.h>

#include "tausynth/roads/atomic_file.h"
#include "tausynth/roads/enum_string.h"
#include "tausynth/roads/pi.h"

namespace tausynth::roads {
namespace {

// FFTW's planner is not thread-safe (fftw_execute is). Monte Carlo samples roads from several
// threads, so planning and destruction are serialised.
std::mutex& FftwPlannerMutex() {
  static std::mutex m;
  return m;
}

void CheckParams(const HarmonicRoadParams& p) {
  std::string why;
  if (!p.IsValid(&why)) throw std::invalid_argument("HarmonicRoadParams: " + why);
}

}  // namespace

std::string ToString(SamplerMethod m) {
  switch (m) {
    case SamplerMethod::kAuto: return "auto";
    case SamplerMethod::kFft: return "fft";
    case SamplerMethod::kPhasor: return "phasor";
    case SamplerMethod::kDirect: return "direct";
  }
  return "unknown";
}

SamplerMethod SamplerMethodFromString(const std::string& s) {
  return EnumFromString(s,
                        {SamplerMethod::kAuto, SamplerMethod::kFft, SamplerMethod::kPhasor,
                         SamplerMethod::kDirect},
                        ToString, "SamplerMethod");
}

double HarmonicRoadParams::base_omega_rad_s() const { return kTwoPi / length_m * v0_m_per_s; }

bool HarmonicRoadParams::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string psd_why;
  if (!psd.IsValid(&psd_why)) return fail("psd: " + psd_why);
  if (!std::isfinite(v0_m_per_s) || v0_m_per_s <= 0) return fail("v0_m_per_s must be a finite number > 0");
  if (!std::isfinite(length_m) || length_m <= 0) return fail("length_m must be a finite number > 0");
  if (harmonics < 1) return fail("harmonics must be >= 1");
  return true;
}

Eigen::VectorXd HarmonicAmplitudes(const HarmonicRoadParams& p) {
  CheckParams(p);
  const double dOmega = kTwoPi / p.length_m;  // ΔΩ = 2π/l, rad/m
  Eigen::VectorXd s(p.harmonics);
  for (int n = 1; n <= p.harmonics; ++n)
    s(n - 1) = std::sqrt(2.0 * p.psd(n * dOmega) * dOmega);  // Eq. (32): s_n = sqrt(2 S_g(nΔΩ) ΔΩ)
  return s;
}

Eigen::VectorXd HarmonicFrequencies(const HarmonicRoadParams& p) {
  CheckParams(p);
  const double w0 = p.base_omega_rad_s();
  Eigen::VectorXd w(p.harmonics);
  for (int n = 1; n <= p.harmonics; ++n) w(n - 1) = n * w0;
  return w;
}

Eigen::VectorXd DrawPhases(int count, std::uint64_t seed) {
  if (count < 0) throw std::invalid_argument("DrawPhases: count must be >= 0");
  std::mt19937_64 gen(seed);
  Eigen::VectorXd phi(count);
  // Not std::uniform_real_distribution: its algorithm is left to the library, and a seeded road
  // has to be the same everywhere.
  for (int i = 0; i < count; ++i) phi(i) = kTwoPi * static_cast<double>(gen() >> 11) * 0x1.0p-53;
  return phi;
}

HarmonicRoad::HarmonicRoad(const HarmonicRoadParams& params, std::uint64_t seed) : params_(params) {
  CheckParams(params);
  phases_rad_ = DrawPhases(params.harmonics, seed);
  Init();
}

HarmonicRoad::HarmonicRoad(const HarmonicRoadParams& params, Eigen::VectorXd phases_rad)
    : params_(params), phases_rad_(std::move(phases_rad)) {
  CheckParams(params);
  if (phases_rad_.size() != params.harmonics)
    throw std::invalid_argument("HarmonicRoad: phases_rad must have params.harmonics entries");
  if (!phases_rad_.allFinite()) throw std::invalid_argument("HarmonicRoad: phases_rad must be finite");
  Init();
}

void HarmonicRoad::Init() {
  amplitudes_m_ = HarmonicAmplitudes(params_);
  omegas_rad_s_ = HarmonicFrequencies(params_);
}

void HarmonicRoad::Coefficients(RoadQuantity q, Eigen::VectorXd* a, Eigen::VectorXd* psi) const {
  if (q == RoadQuantity::kElevation) {
    // s sin(θ) = s cos(θ − π/2)
    *a = amplitudes_m_;
    *psi = phases_rad_.array() - 0.5 * kPi;
  } else {
    // d/dt s sin(nω0 t + φ) = s nω0 cos(nω0 t + φ)
    *a = amplitudes_m_.cwiseProduct(omegas_rad_s_);
    *psi = phases_rad_;
  }
}

double HarmonicRoad::zr_m(double t) const {
  double z = 0.0;
  for (int i = 0; i < amplitudes_m_.size(); ++i)
    z += amplitudes_m_(i) * std::sin(omegas_rad_s_(i) * t + phases_rad_(i));  // Eq. (32)
  return z;
}

double HarmonicRoad::w_m_per_s(double t) const {
  double w = 0.0;
  for (int i = 0; i < amplitudes_m_.size(); ++i)
    w += amplitudes_m_(i) * omegas_rad_s_(i) * std::cos(omegas_rad_s_(i) * t + phases_rad_(i));
  return w;
}

bool HarmonicRoad::PeriodInSteps(double h_s, long* M) const {
  if (!(h_s > 0.0) || !std::isfinite(h_s)) return false;
  const double r = period_s() / h_s;
  const double rr = std::round(r);
  if (rr < 1.0 || std::abs(r - rr) > 1e-9 * r) return false;
  if (M) *M = static_cast<long>(rr);
  return true;
}

Eigen::VectorXd HarmonicRoad::SamplePeriod(RoadQuantity q, long M) const {
  if (M < 1) throw std::invalid_argument("SamplePeriod: M must be >= 1");
  Eigen::VectorXd a, psi;
  Coefficients(q, &a, &psi);
  // x_k = Σ_n a_n cos(2π n k / M + ψ_n). FFTW's c2r computes
  //   x_k = Y_0 + Y_{M/2} (−1)^k + 2 Re Σ_{0<j<M/2} Y_j e^{2πi jk/M},
  // so harmonic n goes to bin r = n mod M (folded to M − r with the conjugate above M/2) with
  // Y_r = a/2 e^{iψ}, or to the purely real bins 0 and M/2 with a cos ψ.
  const long nbins = M / 2 + 1;
  fftw_complex* Y = static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * nbins));
  double* x = static_cast<double*>(fftw_malloc(sizeof(double) * M));
  if (!Y || !x) {
    fftw_free(Y);
    fftw_free(x);
    throw std::bad_alloc();
  }
  for (long j = 0; j < nbins; ++j) Y[j][0] = Y[j][1] = 0.0;
  for (int i = 0; i < a.size(); ++i) {
    const long n = i + 1;
    long r = n % M;
    double ps = psi(i);
    if (2 * r > M) {
      r = M - r;
      ps = -ps;
    }
    if (r == 0 || 2 * r == M) {
      Y[r][0] += a(i) * std::cos(ps);
    } else {
      Y[r][0] += 0.5 * a(i) * std::cos(ps);
      Y[r][1] += 0.5 * a(i) * std::sin(ps);
    }
  }
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    plan = fftw_plan_dft_c2r_1d(static_cast<int>(M), Y, x, FFTW_ESTIMATE);
  }
  fftw_execute(plan);
  Eigen::VectorXd out = Eigen::Map<Eigen::VectorXd>(x, M);
  {
    std::lock_guard<std::mutex> lock(FftwPlannerMutex());
    fftw_destroy_plan(plan);
  }
  fftw_free(Y);
  fftw_free(x);
  return out;
}

void HarmonicRoad::Sample(RoadQuantity q, double t0, double h, Eigen::Ref<Eigen::VectorXd> out,
                          SamplerMethod method) const {
  if (!(h > 0.0) || !std::isfinite(h)) throw std::invalid_argument("Sample: h_s must be finite and > 0");
  if (!std::isfinite(t0)) throw std::invalid_argument("Sample: t0_s must be finite");
  const long count = static_cast<long>(out.size());
  if (count == 0) return;
  long M = 0;
  const bool periodic = PeriodInSteps(h, &M);
  if (method == SamplerMethod::kAuto) method = periodic ? SamplerMethod::kFft : SamplerMethod::kPhasor;
  if (method == SamplerMethod::kFft && !periodic)
    throw std::invalid_argument("Sample: kFft needs h_s to divide the period");

  Eigen::VectorXd a, psi;
  Coefficients(q, &a, &psi);
  const int N = static_cast<int>(a.size());
  // Phases at t0, reduced modulo 2π so that long runs keep full precision.
  Eigen::VectorXd psi0(N);
  for (int i = 0; i < N; ++i) psi0(i) = std::fmod(omegas_rad_s_(i) * t0, kTwoPi) + psi(i);

  if (method == SamplerMethod::kFft) {
    // The road shifted by t0 is the same sum with phases psi0; one period, then tiling.
    Eigen::VectorXd shifted_phase = phases_rad_ + (psi0 - psi);
    HarmonicRoad shifted(params_, shifted_phase);
    const Eigen::VectorXd per = shifted.SamplePeriod(q, M);
    for (long k = 0, j = 0; k < count; ++k) {
      out(k) = per(j);
      if (++j == M) j = 0;
    }
    return;
  }
  if (method == SamplerMethod::kDirect) {
    for (long k = 0; k < count; ++k) {
      const double t = static_cast<double>(k) * h;
      double s = 0.0;
      for (int i = 0; i < N; ++i) s += a(i) * std::cos(std::fmod(omegas_rad_s_(i) * t, kTwoPi) + psi0(i));
      out(k) = s;
    }
    return;
  }
  // kPhasor: z_n ← z_n e^{j n ω0 h}; the rotation error grows linearly, so every kAnchor samples
  // z_n is recomputed from its exact phase.
  constexpr long kAnchor = 256;
  std::vector<double> zr(N), zi(N), rr(N), ri(N);
  for (int i = 0; i < N; ++i) {
    const double dth = std::fmod(omegas_rad_s_(i) * h, kTwoPi);
    rr[i] = std::cos(dth);
    ri[i] = std::sin(dth);
  }
  for (long k = 0; k < count; ++k) {
    if (k % kAnchor == 0) {
      const double t = static_cast<double>(k) * h;
      for (int i = 0; i < N; ++i) {
        const double th = std::fmod(omegas_rad_s_(i) * t, kTwoPi) + psi0(i);
        zr[i] = a(i) * std::cos(th);
        zi[i] = a(i) * std::sin(th);
      }
    }
    double s = 0.0;
    for (int i = 0; i < N; ++i) {
      s += zr[i];
      const double nr = zr[i] * rr[i] - zi[i] * ri[i];
      zi[i] = zr[i] * ri[i] + zi[i] * rr[i];
      zr[i] = nr;
    }
    out(k) = s;
  }
}

Eigen::VectorXd HarmonicRoad::Sample(RoadQuantity q, double t0_s, double h_s, long count,
                                     SamplerMethod method) const {
  if (count < 0) throw std::invalid_argument("Sample: count must be >= 0");
  Eigen::VectorXd out(count);
  Sample(q, t0_s, h_s, Eigen::Ref<Eigen::VectorXd>(out), method);
  return out;
}

void HarmonicRoad::WriteCsv(std::ostream& os, double duration_s, double dt_s) const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) throw std::invalid_argument("WriteCsv: dt_s must be finite and > 0");
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s))
    throw std::invalid_argument("WriteCsv: duration_s must be finite and >= 0");
  const long count = std::lround(duration_s / dt_s) + 1;
  const Eigen::VectorXd z = Sample(RoadQuantity::kElevation, 0.0, dt_s, count);
  const Eigen::VectorXd w = Sample(RoadQuantity::kVelocity, 0.0, dt_s, count);
  os << "t_s,zr_m,w_m_per_s\n";
  char line[96];
  for (long k = 0; k < count; ++k) {
    std::snprintf(line, sizeof line, "%.9g,%.12g,%.12g\n", static_cast<double>(k) * dt_s, z(k), w(k));
    os << line;
  }
}

void HarmonicRoad::WriteCsv(const std::string& path, double duration_s, double dt_s) const {
  std::ostringstream os;
  WriteCsv(os, duration_s, dt_s);
  WriteFileAtomic(path, os.str());
}

}  // namespace tausynth::roads

#include "tausynth/contract/road_input.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tausynth/contract/errors.h"
#include "tausynth/contract/common.h"
#include "tausynth/roads/bump_road.h"
#include "tausynth/roads/harmonic_road.h"
#include "tausynth/roads/road_profile_io.h"

namespace tausynth::contract {
namespace {

// Samples of the first disturbance at spacing h (the others zero), as the simulator takes them.
sim::Disturbance FromFirstChannel(const Eigen::VectorXd& w, int p, double h, bool periodic) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(p, w.size());
  s.row(0) = w.transpose();
  return sim::Disturbance::FromSamples(std::move(s), h, periodic);
}

// S samples of p channels at spacing h over T: refused with the figure (not std::bad_alloc) when
// they would not fit in memory.
void CheckSamples(double S, int p, double dt_s, double T) {
  const double bytes = 8.0 * S * (p + 1);
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  const double limit = std::min(4.0 * 1024 * 1024 * 1024, pages > 0 && page > 0 ? 0.5 * double(pages) * double(page) : 4e9);
  if (!(bytes <= limit)) {
    char b[256];
    std::snprintf(b, sizeof b, "--dt %g s over %g s needs about %.3g GB for the road samples (more than the %.3g GB allowed); "
                  "give a larger --dt or a shorter run", dt_s, T, bytes / 1e9, limit / 1e9);
    throw UsageError(b);
  }
}

}  // namespace

RoadInput ProfileRoadInput(const roads::RoadProfile& prof, double v0, int p, double dt_s, double duration_s,
                           int output_stride) {
  RoadInput r;
  r.type = "profile";
  const double h = 0.5 * dt_s;
  r.default_duration_s = prof.length_m() / v0;
  const double T = duration_s > 0 ? duration_s : r.default_duration_s;
  // z_r(t) = z(x0 + v0 t), linear between samples; w = v0 dz/dx from central differences.
  const long N = static_cast<long>(prof.size());
  auto elevation = [&](double x) {
    const double u = (x - prof.x0_m) / prof.dx_m;
    if (u <= 0) return prof.z_m.front();
    if (u >= N - 1) return prof.z_m.back();
    const long i = static_cast<long>(u);
    const double f = u - i;
    return (1 - f) * prof.z_m[i] + f * prof.z_m[i + 1];
  };
  auto slope = [&](double x) {
    const double d = prof.dx_m;
    return (elevation(x + 0.5 * d) - elevation(x - 0.5 * d)) / d;
  };
  CheckSamples(std::ceil(T / h) + 2, p, dt_s, T);
  const long S = static_cast<long>(std::ceil(T / h)) + 2;
  Eigen::VectorXd w(S);
  for (long i = 0; i < S; ++i) {
    const double x = prof.x0_m + v0 * i * h;
    w[i] = (x - prof.x0_m) / prof.dx_m >= N - 1 ? 0.0 : v0 * slope(x);
  }
  r.w = FromFirstChannel(w, p, h, false);
  const long K = static_cast<long>(std::floor(T / dt_s + 1e-9)) / output_stride + 1;
  r.zr_m.resize(K);
  for (long k = 0; k < K; ++k) r.zr_m[k] = elevation(prof.x0_m + v0 * k * output_stride * dt_s);
  return r;
}

RoadInput MakeRoadInput(const Config& config, const std::string& type_in, double dt_s, double duration_s,
                        uint64_t seed, int output_stride) {
  RoadInput r;
  r.type = type_in.empty() ? config.road.type : type_in;
  const int p = config.plant.dynamics.p();
  const double h = 0.5 * dt_s;
  if (r.type == "bump") {
    roads::BumpRoadParams bp;
    if (config.road.type == "bump") {
      bp.height_m = config.road.bump_height_m;
      bp.length_m = config.road.bump_length_m;
      bp.v0_m_per_s = config.road.bump_speed_m_s;
    }
    const roads::BumpRoad bump(bp);
    r.default_duration_s = 3.0;
    const double T = duration_s > 0 ? duration_s : r.default_duration_s;
    CheckSamples(std::ceil(T / h) + 2, p, dt_s, T);
    const long S = static_cast<long>(std::ceil(T / h)) + 2;
    Eigen::VectorXd w(S);
    for (long i = 0; i < S; ++i) w[i] = bump.w_m_per_s(i * h);
    r.w = FromFirstChannel(w, p, h, false);
    const long K = static_cast<long>(std::floor(T / dt_s + 1e-9)) / output_stride + 1;
    r.zr_m.resize(K);
    for (long k = 0; k < K; ++k) r.zr_m[k] = bump.zr_m(k * output_stride * dt_s);
  } else if (r.type == "random") {
    const roads::HarmonicRoadParams hp = HarmonicRoadFromConfig(config.road);
    std::string why;
    if (!hp.IsValid(&why)) throw UsageError("[road]: " + why);
    const roads::HarmonicRoad road(hp, seed);
    r.seed = seed;
    r.default_duration_s = config.road.duration_s;
    const double T = duration_s > 0 ? duration_s : r.default_duration_s;
    CheckSamples(std::ceil(T / h) + 2, p, dt_s, T);
    const long S = static_cast<long>(std::ceil(T / h)) + 2;
    r.w = FromFirstChannel(road.Sample(roads::RoadQuantity::kVelocity, 0.0, h, S), p, h, false);
    const long K = static_cast<long>(std::floor(T / dt_s + 1e-9)) / output_stride + 1;
    r.zr_m = road.Sample(roads::RoadQuantity::kElevation, 0.0, output_stride * dt_s, K);
  } else if (r.type == "profile") {
    if (config.road.profile_path.empty())
      throw InputError(config.path, config.road.line, "road.file", "road type \"profile\" needs file = \"profile.csv\"");
    roads::ProfileCsvOptions po;
    po.speed_m_per_s = config.road.speed_m_s;
    std::vector<std::string> warnings;
    const roads::RoadProfile prof = roads::ReadProfileCsv(config.road.profile_path, po, &warnings);
    const RoadInput pr = ProfileRoadInput(prof, config.road.speed_m_s, p, dt_s, duration_s, output_stride);
    r.w = pr.w;
    r.zr_m = pr.zr_m;
    r.default_duration_s = pr.default_duration_s;
  } else {
    throw UsageError("--road: unknown road type '" + r.type + "' (expected bump, random or profile)");
  }
  const std::string section = config.road.type == "fitted" ? "random" : config.road.type;
  if (!type_in.empty() && config.road.line > 0 && type_in != section) {
    const RoadConfig d;
    char b[400];
    if (r.type == "bump")
      std::snprintf(b, sizeof b, "the bump's default parameters a = %g m, l = %g m, v0 = %g m/s (Eq. 30)",
                    d.bump_height_m, d.bump_length_m, d.bump_speed_m_s);
    else
      std::snprintf(b, sizeof b, "the random road's default parameters Sg0 = %g m^3, n1 = %g, n2 = %g, Omega0 = %g rad/m, "
                    "v0 = %g m/s, l = %g m, Nf = %d, T = %g s (Eqs. 31-32)", d.psd.Sg0_m3, d.psd.n1, d.psd.n2,
                    d.psd.Omega0_rad_per_m, d.speed_m_s, d.segment_length_m, d.harmonics, d.duration_s);
    r.note = "--road " + r.type + " overrides the [road] section at " + config.path + ":" + std::to_string(config.road.line) +
             " (type \"" + config.road.type + "\"), whose keys are for that road: this run uses " + b;
  }
  return r;
}

}  // namespace tausynth::contract

// tausynth road: road profiles and road models.
//   road generate   a sampled spatial profile from a PSD (Eq. 31, or an ISO 8608 class), or the
//                   time series of Eq. (32) at speed v0, as CSV
//   road fit FILE   the Welch PSD of a measured profile and a Ceres fit of (S_g(Ω0), n1, n2) in
//                   log-log, with standard errors and the ISO 8608 class

#include <cmath>
#include <cstdio>
#include <sstream>

#include "app.h"
#include "command_support.h"
#include "tausynth/contract/errors.h"
#include "tausynth/contract/output.h"
#include "tausynth/contract/road_fit_json.h"
#include "output_paths.h"
#include "tausynth/roads/harmonic_road.h"
#include "tausynth/roads/iso8608.h"
#include "tausynth/roads/psd_fit.h"
#include "tausynth/roads/road_profile.h"
#include "tausynth/roads/road_profile_io.h"

namespace tausynth::cli {
namespace {

struct GenerateOptions {
  CommonOptions common;
  double Sg0 = 256e-6, n1 = 2.0, n2 = 1.5, Omega0 = 0.15915494309189535;
  std::string iso;
  double length_m = 1000, dx_m = 0.05;
  uint64_t seed = 1;
  bool time_series = false;
  double v0 = 20, l = 100, duration_s = 100, dt_s = 1e-3;
  int harmonics = 200;
};

struct FitOptions {
  CommonOptions common;
  std::string profile, columns = "auto", loss = "huber";
  double v0 = 0, Omega0 = 0.15915494309189535;
  std::vector<double> band;
  double segment_m = 0;
  bool no_despike = false;
};

roads::TwoSlopePsd PsdOf(const GenerateOptions& o) {
  if (!o.iso.empty()) {
    try {
      return roads::Iso8608Psd(roads::Iso8608ClassFromString(o.iso), o.Omega0);
    } catch (const std::invalid_argument&) {
      throw UsageError("--iso: expected a class A-H, got '" + o.iso + "'");
    }
  }
  roads::TwoSlopePsd p;
  p.Sg0_m3 = o.Sg0;
  p.n1 = o.n1;
  p.n2 = o.n2;
  p.Omega0_rad_per_m = o.Omega0;
  std::string why;
  if (!p.IsValid(&why)) throw UsageError(why);
  return p;
}

int RunGenerate(const GenerateOptions& o) {
  const GivenFlags& given = o.common.given;
  CheckOutputPath(o.common.output_path, "-o", {});
  given.RefuseUnless(o.iso.empty(), {"--Sg0", "--n1", "--n2"}, "with --iso (the class sets the PSD)");
  given.RefuseUnless(o.time_series, {"--v0", "--l", "--Nf", "--duration", "--dt"}, "without --time");
  given.RefuseUnless(!o.time_series, {"--length", "--dx"}, "with --time (the time series has --duration and --dt)");
  if (given("--Sg0")) CheckPositive(o.Sg0, "--Sg0", "m^3");
  if (given("--Omega0")) CheckPositive(o.Omega0, "--Omega0", "rad/m");
  if (given("--n1") && !std::isfinite(o.n1)) throw UsageError("--n1: must be finite");
  if (given("--n2") && !std::isfinite(o.n2)) throw UsageError("--n2: must be finite");
  if (o.time_series) {
    CheckPositive(o.v0, "--v0", "m/s");
    CheckPositive(o.l, "--l", "m");
    CheckIntRange(o.harmonics, 1, 1000000, "--Nf");
    CheckPositive(o.duration_s, "--duration", "s");
    CheckPositive(o.dt_s, "--dt", "s");
    if (o.duration_s / o.dt_s > 1e8)
      throw UsageError("--duration " + Fmt(o.duration_s) + " s at --dt " + Fmt(o.dt_s) + " s is " + Fmt(o.duration_s / o.dt_s) +
                       " samples (at most 1e8); give a larger --dt or a shorter --duration");
  } else {
    CheckPositive(o.length_m, "--length", "m");
    CheckPositive(o.dx_m, "--dx", "m");
    if (o.dx_m >= o.length_m) throw UsageError("--dx: must be below --length (" + Fmt(o.length_m) + " m), got " + Fmt(o.dx_m));
    if (o.length_m / o.dx_m > 1e8)
      throw UsageError("--length " + Fmt(o.length_m) + " m at --dx " + Fmt(o.dx_m) + " m is " + Fmt(o.length_m / o.dx_m) +
                       " samples (at most 1e8); give a larger --dx or a shorter --length");
  }
  const roads::TwoSlopePsd psd = PsdOf(o);
  std::ostringstream csv;
  if (o.time_series) {
    roads::HarmonicRoadParams hp;
    hp.psd = psd;
    hp.v0_m_per_s = o.v0;
    hp.length_m = o.l;
    hp.harmonics = o.harmonics;
    std::string why;
    if (!hp.IsValid(&why)) throw UsageError(why);
    if (!(o.dt_s > 0) || !(o.duration_s > 0)) throw UsageError("--dt and --duration must be > 0 (s)");
    roads::HarmonicRoad(hp, o.seed).WriteCsv(csv, o.duration_s, o.dt_s);
  } else {
    roads::ProfileGenerationOptions g;
    g.length_m = o.length_m;
    g.dx_m = o.dx_m;
    g.seed = o.seed;
    if (!(o.length_m > 0) || !(o.dx_m > 0) || o.dx_m >= o.length_m) throw UsageError("--length and --dx must be > 0, dx < length (m)");
    roads::WriteProfileCsv(csv, roads::GenerateRoadProfile(psd, g));
  }
  if (!o.common.output_path.empty()) WriteFileAtomic(o.common.output_path, csv.str());
  else std::fputs(csv.str().c_str(), stdout);
  if (!o.common.quiet)
    std::fprintf(stderr, "road generate: Sg0 = %g m^3 at Omega0 = %g rad/m, n1 = %g, n2 = %g (ISO 8608 class %s), seed %llu\n",
                 psd.Sg0_m3, psd.Omega0_rad_per_m, psd.n1, psd.n2, roads::ToString(roads::ClassifyIso8608(psd)).c_str(),
                 static_cast<unsigned long long>(o.seed));
  return kExitOk;
}

int RunFit(const FitOptions& o) {
  const GivenFlags& given = o.common.given;
  CheckOutputPath(o.common.output_path, "-o", {o.profile});
  if (given("--Omega0")) CheckPositive(o.Omega0, "--Omega0", "rad/m");
  if (given("--v0")) CheckPositive(o.v0, "--v0", "m/s");
  if (given("--segment")) CheckPositive(o.segment_m, "--segment", "m");
  given.RefuseUnless(o.loss != "none", {"--no-despike"}, "with --loss none (spikes are removed only with a robust loss)");
  roads::PsdFitOptions f;
  f.Omega0_rad_per_m = o.Omega0;
  if (!o.band.empty()) {
    if (o.band.size() != 2 || !(o.band[0] > 0) || !(o.band[1] > o.band[0]))
      throw UsageError("--band: expected LO,HI in rad/m with 0 < LO < HI");
    f.Omega_min_rad_per_m = o.band[0];
    f.Omega_max_rad_per_m = o.band[1];
  }
  try {
    f.loss = roads::RobustLossFromString(o.loss);
  } catch (const std::invalid_argument&) {
    throw UsageError("--loss: expected huber, cauchy or none");
  }
  f.despike = !o.no_despike && f.loss != roads::RobustLoss::kNone;
  f.welch.segment_length_m = o.segment_m;
  std::string why;
  if (!f.IsValid(&why)) throw UsageError("road fit: " + why);
  roads::ProfileCsvOptions po;
  try {
    po.columns = roads::ProfileColumnsFromString(o.columns);
  } catch (const std::invalid_argument&) {
    throw UsageError("--columns: expected auto, distance or time");
  }
  po.speed_m_per_s = o.v0;
  std::vector<std::string> warnings;
  // Read once to learn the spacing, then enforce the minimum length the fit needs at that spacing.
  roads::RoadProfile prof = roads::ReadProfileCsv(o.profile, po, &warnings);
  po.min_length_m = roads::MinimumProfileLength_m(f, prof.dx_m);
  if (!std::isfinite(po.min_length_m)) {
    // No profile length is enough: the band or the segment leaves too few bins below Omega0.
    const double seg = (f.min_bins_per_slope + 1.0) * 2.0 * M_PI / f.Omega0_rad_per_m;
    if (!o.band.empty())
      throw UsageError("--band " + Fmt(o.band[0]) + "," + Fmt(o.band[1]) + ": the band must reach below and above Omega0 = " +
                       Fmt(f.Omega0_rad_per_m) + " rad/m with at least " + std::to_string(f.min_bins_per_slope) +
                       " bins on each side");
    throw UsageError("--segment " + Fmt(o.segment_m) + " m: too short to resolve n1 (a Welch segment needs at least " +
                     std::to_string(f.min_bins_per_slope) + " bins below Omega0 = " + Fmt(f.Omega0_rad_per_m) +
                     " rad/m: about " + Fmt(seg) + " m or more)");
  }
  po.min_length_reason = roads::MinimumProfileLengthReason(f, prof.dx_m);
  if (o.band.empty() && prof.length_m() < po.min_length_m) prof = roads::ReadProfileCsv(o.profile, po, nullptr);
  for (const auto& w : warnings)
    if (!o.common.quiet) std::fprintf(stderr, "road fit: warning: %s\n", w.c_str());
  const roads::PsdFitSummary s = roads::FitRoadPsd(prof, f);

  Config none = DefaultConfig();
  none.path = o.profile;
  nlohmann::json j = Envelope("road_fit", none);
  j["config"] = nullptr;
  j["profile"] = o.profile;
  j.update(RoadFitJson(prof, f, s));
  j["warnings"] = warnings;
  EmitJson(j, o.common.output_path, o.common.json);
  if (!o.common.json) {
    std::printf("%s: %zu samples at %g m (%g m)\n", o.profile.c_str(), prof.size(), prof.dx_m, prof.length_m());
    std::printf("fit (%s): Sg0 = %.4g m^3 (+- %.2g) at Omega0 = %.4g rad/m, n1 = %.3f (+- %.3f), n2 = %.3f (+- %.3f)\n",
                roads::ToString(s.termination).c_str(), s.psd.Sg0_m3, s.std_error.Sg0_m3, s.psd.Omega0_rad_per_m, s.psd.n1,
                s.std_error.n1, s.psd.n2, s.std_error.n2);
    std::printf("ISO 8608 class %s (G_d(n0 = 0.1 cycle/m) = %.3g m^3); band [%.4g, %.4g] rad/m, %d bins (%d below Omega0)\n",
                roads::ToString(s.iso8608_class).c_str(), s.Gd_n0_m3, s.Omega_min_rad_per_m, s.Omega_max_rad_per_m,
                s.num_bins, s.num_bins_below);
    std::printf("residual RMS %.3f in ln units (expected %.3f), %d outlier bins; %s\n", s.rms_log_residual,
                s.predicted_log_sd, s.num_outliers, s.despike.message.c_str());
    if (s.period_m > 0 && s.IsUsable()) std::printf("periodic profile: %s\n", s.message.c_str());
    if (!s.IsUsable()) std::printf("not usable: %s\n", s.message.c_str());
  }
  return s.IsUsable() ? kExitOk : kExitNotCertified;
}

}  // namespace

void AddRoadCommand(CLI::App& app, CommandRunner* run) {
  CLI::App* road = app.add_subcommand("road", "Road profiles and road models: generate, fit");
  road->require_subcommand(1);

  auto g = std::make_shared<GenerateOptions>();
  CLI::App* gen = road->add_subcommand("generate",
      "Generate a road profile or the time series of Eq. (32), as CSV\n"
      "Generate a road as CSV: a sampled spatial profile (distance_m, elevation_m) from the PSD of\n"
      "Eq. (31) or an ISO 8608 class (seeded inverse FFT), or with --time the time series of\n"
      "Eq. (32) at speed v0 (t_s, zr_m, w_m_per_s).\n"
      "Example: tausynth road generate --iso C --length 10000 --dx 0.05 -o road.csv");
  CommonFlagsSpec gen_spec;
  gen_spec.config = false;  // the PSD comes from the flags
  gen_spec.json = false;    // the result is CSV
  gen_spec.output_help = "write the CSV to this file (atomically; default: stdout)";
  AddCommonOptions(gen, &g->common, gen_spec);
  gen->add_option("--Sg0", g->Sg0, "S_g(Omega0), m^3 (default 256e-6, the paper's road)");
  gen->add_option("--n1", g->n1, "slope below Omega0 (default 2)");
  gen->add_option("--n2", g->n2, "slope above Omega0 (default 1.5)");
  gen->add_option("--Omega0", g->Omega0, "reference spatial frequency, rad/m (default 1/(2 pi))");
  gen->add_option("--iso", g->iso, "ISO 8608 class A-H instead (G_d(n0) at n0 = 0.1 cycle/m, waviness 2)");
  gen->add_option("--length", g->length_m, "profile length, m (default 1000)");
  gen->add_option("--dx", g->dx_m, "sample spacing, m (default 0.05)");
  gen->add_option("--seed", g->seed, "seed, >= 0 (default 1)")->check(NonNegativeInteger());
  gen->add_flag("--time", g->time_series, "the time series of Eq. (32) instead of a spatial profile");
  gen->add_option("--v0", g->v0, "--time: speed, m/s (default 20)");
  gen->add_option("--l", g->l, "--time: road segment length l of Eq. (32), m (default 100)");
  gen->add_option("--Nf", g->harmonics, "--time: number of harmonics (default 200)");
  gen->add_option("--duration", g->duration_s, "--time: s (default 100)");
  gen->add_option("--dt", g->dt_s, "--time: sample step, s (default 0.001)");
  gen->callback([run, g]() { *run = [g]() { return RunGenerate(*g); }; });

  auto f = std::make_shared<FitOptions>();
  const double min_len = roads::MinimumProfileLength_m({}, 0.05);
  CLI::App* fit = road->add_subcommand("fit",
      "Fit (S_g(Omega0), n1, n2) of Eq. (31) to a measured profile (Welch PSD + Ceres)\n"
      "Fit the road model of Eq. (31), (S_g(Omega0), n1, n2) with Omega0 fixed, to a measured profile:\n"
      "Welch PSD (Hann, 50 % overlap, linear detrend) in rad/m, then Ceres least squares in log-log\n"
      "with a robust loss (spikes are removed from the profile first), standard errors from the\n"
      "covariance, and the ISO 8608 class. Input: CSV distance_m,elevation_m (or t_s,z_m with --v0).\n"
      "How long a profile must be: n1 governs Omega <= Omega0 = 0.159 rad/m, i.e. wavelengths over\n"
      "39.5 m; the fit needs several Welch bins below Omega0, so at 0.05 m spacing a profile must be\n"
      "at least " + std::to_string(static_cast<int>(std::ceil(min_len))) + " m long (10 km gives n1 to about +-0.03).\n"
      "Example: tausynth road fit road.csv --json -o fit.json   (then [road] type = \"fitted\", file = \"fit.json\")");
  fit->add_option("profile", f->profile, "CSV profile")->required();
  CommonFlagsSpec fit_spec;
  fit_spec.config = false;  // the profile is the input
  AddCommonOptions(fit, &f->common, fit_spec);
  fit->add_option("--columns", f->columns, "auto, distance or time (default auto: from the header)");
  fit->add_option("--v0", f->v0, "speed for a time series, m/s");
  fit->add_option("--Omega0", f->Omega0, "reference frequency, rad/m (default 1/(2 pi))");
  fit->add_option("--band", f->band, "fit band LO,HI in rad/m (default: from the length and spacing)")->delimiter(',');
  fit->add_option("--loss", f->loss, "huber (default), cauchy, or none (plain least squares)");
  fit->add_option("--segment", f->segment_m, "Welch segment length, m (default: length / 5)");
  fit->add_flag("--no-despike", f->no_despike, "keep spikes in the profile");
  fit->callback([run, f]() { *run = [f]() { return RunFit(*f); }; });
}

}  // namespace tausynth::cli

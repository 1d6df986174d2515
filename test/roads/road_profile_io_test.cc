// CSV reading and writing of profiles: every defect is an InputError with the right line.
#include "tausynth/roads/road_profile_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../common/test_temp_dir.h"
#include "tausynth/roads/psd_fit.h"

namespace tausynth::roads {
namespace {

static_assert(std::is_base_of_v<std::runtime_error, InputError>, "InputError is a runtime_error");

using test_support::TestTempDir;

std::string WriteTemp(const TestTempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = dir.File(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Reads `text` as a file and expects an InputError at `line` whose message contains `needle`.
void ExpectInputError(const TestTempDir& dir, const std::string& name, const std::string& text, int line,
                      const std::string& needle, const ProfileCsvOptions& o = {}) {
  const std::string path = WriteTemp(dir, name, text);
  try {
    ReadProfileCsv(path, o);
    ADD_FAILURE() << name << ": expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path) << name;
    EXPECT_EQ(e.line(), line) << name << ": " << e.what();
    EXPECT_NE(e.message().find(needle), std::string::npos) << name << ": " << e.what();
    EXPECT_EQ(std::string(e.what()), path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + e.message());
  }
  std::remove(path.c_str());
}

TEST(ReadProfileCsv, HeaderDistanceColumns) {
  const TestTempDir dir;
  const std::string path = WriteTemp(dir, "ok.csv", "distance_m,elevation_m\n0,0.001\n0.05,0.002\n0.1,-0.001\n0.15,0\n");
  std::vector<std::string> warnings;
  const RoadProfile p = ReadProfileCsv(path, {}, &warnings);
  EXPECT_TRUE(warnings.empty());
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p.dx_m, 0.05, 1e-15);
  EXPECT_DOUBLE_EQ(p.x0_m, 0.0);
  EXPECT_DOUBLE_EQ(p.z_m[2], -0.001);
  std::remove(path.c_str());
}

TEST(ReadProfileCsv, NoHeaderCommentsBlankLinesCrlfAndWhitespace) {
  const TestTempDir dir;
  const std::string path = WriteTemp(dir, "plain.csv", "# measured\r\n\r\n10.0, 1e-3\r\n10.5 , 2e-3\r\n11.0,3e-3\r\n");
  const RoadProfile p = ReadProfileCsv(path);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_DOUBLE_EQ(p.x0_m, 10.0);
  EXPECT_DOUBLE_EQ(p.dx_m, 0.5);
  EXPECT_DOUBLE_EQ(p.z_m[1], 2e-3);
  std::remove(path.c_str());
  const std::string ws = WriteTemp(dir, "ws.txt", "0 1\n1\t2\n2 3\n");
  const RoadProfile q = ReadProfileCsv(ws);
  ASSERT_EQ(q.size(), 3u);
  EXPECT_DOUBLE_EQ(q.x0_m, 0.0);
  EXPECT_DOUBLE_EQ(q.dx_m, 1.0);
  EXPECT_EQ(q.z_m, (std::vector<double>{1.0, 2.0, 3.0}));
  std::remove(ws.c_str());
}

TEST(ReadProfileCsv, TimeSeriesAtASpeed) {
  const TestTempDir dir;
  const std::string text = "t_s,z_m\n0,0.01\n0.0025,0.02\n0.005,0.03\n0.0075,0.04\n";
  ProfileCsvOptions o;
  o.speed_m_per_s = 20.0;
  const std::string path = WriteTemp(dir, "time.csv", text);
  const RoadProfile p = ReadProfileCsv(path, o);
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p.dx_m, 0.05, 1e-12);  // v0 · dt
  EXPECT_DOUBLE_EQ(p.z_m[3], 0.04);
  std::remove(path.c_str());
  // Without a header, only by option.
  o.columns = ProfileColumns::kTime;
  const std::string p2 = WriteTemp(dir, "time2.csv", "0,0\n0.1,1\n0.2,2\n");
  EXPECT_NEAR(ReadProfileCsv(p2, o).dx_m, 2.0, 1e-12);
  std::remove(p2.c_str());
  // Without a speed: the header line is at fault.
  ExpectInputError(dir, "time_nospeed.csv", text, 1, "speed");
  ProfileCsvOptions t;
  t.columns = ProfileColumns::kTime;
  ExpectInputError(dir, "time_nospeed2.csv", "# c\n0,0\n1,1\n", 2, "speed", t);
}

TEST(ReadProfileCsv, NonFiniteValues) {
  const TestTempDir dir;
  ExpectInputError(dir, "nan.csv", "distance_m,elevation_m\n0,0\n0.05,0\n0.1,nan\n0.15,0\n", 4, "non-finite");
  ExpectInputError(dir, "inf.csv", "0,0\n0.05,inf\n", 2, "non-finite");
  ExpectInputError(dir, "nan_x.csv", "0,0\nNaN,0\n", 2, "non-finite");
  ExpectInputError(dir, "huge.csv", "0,0\n1,1e999\n", 2, "non-finite");
  // Line numbers count comments and blank lines.
  ExpectInputError(dir, "nan_after_comments.csv", "# a\n\ndistance_m,elevation_m\n# b\n0,0\n\n1,-nan\n", 7, "non-finite");
}

TEST(ReadProfileCsv, DistanceNotIncreasing) {
  const TestTempDir dir;
  ExpectInputError(dir, "equal.csv", "0,0\n0.05,0\n0.05,1\n", 3, "not increasing");
  ExpectInputError(dir, "decreasing.csv", "distance_m,elevation_m\n0,0\n0.05,0\n0.1,0\n0.07,1\n", 5, "not increasing");
  ProfileCsvOptions o;
  o.speed_m_per_s = 10;
  ExpectInputError(dir, "time_back.csv", "t_s,z_m\n0,0\n1,0\n0.5,0\n", 4, "time is not increasing", o);
}

TEST(ReadProfileCsv, MalformedNumbersAndColumnCounts) {
  const TestTempDir dir;
  ExpectInputError(dir, "malformed.csv", "0,0\n0.05,1.2.3\n", 2, "malformed number '1.2.3'");
  ExpectInputError(dir, "malformed_x.csv", "distance_m,elevation_m\n0,0\n0.05abc,1\n", 3, "malformed number");
  ExpectInputError(dir, "empty_field.csv", "0,0\n0.05,\n", 2, "empty elevation");
  ExpectInputError(dir, "three.csv", "0,0\n0.05,0\n0.1,0,7\n", 3, "wrong column count");
  ExpectInputError(dir, "one.csv", "0,0\n0.05\n", 2, "wrong column count");
  ExpectInputError(dir, "header3.csv", "distance_m,elevation_m,extra\n0,0\n", 1, "wrong column count");
  ExpectInputError(dir, "header_unknown.csv", "speed,elevation_m\n0,0\n", 1, "unknown first column");
  ExpectInputError(dir, "header_unknown2.csv", "distance_m,pressure\n0,0\n", 1, "unknown second column");
  ProfileCsvOptions o;
  o.columns = ProfileColumns::kTime;
  o.speed_m_per_s = 1;
  ExpectInputError(dir, "header_mismatch.csv", "distance_m,elevation_m\n0,0\n1,0\n", 1, "header names a distance", o);
}

TEST(ReadProfileCsv, TooShort) {
  const TestTempDir dir;
  ExpectInputError(dir, "single.csv", "distance_m,elevation_m\n0,0\n", 2, "at least 2");
  ExpectInputError(dir, "empty.csv", "", 0, "at least 2");
  // Too short for the fit: the message gives the minimum length and the reason.
  PsdFitOptions fit;
  ProfileCsvOptions o;
  o.min_length_m = MinimumProfileLength_m(fit, 1.0);
  o.min_length_reason = MinimumProfileLengthReason(fit, 1.0);
  std::string text = "distance_m,elevation_m\n";
  for (int i = 0; i <= 1000; ++i) text += std::to_string(i) + "," + std::to_string(0.001 * (i % 7)) + "\n";
  ExpectInputError(dir, "short_for_fit.csv", text, 1002, "too short for the fit", o);
  const std::string path = WriteTemp(dir, "short_for_fit2.csv", text);
  try {
    ReadProfileCsv(path, o);
    ADD_FAILURE() << "expected an InputError for a profile too short for the fit";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("39.5 m"), std::string::npos) << e.message();  // wavelengths of Ω0
    EXPECT_NE(e.message().find("1000 m"), std::string::npos) << e.message();  // what it spans
  }
  std::remove(path.c_str());
}

TEST(ReadProfileCsv, MissingFileIsLineZero) {
  const TestTempDir dir;
  try {
    ReadProfileCsv(dir.File("does_not_exist.csv"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(e.message().find("cannot open"), std::string::npos);
  }
}

TEST(ReadProfileCsv, UnevenSpacingIsResampledWithAWarning) {
  const TestTempDir dir;
  // z = 2x + 1 on an uneven grid: linear interpolation reproduces it exactly.
  const std::vector<double> xs = {0.0, 0.1, 0.2, 0.35, 0.4, 0.5, 0.6, 0.72, 0.8, 0.9, 1.0};
  std::string text = "distance_m,elevation_m\n";
  for (double x : xs) text += std::to_string(x) + "," + std::to_string(2 * x + 1) + "\n";
  const std::string path = WriteTemp(dir, "uneven.csv", text);
  std::vector<std::string> warnings;
  const RoadProfile p = ReadProfileCsv(path, {}, &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("warning: uneven spacing"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("resampled"), std::string::npos);
  EXPECT_EQ(warnings[0].find(path + ":"), 0u) << "the warning names the file";
  EXPECT_NEAR(p.dx_m, 0.1, 1e-12);  // the median step
  ASSERT_EQ(p.size(), 11u);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_NEAR(p.z_m[i], 2 * p.distance_m(i) + 1, 1e-12);
  std::remove(path.c_str());
  // Without a warnings vector it still reads.
  const std::string path2 = WriteTemp(dir, "uneven2.csv", text);
  const RoadProfile p2 = ReadProfileCsv(path2);
  EXPECT_EQ(p2.z_m, p.z_m);
  EXPECT_DOUBLE_EQ(p2.dx_m, p.dx_m);
  std::remove(path2.c_str());
}

TEST(WriteProfileCsv, RoundTripIsExact) {
  const TestTempDir dir;
  RoadProfile p;
  p.x0_m = 12.5;
  p.dx_m = 0.05;
  for (int i = 0; i < 500; ++i) p.z_m.push_back(std::sin(0.37 * i) * 1e-3 / 3.0);
  const std::string path = dir.File("round_trip.csv");
  WriteProfileCsv(path, p);
  std::vector<std::string> warnings;
  const RoadProfile q = ReadProfileCsv(path, {}, &warnings);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(q.z_m, p.z_m);
  EXPECT_DOUBLE_EQ(q.x0_m, p.x0_m);
  EXPECT_NEAR(q.dx_m, p.dx_m, 1e-14);
  std::remove(path.c_str());
  RoadProfile bad;
  EXPECT_THROW(WriteProfileCsv(path, bad), std::invalid_argument);
  EXPECT_THROW(WriteProfileCsv("/nonexistent_dir_for_tausynth/x.csv", p), std::runtime_error);
}

TEST(ProfileColumns, Strings) {
  for (auto c : {ProfileColumns::kAuto, ProfileColumns::kDistance, ProfileColumns::kTime})
    EXPECT_EQ(ProfileColumnsFromString(ToString(c)), c);
  EXPECT_THROW(ProfileColumnsFromString("space"), std::invalid_argument);
  ProfileCsvOptions o;
  o.spacing_tolerance = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("spacing_tolerance"), std::string::npos);
}

}  // namespace
}  // namespace tausynth::roads

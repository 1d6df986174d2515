// EnumFromString: the inverse of an enum's ToString, and a message that lists the names.
#include "tausynth/roads/enum_string.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tausynth/roads/welch_psd.h"

namespace tausynth::roads {
namespace {

TEST(EnumFromString, InvertsToStringAmongOverloads) {
  for (Detrend d : {Detrend::kNone, Detrend::kMean, Detrend::kLinear})
    EXPECT_EQ(EnumFromString(ToString(d), {Detrend::kNone, Detrend::kMean, Detrend::kLinear}, ToString, "Detrend"), d);
  EXPECT_EQ(EnumFromString("hann", {WelchWindow::kHann, WelchWindow::kRectangular}, ToString, "WelchWindow"),
            WelchWindow::kHann);
}

TEST(EnumFromString, UnknownNameThrowsListingTheAcceptedNames) {
  try {
    EnumFromString("quadratic", {Detrend::kNone, Detrend::kMean, Detrend::kLinear}, ToString, "Detrend");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "Detrend: unknown name 'quadratic' (expected none, mean or linear)");
  }
  try {
    EnumFromString("x", {WelchWindow::kHann}, ToString, "WelchWindow");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "WelchWindow: unknown name 'x' (expected hann)");
  }
}

}  // namespace
}  // namespace tausynth::roads

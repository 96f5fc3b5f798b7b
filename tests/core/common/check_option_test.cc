// The failure branch of Options::Check(): the message with its prefix, and
// no write through a null error pointer (GpdmOptions::Check wrote through it).
#include "core/common/check_option.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include "core/common/number_format.h"

#include "core/geometry/view_sphere.h"
#include "core/gp/gpdm.h"
#include "core/tracking/tracker.h"

namespace hgpt {
namespace {

TEST(OptionFailure, SetsThePrefixedMessageAndReturnsFalse) {
  std::string error;
  const OptionFailure fail(&error, "FooOptions: ");
  EXPECT_FALSE(fail("size must be > 0 (got 0)"));
  EXPECT_EQ(error, "FooOptions: size must be > 0 (got 0)");
  EXPECT_FALSE(OptionFailure(nullptr)("ignored"));
}

// Each Check() gives its verdict when the caller passes no error string.
TEST(OptionFailure, ChecksAcceptANullErrorPointer) {
  GpdmOptions gpdm;
  gpdm.latent_dim = 0;
  EXPECT_FALSE(gpdm.Check(nullptr));
  TrackerOptions tracker;
  tracker.num_particles = 0;
  EXPECT_FALSE(tracker.Check(nullptr));
  ViewGridOptions grid;
  grid.theta_step_deg = 0.0;
  EXPECT_FALSE(grid.Check(nullptr));
  std::string error;
  EXPECT_FALSE(gpdm.Check(&error));
  EXPECT_NE(error.find("latent_dim"), std::string::npos) << error;
}

// The one number format: plain decimals in the usual range, and every value
// reads back exactly (strtod as the independent reference).
TEST(NumberFormat, ShortPlainAndRoundTrips) {
  EXPECT_EQ(FormatNumber(3.0), "3");
  EXPECT_EQ(FormatNumber(0.0002), "0.0002");
  EXPECT_EQ(FormatNumber(-1.5), "-1.5");
  EXPECT_EQ(FormatNumber(579.5), "579.5");
  EXPECT_EQ(FormatNumber(0.0), "0");
  EXPECT_EQ(FormatNumber(1e-7), "1e-07");
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::infinity()), "inf");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int i = 0; i < 20000; ++i) {
    const double v = std::ldexp(mantissa(rng), exponent(rng));
    const std::string text = FormatNumber(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
}

}  // namespace
}  // namespace hgpt

// The failure branch of Options::Check(): the message with its prefix, and
// no write through a null error pointer (GpdmOptions::Check wrote through it).
#include "core/common/check_option.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace hgpt

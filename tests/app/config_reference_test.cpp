// The configuration reference's meanings and units: the parameter files' comments, the keys'
// suffixes.
#include "app/config_reference.h"

#include <gtest/gtest.h>

namespace heli::app {
namespace {

TEST(YamlKeyCommentsTest, TheCommentBesideAKeyOrAboveItByPath) {
  const std::string yaml =
      "# a file's heading\n"
      "\n"
      "ncc:\n"
      "  template_width_px: 30      # the paper's 30 x 28 templates\n"
      "  template_height_px: 28\n"
      "  # a comment above a key is its meaning\n"
      "  # over two lines\n"
      "  standardization: euclidean\n"
      "link:\n"
      "  outages: []    # [{from_s, to_s}] of simulated time;\n"
      "                 # with fields_only: true, only the fields\n"
      "schedule:\n"
      "  - height_m: 3  # the first point\n"
      "    height_gain: 3  # its gain\n";
  const auto c = YamlKeyComments(yaml, "vision.");
  EXPECT_EQ(c.at("vision.ncc.template_width_px"), "the paper's 30 x 28 templates");
  EXPECT_FALSE(c.count("vision.ncc.template_height_px"));
  EXPECT_EQ(c.at("vision.ncc.standardization"), "a comment above a key is its meaning over two lines");
  EXPECT_EQ(c.at("vision.link.outages"), "[{from_s, to_s}] of simulated time; with fields_only: true, only the fields");
  EXPECT_EQ(c.at("vision.schedule[].height_m"), "the first point");
  EXPECT_EQ(c.at("vision.schedule[].height_gain"), "its gain");
  EXPECT_FALSE(c.count("vision.ncc"));  // the heading belongs to no key: a blank line ended it
}

TEST(UnitOfKeyTest, TheSuffixSaysTheUnitTheLongestFirst) {
  EXPECT_EQ(UnitOfKey("altitude_m"), "m");
  EXPECT_EQ(UnitOfKey("max_tilt_rate_deg_s"), "deg/s");
  EXPECT_EQ(UnitOfKey("imu_accel_bias_mps2"), "m/s²");
  EXPECT_EQ(UnitOfKey("vision_latency_ms"), "ms");
  EXPECT_EQ(UnitOfKey("mass"), "");  // SI, no suffix
  EXPECT_EQ(UnitOfKey("_m"), "");    // a suffix alone is no key
}

}  // namespace
}  // namespace heli::app

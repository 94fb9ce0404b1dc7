#include "analysis/sea_motion.h"

#include <gtest/gtest.h>

#include "core/config.h"

namespace heli::analysis {
namespace {

TEST(SeaMotionTest, TheLifeboatRollsMoreInHigherSeasAndBeamOnThanHeadOn) {
  // GIVEN the lifeboat and 10 min records of each state of world/sea.yaml.
  SeaMotionOptions o;
  o.duration_s = 600;
  o.sample_hz = 5;
  const std::vector<SeaMotionRow> rows = SeaMotionTable(o);
  ASSERT_GE(rows.size(), 4u);
  // THEN each record's Hs and mean period are its spectrum's, to what 10 minutes (~100 waves) can tell.
  constexpr double kTenMinuteRecord = 0.12;  // Hs of a 100-wave record: ~5 % (1 sigma)
  for (const SeaMotionRow& r : rows) {
    EXPECT_NEAR(r.record_hs_m, r.hs_m, kTenMinuteRecord * r.hs_m) << r.state;
    EXPECT_NEAR(r.record_tz_s, r.spectrum_tz_s, kTenMinuteRecord * r.spectrum_tz_s) << r.state;
    EXPECT_GT(r.roll_rms_beam_deg, r.roll_rms_head_deg) << r.state;    // waves across the hull tilt it across
    EXPECT_GT(r.pitch_rms_head_deg, r.pitch_rms_beam_deg) << r.state;  // ... and along it along
  }
  // AND the motion grows with the sea state (SS2 .. SS5 share their shape; SS6's long swell rolls less).
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_GT(rows[i].roll_rms_beam_deg, rows[i - 1].roll_rms_beam_deg) << rows[i].state;
    EXPECT_GT(rows[i].heave_rate_rms_beam_mps, rows[i - 1].heave_rate_rms_beam_mps) << rows[i].state;
  }
}

TEST(SeaMotionTest, AnUnknownBoatOrAnImpossibleRecordIsRefusedNamingIt) {
  SeaMotionOptions o;
  o.boat = "frigate";
  try {
    SeaMotionTable(o);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("frigate"), std::string::npos);
  }
  o.boat = "lifeboat";
  o.duration_s = 5;
  EXPECT_THROW(SeaMotionTable(o), config::ConfigError);
}

}  // namespace
}  // namespace heli::analysis

// The scenario's camera faults as the injector hands them to the loop: which fields a share
// drops (keyed by each field's time), a freeze, a brightness step, and only while scheduled.
#include "hil/sensor_faults.h"

#include <gtest/gtest.h>

#include <cmath>

namespace heli::hil {
namespace {

constexpr TimeUs kFieldUs = 20'000;

SensorFaultEvent Fault(double at_s, double until_s) {
  SensorFaultEvent f;
  f.at_s = at_s;
  f.until_s = until_s;
  return f;
}

TEST(SensorFaultInjectorTest, AShareOfTheFieldsIsDroppedWithinItsBinomialSpreadAndOnlyWhileScheduled) {
  SensorFaultEvent f = Fault(10, 210);
  f.camera_fields_dropped = 0.3;
  const SensorFaultInjector injector({f}, 7);
  int dropped = 0, before = 0;
  for (TimeUs t = 0; t < UsFromSeconds(10); t += kFieldUs) before += injector.CameraAt(t).dropped ? 1 : 0;
  const int n = 10'000;  // 200 s of fields
  for (int i = 0; i < n; ++i) dropped += injector.CameraAt(UsFromSeconds(10) + i * kFieldUs).dropped ? 1 : 0;
  EXPECT_EQ(before, 0);
  EXPECT_NEAR(dropped, 0.3 * n, 4 * std::sqrt(n * 0.3 * 0.7));
  EXPECT_FALSE(injector.CameraAt(UsFromSeconds(210)).dropped);
}

TEST(SensorFaultInjectorTest, AFieldsLotIsKeyedByTheSeedAndItsTimeNotByWhatWasAskedBefore) {
  SensorFaultEvent f = Fault(0, 100);
  f.camera_fields_dropped = 0.5;
  const SensorFaultInjector a({f}, 7), b({f}, 7), other({f}, 8);
  for (TimeUs t = 0; t < UsFromSeconds(2); t += kFieldUs) a.CameraAt(t);  // a has been asked before
  int differ = 0;
  for (TimeUs t = UsFromSeconds(2); t < UsFromSeconds(4); t += kFieldUs) {
    EXPECT_EQ(a.CameraAt(t).dropped, b.CameraAt(t).dropped);
    differ += a.CameraAt(t).dropped != other.CameraAt(t).dropped ? 1 : 0;
  }
  EXPECT_GT(differ, 20);  // of 100: another seed drops other fields
}

TEST(SensorFaultInjectorTest, AllFieldsDropAtShareOneAndFreezeAndGainHoldOnlyWhileScheduled) {
  SensorFaultEvent all = Fault(1, 2), frozen = Fault(3, 4), dark = Fault(5, 6);
  all.camera_fields_dropped = 1.0;
  frozen.camera_frozen = true;
  dark.camera_brightness_step = 0.5;
  const SensorFaultInjector injector({all, frozen, dark}, 1);
  for (TimeUs t = UsFromSeconds(1); t < UsFromSeconds(2); t += kFieldUs) EXPECT_TRUE(injector.CameraAt(t).dropped);
  EXPECT_FALSE(injector.CameraAt(UsFromSeconds(2.5)).dropped);
  EXPECT_TRUE(injector.CameraAt(UsFromSeconds(3.5)).frozen);
  EXPECT_FALSE(injector.CameraAt(UsFromSeconds(4)).frozen);
  EXPECT_EQ(injector.CameraAt(UsFromSeconds(5.5)).gain_factor, 0.5);
  EXPECT_EQ(injector.CameraAt(UsFromSeconds(6)).gain_factor, 1.0);
}

}  // namespace
}  // namespace heli::hil

// The host's stolen CPU excuses a paced run's failures only where every failure is a
// wall-clock one and the host took more than a quiet host's share.
#include "hil/realtime.h"

#include <gtest/gtest.h>

namespace heli::hil {
namespace {

Verdict Judged(const std::string& metric, bool pass) { return {{metric, 1.0, std::nullopt}, 2.0, true, pass}; }

TEST(HostStealTest, ExplainsOnlyWallClockFailuresOnAStolenHost) {
  const Metrics stolen = {{"realtime_host_steal_percent", 27.0}};
  const Metrics quiet = {{"realtime_host_steal_percent", 1.5}};
  const std::vector<Verdict> late = {Judged("realtime_lateness_p99_ms", false), Judged("link_latency_p95_ms", false),
                                     Judged("hold_horizontal_error_max_m", true)};
  EXPECT_EQ(HostStealExplainingFailures(stolen, late), 27.0);
  // A quiet host, no failure at all, or a failure of the loop's own: no excuse
  EXPECT_FALSE(HostStealExplainingFailures(quiet, late));
  EXPECT_FALSE(HostStealExplainingFailures(stolen, {Judged("realtime_lateness_p99_ms", true)}));
  std::vector<Verdict> also_drifted = late;
  also_drifted.push_back(Judged("hold_horizontal_error_max_m", false));
  EXPECT_FALSE(HostStealExplainingFailures(stolen, also_drifted));
  // AND a run that was not paced has no such metric
  EXPECT_FALSE(HostStealExplainingFailures({}, late));
}

TEST(HostStealTest, APacedRunMeasuresTheHostsStealBetweenZeroAndAHundredPercent) {
  RealtimePacer pacer(1000);
  pacer.BeginTick(0);
  pacer.BeginTick(20);  // 20 ms later
  const double steal = pacer.ToMetrics().at("realtime_host_steal_percent").value();
  EXPECT_GE(steal, 0.0);
  EXPECT_LE(steal, 100.0);
}

}  // namespace
}  // namespace heli::hil

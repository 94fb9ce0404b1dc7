// The fault injector against its parameters: the shares it drops, doubles and corrupts, the
// delays it adds (and the reordering they make on datagrams, not on a stream), its outages.
#include "link/faults.h"

#include <gtest/gtest.h>

namespace heli::link {
namespace {

std::vector<std::uint8_t> Message(std::uint32_t i) {
  return {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), static_cast<std::uint8_t>(i >> 16), 7, 7};
}

TEST(FaultInjectorTest, DropsDoublesAndCorruptsTheSharesAsked) {
  LinkFaultParams p;
  p.loss_percent = 10, p.duplicate_percent = 5, p.corrupt_percent = 2;
  FaultInjector f(p, Rng::ForStream(1, "test"), /*datagrams=*/true, /*outages=*/true);
  constexpr int kN = 100'000;
  std::size_t out = 0, changed = 0;
  for (int i = 0; i < kN; ++i) {
    f.Offer(Message(i), 0.0, 0.0);
    for (const auto& m : f.Due(0.0)) {
      ++out;
      if (m != Message(i)) ++changed;
    }
  }
  const FaultCounters& c = f.counters();
  EXPECT_EQ(c.offered, static_cast<std::uint64_t>(kN));
  // Binomial: 3 sigma of 100 000 draws at 10 % is 0.28 %.
  EXPECT_NEAR(c.lost / double(kN), 0.10, 0.003);
  EXPECT_NEAR(c.duplicated / double(kN - c.lost), 0.05, 0.003);
  EXPECT_NEAR(c.corrupted / double(kN - c.lost), 0.02, 0.002);
  EXPECT_EQ(out, kN - c.lost + c.duplicated);
  // Each corrupted message is changed (its duplicate too, if it has one).
  EXPECT_GE(changed, c.corrupted);
  EXPECT_LE(changed, 2 * c.corrupted);
}

TEST(FaultInjectorTest, JitterReordersDatagramsButAStreamKeepsItsOrder) {
  LinkFaultParams p;
  p.delay_ms = 10, p.jitter_ms = 50;
  for (const bool datagrams : {true, false}) {
    FaultInjector f(p, Rng::ForStream(2, "test"), datagrams, true);
    for (int i = 0; i < 100; ++i) f.Offer(Message(i), 0.0, i * 0.01);  // one each 10 ms
    EXPECT_TRUE(f.Due(0.0099).empty());  // nothing before the fixed delay
    std::vector<int> order;
    for (const auto& m : f.Due(10.0)) order.push_back(m[0]);
    ASSERT_EQ(order.size(), 100u);
    EXPECT_EQ(std::is_sorted(order.begin(), order.end()), !datagrams);
  }
}

TEST(FaultInjectorTest, AnOutageDropsWhatIsOfferedInItsWindowOfSimulatedTime) {
  LinkFaultParams p;
  p.outages = {{1.0, 2.0}};
  FaultInjector f(p, Rng::ForStream(3, "test"), true, /*outages=*/true);
  for (double t : {0.5, 1.0, 1.5, 1.999, 2.0, 2.5}) f.Offer(Message(0), t, 0.0);
  EXPECT_EQ(f.counters().in_outage, 3u);
  EXPECT_EQ(f.Due(0.0).size(), 3u);
  FaultInjector lockstep(p, Rng::ForStream(3, "test"), true, /*outages=*/false);
  lockstep.Offer(Message(0), 1.5, 0.0);
  EXPECT_EQ(lockstep.Due(0.0).size(), 1u);
}

TEST(LinkParamsTest, ImpossibleFaultsAreRefusedByName) {
  LinkParams p;
  p.faults.loss_percent = 101;
  p.faults.jitter_ms = -1;
  p.faults.outages = {{2.0, 1.0}};
  const auto problems = p.Validate();
  const auto has = [&](const std::string& key) {
    return std::any_of(problems.begin(), problems.end(), [&](const std::string& s) { return s.rfind(key, 0) == 0; });
  };
  EXPECT_TRUE(has("faults.loss_percent"));
  EXPECT_TRUE(has("faults.jitter_ms"));
  EXPECT_TRUE(has("faults.outages.0.to_s"));
}

}  // namespace
}  // namespace heli::link

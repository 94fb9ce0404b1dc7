#include "world/sea_state.h"

#include <gtest/gtest.h>

#include "core/config.h"

namespace heli::world {
namespace {

const std::string kSource = HELI_SOURCE_DIR;

TEST(SeaStateTest, TheTableNamesBalesNorthAtlanticMeans) {
  const SeaStateTable t = LoadSeaStateTable(kSource + "/world/sea.yaml");
  EXPECT_NE(t.source.find("Bales"), std::string::npos);
  // shared/reference/sea_and_terrain.md: SS3 0.88 m 7.5 s, SS4 1.88 m 8.8 s, SS5 3.25 m 9.7 s, SS6 5.0 m 12.4 s.
  for (const auto& [name, hs, tp] : {std::tuple{"SS3", 0.88, 7.5}, std::tuple{"SS4", 1.88, 8.8},
                                     std::tuple{"SS5", 3.25, 9.7}, std::tuple{"SS6", 5.0, 12.4}}) {
    const std::optional<SeaSpectrumParams> s = t.Spectrum(name);
    ASSERT_TRUE(s) << name;
    EXPECT_EQ(s->significant_height_m, hs) << name;
    EXPECT_EQ(s->peak_period_s, tp) << name;
    EXPECT_EQ(s->peak_enhancement, t.spectrum.peak_enhancement);  // the shape is the table's
  }
  EXPECT_FALSE(t.Spectrum("SS9"));
}

TEST(SeaStateTest, TheLifeboatIsABoatOfTheTable) {
  const BoatTable t = LoadBoatTable(kSource + "/world/boats.yaml");
  const BoatEntry* b = t.Find("lifeboat");
  ASSERT_NE(b, nullptr);
  EXPECT_GT(b->seakeeping.roll.natural_period_s, b->seakeeping.heave.natural_period_s);
  EXPECT_EQ(t.Find("frigate"), nullptr);
}

TEST(SeaStateTest, ATableWithATwiceNamedStateOrAnUnknownKeyIsRefusedNamingTheKey) {
  const auto problems = [](const std::string& text) {
    try {
      SeaStateTable t;
      config::Load(config::Document::Parse(text, "sea.yaml"), t);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(problems("source: x\nstates: [{name: A, significant_height_m: 1, peak_period_s: 8},"
                     " {name: A, significant_height_m: 2, peak_period_s: 9}]\n")
                .find("states.1.name"),
            std::string::npos);
  EXPECT_NE(problems("source: x\nstates: [{name: A, significant_height_m: 1, peak_perod_s: 8}]\n").find("peak_perod_s"),
            std::string::npos);
  EXPECT_NE(problems("source: x\nstates: [{name: A, significant_height_m: 1, peak_period_s: 0.1}]\n")
                .find("states.0.peak_period_s"),
            std::string::npos);
}

}  // namespace
}  // namespace heli::world

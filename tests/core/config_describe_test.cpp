// The configuration reference's keys come from the structs' own Visit and Validate.
#include "core/config_describe.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace heli::config {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

struct Leg {
  double length_m{2.0};
  template <class V>
  void Visit(V& v) { v("length_m", length_m); }
};

struct Fixture {
  int count{3};
  double gain{0.5};
  std::string mode{"slow"};
  bool enabled{true};
  std::optional<double> limit_s;
  Eigen::Vector2d offset_ne_m{1.0, -1.0};
  std::vector<Leg> legs;

  template <class V>
  void Visit(V& v) {
    v("count", count); v("gain", gain); v("mode", mode); v("enabled", enabled); v("limit_s", limit_s);
    v("offset_ne_m", offset_ne_m); v("legs", legs);
  }
  std::vector<std::string> Validate() const {
    Problems p;
    p.Require(count >= 1 && count <= 10, "count", "must be in 1..10");
    p.Require(gain > 0, "gain", "must be > 0");
    p.Require(mode == "slow" || mode == "fast", "mode", "must be slow or fast");
    p.Require(!limit_s || *limit_s >= 0, "limit_s", "must be >= 0");
    for (size_t i = 0; i < legs.size(); ++i) {
      p.Require(legs[i].length_m > 0, "legs." + std::to_string(i) + ".length_m", "must be > 0");
    }
    return p.Take();
  }
};

TEST(DescriberTest, EveryKeyWithItsTypeDefaultAndWhatItsValidationAccepts) {
  // GIVEN a struct with a number, an integer, a name, a flag, an optional, a vector and a list
  Fixture f;
  f.legs = {Leg{5.0}, Leg{6.0}};
  // WHEN it is described
  const std::vector<KeyDescription> keys = Describer::Describe(f, [&] { return f.Validate(); });
  // THEN each key is there, in the Visit's order, list items as key[]
  std::vector<std::string> paths;
  for (const KeyDescription& k : keys) paths.push_back(k.path);
  EXPECT_THAT(paths, ElementsAre("count", "gain", "mode", "enabled", "limit_s", "offset_ne_m", "legs", "legs[].length_m"));
  EXPECT_EQ(keys[0].type, "integer");
  EXPECT_EQ(keys[0].value, "3");
  EXPECT_THAT(keys[0].accepted, ElementsAre("must be in 1..10"));
  EXPECT_EQ(keys[1].value, "0.5");
  EXPECT_THAT(keys[1].accepted, ElementsAre("must be > 0"));
  EXPECT_THAT(keys[2].accepted, ElementsAre("must be slow or fast"));
  EXPECT_EQ(keys[3].type, "flag");
  // AND an optional key is marked so, with no default, and still probed
  EXPECT_TRUE(keys[4].optional);
  EXPECT_EQ(keys[4].value, "");
  EXPECT_THAT(keys[4].accepted, ElementsAre("must be >= 0"));
  // AND a key its validation says nothing of accepts anything
  EXPECT_EQ(keys[5].value, "[1, -1]");
  EXPECT_THAT(keys[5].accepted, IsEmpty());
  // AND a list's item is described from the item's defaults, probed as the list's only item
  EXPECT_EQ(keys[6].value, "2 items");
  EXPECT_EQ(keys[7].value, "2");
  EXPECT_THAT(keys[7].accepted, ElementsAre("must be > 0"));
  // AND the struct is left as it was
  EXPECT_EQ(f.count, 3);
  EXPECT_FALSE(f.limit_s.has_value());
  ASSERT_EQ(f.legs.size(), 2u);
  EXPECT_EQ(f.legs[1].length_m, 6.0);
}

}  // namespace
}  // namespace heli::config

// A campaign's draws: each distribution's moments and bounds against its closed form over many
// runs, a run's values from the campaign seed, its index and the key alone, and every bad
// dispersion named by its key.
#include "campaign/dispersion.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "core/config.h"

namespace heli::campaign {
namespace {

using ::testing::HasSubstr;

constexpr long kRuns = 20000;

// A file of dispersions alone (the campaign file's list).
struct DispersionFile {
  std::vector<Dispersion> dispersions;
  template <class V>
  void Visit(V& v) {
    v("dispersions", dispersions);
  }
  std::vector<std::string> Validate() const {
    config::Problems p;
    for (size_t i = 0; i < dispersions.size(); ++i) {
      p.Nest("dispersions." + std::to_string(i), dispersions[i].Validate());
    }
    return p.Take();
  }
};

// A YAML value read back as a 3-vector.
struct Vector3 {
  Eigen::Vector3d v{Eigen::Vector3d::Zero()};
  template <class W>
  void Visit(W& w) {
    w("v", v);
  }
  std::vector<std::string> Validate() const { return {}; }
};

std::vector<Dispersion> Load(const std::string& yaml) {
  DispersionFile file;
  config::Load(config::Document::Parse(yaml, "campaign.yaml"), file);
  return file.dispersions;
}

std::vector<double> Values(const std::vector<Dispersion>& d, size_t which, std::uint64_t seed = 11) {
  std::vector<double> out;
  for (long i = 0; i < kRuns; ++i) out.push_back(std::stod(DrawRun(d, seed, i)[which].text));
  return out;
}

double Mean(const std::vector<double>& x) {
  double s = 0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double Sd(const std::vector<double>& x) {
  const double m = Mean(x);
  double s = 0;
  for (const double v : x) s += (v - m) * (v - m);
  return std::sqrt(s / static_cast<double>(x.size() - 1));
}

TEST(DispersionTest, NormalAndUniformHaveTheirMomentsAndTheTruncationItsBounds) {
  const auto d = Load(R"(dispersions:
  - {key: plant.mass_kg, normal: {mean: 2300, sigma: 60}}
  - {key: a.b, uniform: {low: -2, high: 6}}
  - {key: c, normal: {mean: 0, sigma: 1, low: -1, high: 2}}
)");
  const std::vector<double> mass = Values(d, 0), flat = Values(d, 1), cut = Values(d, 2);
  // Five standard errors: the mean's sigma / sqrt(n); the sd's ~ sigma / sqrt(2 n).
  const double n = kRuns;
  EXPECT_NEAR(Mean(mass), 2300.0, 5 * 60 / std::sqrt(n));
  EXPECT_NEAR(Sd(mass), 60.0, 5 * 60 / std::sqrt(2 * n));
  EXPECT_NEAR(Mean(flat), 2.0, 5 * (8 / std::sqrt(12.0)) / std::sqrt(n));
  EXPECT_NEAR(Sd(flat), 8 / std::sqrt(12.0), 0.03);
  for (const double v : flat) ASSERT_TRUE(v >= -2 && v < 6) << v;
  for (const double v : cut) ASSERT_TRUE(v >= -1 && v <= 2) << v;
  // The standard normal cut to [-1, 2]: mean (phi(-1) - phi(2)) / (Phi(2) - Phi(-1)).
  const auto phi = [](double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * std::numbers::pi); };
  const auto cdf = [](double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); };
  const double z = cdf(2) - cdf(-1);
  EXPECT_NEAR(Mean(cut), (phi(-1) - phi(2)) / z, 5 * 0.8 / std::sqrt(n));
}

TEST(DispersionTest, AChoiceFollowsItsWeights) {
  const auto d = Load(R"(dispersions:
  - {key: scene, choice: {values: [../scenes/grass.yaml, ../scenes/urban.yaml, ../scenes/sea.yaml], weights: [3, 1, 0]}}
)");
  std::map<std::string, int> counts;
  for (long i = 0; i < kRuns; ++i) ++counts[DrawRun(d, 3, i)[0].text];
  EXPECT_EQ(counts.count("../scenes/sea.yaml"), 0u);
  const double p = 0.75, share = counts["../scenes/grass.yaml"] / static_cast<double>(kRuns);
  EXPECT_NEAR(share, p, 5 * std::sqrt(p * (1 - p) / kRuns));
}

TEST(DispersionTest, AWindIsASpeedFromADirection) {
  const auto d = Load(R"(dispersions:
  - key: plant.environment.wind_ned
    wind: {speed_mps: {uniform: {low: 0, high: 12.86}}, from_deg: {uniform: {low: 0, high: 360}}}
  - {key: w2, wind: {speed_mps: {uniform: {low: 5, high: 5.0000001}}, from_deg: {uniform: {low: 90, high: 90.0000001}}}}
)");
  double largest = 0;
  for (long i = 0; i < 2000; ++i) {
    const std::vector<DrawnValue> run = DrawRun(d, 5, i);
    Vector3 wind;
    config::Load(config::Document::Parse("v: " + run[0].text, "wind"), wind);
    EXPECT_EQ(wind.v.z(), 0.0);
    largest = std::max(largest, wind.v.norm());
    ASSERT_LE(wind.v.norm(), 12.86 + 1e-9);
  }
  EXPECT_GT(largest, 12.0);
  // 5 m/s from the east blows toward the west: (0, -5, 0).
  EXPECT_THAT(DrawRun(d, 5, 0)[1].text, HasSubstr(", -5"));
}

TEST(DispersionTest, ARunsValuesDependOnTheSeedTheIndexAndTheKeyAlone) {
  const auto both = Load(R"(dispersions:
  - {key: a, uniform: {low: 0, high: 1}}
  - {key: b, normal: {mean: 0, sigma: 1}}
)");
  const auto b_alone = Load("dispersions:\n  - {key: b, normal: {mean: 0, sigma: 1}}\n");
  EXPECT_EQ(DrawRun(both, 9, 17)[1].text, DrawRun(b_alone, 9, 17)[0].text);  // a's presence changes nothing of b
  EXPECT_EQ(DrawRun(both, 9, 17)[0].text, DrawRun(both, 9, 17)[0].text);
  EXPECT_NE(DrawRun(both, 9, 17)[0].text, DrawRun(both, 9, 18)[0].text);
  EXPECT_NE(DrawRun(both, 9, 17)[0].text, DrawRun(both, 10, 17)[0].text);
  EXPECT_EQ(DrawRun(both, 9, 17)[0].Override(), "a=" + DrawRun(both, 9, 17)[0].text);
  EXPECT_NE(RunSeed(9, 17), RunSeed(9, 18));
  EXPECT_NE(RunSeed(9, 17), RunSeed(10, 17));
  // The text reads back as the very double drawn.
  const double x = std::stod(DrawRun(both, 9, 17)[1].text);
  EXPECT_EQ(config::ExactText(x), DrawRun(both, 9, 17)[1].text);
}

TEST(DispersionTest, EveryBadDispersionIsNamedByItsKey) {
  const auto problems = [](const std::string& yaml) {
    try {
      Load(yaml);
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(problems("dispersions:\n  - {key: a, normal: {mean: 0, sigma: -1}}\n"),
              HasSubstr("campaign.yaml: dispersions.0.normal.sigma"));
  EXPECT_THAT(problems("dispersions:\n  - {key: a, normal: {mean: 5, sigma: 1, low: 6}}\n"),
              HasSubstr("dispersions.0.normal.low: must be <= mean: the truncation excludes the mean"));
  EXPECT_THAT(problems("dispersions:\n  - {key: a, uniform: {low: 2, high: 1}}\n"),
              HasSubstr("dispersions.0.uniform.high"));
  EXPECT_THAT(problems("dispersions:\n  - {key: a}\n"),
              HasSubstr("dispersions.0.normal|uniform|choice|wind: give exactly one of the four"));
  EXPECT_THAT(problems("dispersions:\n  - {key: a, uniform: {low: 0, high: 1}, choice: {values: [1]}}\n"),
              HasSubstr("give exactly one of the four"));
  EXPECT_THAT(problems("dispersions:\n  - {key: a, choice: {values: [x, y], weights: [1]}}\n"),
              HasSubstr("dispersions.0.choice.weights"));
  EXPECT_THAT(problems("dispersions:\n  - {key: a, uniform: {low: 0, high: 1, mode: 3}}\n"),
              HasSubstr("dispersions.0.uniform.mode"));  // an unknown key
  EXPECT_THAT(problems("dispersions:\n  - {key: w, wind: {speed_mps: {uniform: {low: -1, high: 3}}, "
                       "from_deg: {uniform: {low: 0, high: 360}}}}\n"),
              HasSubstr("dispersions.0.wind.speed_mps.uniform.low: must be >= 0"));
}

}  // namespace
}  // namespace heli::campaign

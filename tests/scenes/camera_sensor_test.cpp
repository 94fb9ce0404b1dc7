#include "scenes/camera_sensor.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/check.h"
#include "core/config.h"

namespace heli::scenes {
namespace {

constexpr std::uint64_t kSeed = 11;
const CameraGeometry kGeometry{};

Image Field(std::uint8_t value, FieldParity parity = FieldParity::kEven) {
  const FieldIntrinsics k = MakeFieldIntrinsics(kGeometry, parity);
  Image image;
  image.width = k.width_px;
  image.height = k.height_px;
  image.stride = k.width_px;
  image.parity = parity;
  image.pixels.assign(static_cast<size_t>(k.width_px) * k.height_px, value);
  return image;
}

// Effects with noise as small as the model allows (1e7 electrons: shot noise <= 0.08 DN).
CameraEffects Quiet() {
  CameraEffects e;
  e.full_well_electrons = 1e7;
  e.read_noise_dn = 0.0;
  e.vignetting = 0.0;
  return e;
}

void MeanAndStd(const Image& image, double* mean, double* stddev) {
  double sum = 0, sum_sq = 0;
  for (const std::uint8_t p : image.pixels) {
    sum += p;
    sum_sq += static_cast<double>(p) * p;
  }
  const double n = static_cast<double>(image.pixels.size());
  *mean = sum / n;
  *stddev = std::sqrt(sum_sq / n - *mean * *mean);
}

TEST(CameraSensorTest, LookupTableHas45LevelsFromBlackToWhite) {
  // GIVEN the paper's 45 gray levels  WHEN the frame grabber's table is built
  const auto lut = GrayLevelLut(45);
  // THEN it is monotone with exactly 45 outputs, 0 and 255 among them
  const std::set<std::uint8_t> levels(lut.begin(), lut.end());
  EXPECT_EQ(levels.size(), 45u);
  EXPECT_EQ(*levels.begin(), 0);
  EXPECT_EQ(*levels.rbegin(), 255);
  for (size_t i = 1; i < lut.size(); ++i) EXPECT_GE(lut[i], lut[i - 1]) << i;
}

TEST(CameraSensorTest, ExposedRampHas45DistinctLevels) {
  // GIVEN a field holding every input value 0..255, and the default 45 gray levels
  Image ramp = Field(0);
  for (size_t i = 0; i < ramp.pixels.size(); ++i) ramp.pixels[i] = static_cast<std::uint8_t>(i % 256);
  CameraSensor sensor(Quiet(), kGeometry, kSeed);
  // WHEN exposed
  const Image out = sensor.Expose(ramp);
  // THEN exactly 45 distinct values come out, spread over 0..255
  const std::set<std::uint8_t> levels(out.pixels.begin(), out.pixels.end());
  EXPECT_EQ(levels.size(), 45u);
  EXPECT_EQ(*levels.begin(), 0);
  EXPECT_EQ(*levels.rbegin(), 255);
}

TEST(CameraSensorTest, FlatFieldNoiseMatchesTheShotAndReadNoiseModel) {
  struct Case {
    std::uint8_t radiance_dn;
    double gain, full_well_electrons, read_noise_dn;
  };
  const Case cases[] = {{100, 2.0, 20000, 1.5}, {50, 1.0, 20000, 0.0}, {200, 1.0, 20000, 0.0}, {120, 1.0, 1e6, 3.0}};
  for (const Case& c : cases) {
    // GIVEN a flat field, no vignetting, an identity lookup table
    CameraEffects e;
    e.gain = c.gain;
    e.full_well_electrons = c.full_well_electrons;
    e.read_noise_dn = c.read_noise_dn;
    e.vignetting = 0.0;
    e.gray_levels = 256;
    CameraSensor sensor(e, kGeometry, kSeed);
    // WHEN exposed
    double mean = 0, stddev = 0;
    MeanAndStd(sensor.Expose(Field(c.radiance_dn)), &mean, &stddev);
    // THEN mean = gain * signal and variance = gain^2 * signal / (e-/DN) + read^2 + 1/12
    // (the last term: rounding to integer DN)
    const double electrons_per_dn = c.full_well_electrons / 255.0;
    const double expected_std = std::sqrt(c.gain * c.gain * c.radiance_dn / electrons_per_dn +
                                          c.read_noise_dn * c.read_noise_dn + 1.0 / 12.0);
    constexpr double kRelStdTolerance = 0.03;  // 218k samples: sampling error ~0.2 %; rounding model ~1 %
    constexpr double kMeanToleranceDn = 0.05;  // sampling error of the mean ~0.006 DN
    EXPECT_NEAR(stddev, expected_std, kRelStdTolerance * expected_std) << "radiance " << int{c.radiance_dn};
    EXPECT_NEAR(mean, c.gain * c.radiance_dn, kMeanToleranceDn) << "radiance " << int{c.radiance_dn};
  }
}

TEST(CameraSensorTest, VignettingFollowsCos4OfTheOffAxisAngle) {
  // GIVEN full cos^4 vignetting and a flat field of 200 DN
  CameraEffects e = Quiet();
  e.vignetting = 1.0;
  e.gray_levels = 256;
  CameraSensor sensor(e, kGeometry, kSeed);
  const Image out = sensor.Expose(Field(200, FieldParity::kOdd));
  // THEN each pixel is 200 cos^4(theta), theta its ray's angle off the optical axis
  const FieldIntrinsics k = MakeFieldIntrinsics(kGeometry, FieldParity::kOdd);
  constexpr double kRoundingDn = 0.6;  // rounding to integer DN plus the quiet noise
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{755, 287}, std::pair{378, 144}, std::pair{700, 20}}) {
    const double cos2 = 1.0 / k.Ray(Eigen::Vector2d(u, v)).squaredNorm();
    EXPECT_NEAR(out.at(v, u), 200.0 * cos2 * cos2, kRoundingDn) << u << "," << v;
  }
  EXPECT_LT(out.at(0, 0), 110) << "an 8 mm lens on a 2/3-inch CCD loses half at the corners";
}

TEST(CameraSensorTest, GainScalesTheSignal) {
  // GIVEN gain 1.5 and no vignetting, identity table
  CameraEffects e = Quiet();
  e.gain = 1.5;
  e.gray_levels = 256;
  CameraSensor sensor(e, kGeometry, kSeed);
  // WHEN a flat 100 DN field is exposed  THEN it reads 150 DN
  EXPECT_EQ(sensor.Expose(Field(100)).at(144, 378), 150);
}

TEST(CameraSensorTest, SameSeedSameFieldsOtherSeedOtherNoise) {
  // GIVEN two sensors of one seed, and (with an identity table) one more of another
  CameraSensor a(CameraEffects{}, kGeometry, kSeed), b(CameraEffects{}, kGeometry, kSeed);
  CameraEffects fine_levels;
  fine_levels.gray_levels = 256;  // so that noise is not all swallowed by the 45 levels
  CameraSensor d(fine_levels, kGeometry, kSeed), e(fine_levels, kGeometry, kSeed + 1);
  // WHEN each exposes the same fields
  const Image a1 = a.Expose(Field(128)), a2 = a.Expose(Field(128));
  const Image b1 = b.Expose(Field(128)), b2 = b.Expose(Field(128));
  // THEN the same seed gives the same sequence, bit for bit
  EXPECT_TRUE(a1.pixels == b1.pixels);
  EXPECT_TRUE(a2.pixels == b2.pixels);
  // AND successive fields and other seeds get fresh noise
  EXPECT_FALSE(a1.pixels == a2.pixels);
  EXPECT_FALSE(d.Expose(Field(128)).pixels == e.Expose(Field(128)).pixels);
}

TEST(CameraSensorTest, ValidateReportsEveryBadField) {
  // GIVEN effects with every field out of range
  CameraEffects e;
  e.gain = 0;
  e.full_well_electrons = 10;
  e.read_noise_dn = -1;
  e.vignetting = 1.5;
  e.gray_levels = 1;
  // WHEN validated  THEN each is named
  const std::vector<std::string> problems = e.Validate();
  ASSERT_EQ(problems.size(), 5u);
  const char* keys[] = {"gain", "full_well_electrons", "read_noise_dn", "vignetting", "gray_levels"};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(problems[i].rfind(keys[i], 0), 0u) << problems[i];
  EXPECT_TRUE(CameraEffects{}.Validate().empty());
  // AND a sensor refuses them
  EXPECT_THROW(CameraSensor(e, kGeometry, kSeed), config::ConfigError);
}

TEST(CameraSensorTest, RejectsAFieldOfAnotherSize) {
  // GIVEN a sensor of the 756 x 288 field  WHEN given a smaller image  THEN a broken invariant
  CameraSensor sensor(CameraEffects{}, kGeometry, kSeed);
  Image small = Field(0);
  small.width = 100;
  EXPECT_THROW(sensor.Expose(small), InvariantError);
}

}  // namespace
}  // namespace heli::scenes

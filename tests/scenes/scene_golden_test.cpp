// Golden images of the scene files: one field of every scenes/<style>.yaml from a fixed pose,
// compared with tests/scenes/golden/<style>.png. A change to a style's look shows here first;
// when it is meant, regenerate the goldens and look at them:
//
//   HELI_UPDATE_GOLDEN=1 build/release/tests/heli_scenes_tests --gtest_filter='*SceneGolden*'
//
// The goldens are rendered through a half-resolution camera (378 x 144 field, the same lens
// and sensor) to keep the files small; every style's shader runs all the same.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "scene_test_util.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

using test_util::DownwardCamera;
using test_util::Pose;

constexpr std::uint64_t kSeed = 7;
// The software renderer is bit-exact on one build and platform (renderer.h); another LLVM or
// CPU (another vector width in llvmpipe) may round a few pixels' float-to-8-bit conversion
// the other way: 1 DN, rarely. Any change of geometry, filtering or a style's shading moves
// whole edges and areas by many DN and shows in the mean.
constexpr double kMaxAbsDiffDn = 1.0;
constexpr double kMaxMeanAbsDiffDn = 0.05;

struct GoldenCase {
  const char* scene;
  CameraPose pose;
  TimeUs exposure_start_us;  // the sea moves: its field is drawn at the exposure's mid-point
};

void PrintTo(const GoldenCase& c, std::ostream* os) { *os << c.scene; }

// Poses that show what each style draws: grass from the hover height; the runway's
// threshold stripes, side stripes and grass from 60 m; the sea 5 s in; a street crossing;
// the whole test image with the fill around it.
const GoldenCase kCases[] = {
    {"grass", Pose({3.0, 4.0, -20.0}, DownwardCamera(0.3)), 1000},
    {"airfield", Pose({-170.0, -5.0, -60.0}, DownwardCamera(0.2)), 1000},
    {"sea", Pose({2.0, -1.0, -30.0}, DownwardCamera(0.0)), 5'000'000},
    {"urban", Pose({10.0, 20.0, -60.0}, DownwardCamera(-0.4)), 1000},
    {"image", Pose({0.0, 0.0, -20.0}, DownwardCamera(0.0)), 1000},
};

CameraGeometry HalfResolutionCamera() {
  CameraGeometry g;
  g.frame_width_px = 378;
  g.frame_height_px = 288;
  return g;
}

std::filesystem::path GoldenPath(const std::string& scene) {
  return std::filesystem::path(HELI_SOURCE_DIR) / "tests/scenes/golden" / (scene + ".png");
}

cv::Mat1b AsMat(const Image& image) {
  return cv::Mat1b(image.height, image.width, const_cast<std::uint8_t*>(image.pixels.data()),
                   static_cast<size_t>(image.stride))
      .clone();
}

class SceneGoldenTest : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(SceneGoldenTest, FieldMatchesGoldenAndRerunIsBitIdentical) {
  // GIVEN the scene file and its fixed pose
  const GoldenCase& c = GetParam();
  const SceneParams scene = test_util::LoadSceneFile(c.scene);
  std::unique_ptr<Renderer> renderer;
  try {
    renderer = Renderer::Create(scene, HalfResolutionCamera(), kSeed, RenderBackend::kSoftware);
  } catch (const RenderError& e) {
    if (e.unavailable()) GTEST_SKIP() << "EGL unavailable: " << e.what();
    throw;
  }
  // WHEN one field is rendered, then another pose, then the first again
  const auto render = [&](const CameraPose& pose) {
    return renderer->RenderField(pose, FieldParity::kEven, c.exposure_start_us, c.exposure_start_us + 2000);
  };
  const Image first = render(c.pose);
  render(Pose({31.0, -17.0, -45.0}, DownwardCamera(1.1)));
  const Image again = render(c.pose);
  // THEN the rerun is bit-identical
  EXPECT_TRUE(first.pixels == again.pixels);
  const cv::Mat1b rendered = AsMat(first);
  const std::filesystem::path golden_path = GoldenPath(c.scene);
  if (const char* update = std::getenv("HELI_UPDATE_GOLDEN"); update != nullptr && update[0] == '1') {
    std::filesystem::create_directories(golden_path.parent_path());
    ASSERT_TRUE(cv::imwrite(golden_path.string(), rendered)) << golden_path;
    GTEST_SKIP() << "wrote " << golden_path;
  }
  // AND it matches the golden to the stated tolerance
  const cv::Mat golden = cv::imread(golden_path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(golden.empty()) << golden_path << " missing: run with HELI_UPDATE_GOLDEN=1";
  ASSERT_EQ(golden.type(), CV_8UC1) << golden_path;
  ASSERT_EQ(golden.size(), rendered.size()) << golden_path;
  cv::Mat diff;
  cv::absdiff(rendered, golden, diff);
  double max_diff = 0;
  cv::minMaxLoc(diff, nullptr, &max_diff);
  EXPECT_LE(max_diff, kMaxAbsDiffDn) << c.scene;
  EXPECT_LE(cv::mean(diff)[0], kMaxMeanAbsDiffDn) << c.scene;
}

INSTANTIATE_TEST_SUITE_P(SceneFiles, SceneGoldenTest, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.scene); });

}  // namespace
}  // namespace heli::scenes

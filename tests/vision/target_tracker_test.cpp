// The moving-target mode's ternary masks and square finder against drawn squares whose centre
// and orientation are known exactly (area-sampled, so edges fall between pixels).
#include "vision/target_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/rng.h"
#include "core/rotation.h"

namespace heli::vision {
namespace {

constexpr double kHeightM = 20.0;

// A field of `gray_background` with a dark square (gray 20) of `side_m` centred on `centre_px`,
// its edges turned by `orientation_rad`, drawn at the scale the tracker assumes at `kHeightM`
// (the depth to the square's plane over the focal lengths), 8 x 8 samples per pixel.
cv::Mat1b DrawSquare(const FieldIntrinsics& k, const TargetParams& p, const Eigen::Vector2d& centre_px,
                     double orientation_rad, int gray_background = 150) {
  const double depth = kHeightM - p.height_m, mu = depth / k.fx_px, mv = depth / k.fy_px;
  const double c = std::cos(orientation_rad), s = std::sin(orientation_rad), half = 0.5 * p.side_m;
  cv::Mat1b image(k.height_px, k.width_px, static_cast<std::uint8_t>(gray_background));
  constexpr int kSub = 8;
  for (int v = 0; v < image.rows; ++v) {
    for (int u = 0; u < image.cols; ++u) {
      if (std::abs(u - centre_px.x()) * mu > 1.0 || std::abs(v - centre_px.y()) * mv > 1.0) continue;
      int inside = 0;
      for (int i = 0; i < kSub * kSub; ++i) {
        const double x = (u - centre_px.x() + (i % kSub + 0.5) / kSub - 0.5) * mu;
        const double y = (v - centre_px.y() + (i / kSub + 0.5) / kSub - 0.5) * mv;
        inside += std::max(std::abs(c * x + s * y), std::abs(-s * x + c * y)) <= half;
      }
      image(v, u) = static_cast<std::uint8_t>(std::lround(gray_background + (20.0 - gray_background) * inside / (kSub * kSub)));
    }
  }
  return image;
}

StateVector Hovering() {
  StateVector x = StateVector::Zero();
  x[kHeight] = kHeightM;
  return x;
}

TEST(TernaryMaskTest, CoversTheSquareAndItsRingByArea) {
  const TargetParams p;
  const double mu = 0.03, mv = 0.06;
  for (const double turn : {0.0, 0.3, 0.7}) {
    const TernaryMask m = MakeTernaryMask(p, turn, mu, mv);
    const double inner = std::pow(p.side_m - 2 * p.guard_m, 2) / (mu * mv);
    const double outer_m = p.side_m + 2 * p.surround_m, ring_inner_m = p.side_m + 2 * p.guard_m;
    const double ring = (outer_m * outer_m - ring_inner_m * ring_inner_m) / (mu * mv);
    EXPECT_NEAR(m.minus.size(), inner, 0.04 * inner) << turn;
    EXPECT_NEAR(m.plus.size(), ring, 0.04 * ring) << turn;
  }
}

TEST(TernaryMaskTest, RunsHoldTheSamePixelsAsTheLists) {
  const TargetParams p;
  for (const double turn : {0.0, 0.3, 0.7, 1.2}) {
    const TernaryMask m = MakeTernaryMask(p, turn, 0.027, 0.053);
    for (const auto& [points, runs] : {std::pair{&m.minus, &m.minus_runs}, std::pair{&m.plus, &m.plus_runs}}) {
      std::vector<cv::Point> expanded;
      for (const TernaryMask::Run& r : *runs) {
        for (int dx = r.dx0; dx <= r.dx1; ++dx) expanded.emplace_back(dx, r.dy);
      }
      EXPECT_EQ(expanded, *points) << turn;
    }
  }
}

TEST(RegionSumsTest, RespondsAsThePixelByPixelSumsAndReadsOnlyItsRegion) {
  // Random gray values (the full 0..255 range: the squares' sums at their largest); outside the
  // region the image it is given is poisoned, the reference reads the clean one.
  const TargetParams p;
  cv::Mat1b clean(288, 756);
  Rng rng = Rng::ForStream(3, "tests.region_sums");
  for (std::uint8_t& g : clean) g = static_cast<std::uint8_t>(rng.Uniform() * 256);
  const cv::Rect region(200, 60, 260, 150);
  cv::Mat1b poisoned(clean.size(), static_cast<std::uint8_t>(255));
  clean(region).copyTo(poisoned(region));
  const RegionSums sums(poisoned, region);
  for (const double turn : {0.0, 0.4, 1.1}) {
    for (const auto& [mu, mv] : {std::pair{0.027, 0.053}, std::pair{0.05, 0.1}}) {
      const TernaryMask m = MakeTernaryMask(p, turn, mu, mv);
      for (const cv::Point& c : {cv::Point(region.x + m.half_width_px, region.y + m.half_height_px),
                                 cv::Point(330, 135), cv::Point(region.br().x - 1 - m.half_width_px, 140)}) {
        const MaskResponse a = sums.Respond(m, c), b = Respond(clean, m, c);
        EXPECT_EQ(a.score, b.score) << turn << " " << mu << " at " << c.x << "," << c.y;
        EXPECT_EQ(a.contrast_dn, b.contrast_dn);
        EXPECT_EQ(a.ring_mean_dn, b.ring_mean_dn);
      }
    }
  }
}

TEST(TargetTrackerTest, FindsASquareAnywhereAtAnyOrientation) {
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  TargetParams p;
  p.enabled = true;
  for (const auto& [centre, turn_deg] : {std::pair{Eigen::Vector2d(200.3, 90.6), 0.0},
                                         std::pair{Eigen::Vector2d(512.8, 201.2), 23.0},
                                         std::pair{Eigen::Vector2d(377.5, 143.5), 61.5}}) {
    TargetTracker tracker(p, IntegrityParams{}, camera);
    const cv::Mat1b image = DrawSquare(k, p, centre, Rad(turn_deg));
    const TargetEstimate e = tracker.Process(image, k, Hovering(), StateMatrix::Zero(), {}, 40000);
    ASSERT_EQ(e.status, TargetStatus::kTracking) << turn_deg;
    const SquareDetection& d = *tracker.last_detection();
    EXPECT_LT((d.uv_px - centre).norm(), 0.3) << turn_deg;
    const double wrapped = std::remainder(d.orientation_rad - Rad(turn_deg), std::numbers::pi / 2);
    EXPECT_LT(std::abs(Deg(wrapped)), 2.0) << turn_deg;
  }
}

TEST(TargetTrackerTest, ASquareIsAcquiredBesideDarkerShapesWithoutALightRing) {
  // GIVEN the square (gray 20) on a light deck, and four darker shapes on the field (gray 5):
  // a long shadow strip and three blots, more of them than the spots examined when acquiring
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  TargetParams p;
  p.enabled = true;
  const Eigen::Vector2d centre(471.4, 180.7);
  cv::Mat1b image = DrawSquare(k, p, centre, Rad(17.0));
  image(cv::Rect(40, 30, 300, 28)).setTo(5);
  for (const cv::Point& blot : {cv::Point(120, 200), cv::Point(640, 60), cv::Point(300, 240)}) {
    image(cv::Rect(blot.x, blot.y, 46, 26)).setTo(5);
  }
  ASSERT_EQ(p.candidates, 4);  // as many darker shapes as spots examined (the default)
  // WHEN the field is searched for the square
  TargetTracker tracker(p, IntegrityParams{}, camera);
  const TargetEstimate e = tracker.Process(image, k, Hovering(), StateMatrix::Zero(), {}, 40000);
  // THEN it is found where it is: a dark square in a light ring, not the darkest spot
  ASSERT_EQ(e.status, TargetStatus::kTracking);
  EXPECT_LT((tracker.last_detection()->uv_px - centre).norm(), 0.3);
}

TEST(TargetTrackerTest, APaleSquareIsNoTarget) {
  // contrast below min_contrast_dn: 10 DN between square and ground
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  TargetParams p;
  p.enabled = true;
  TargetTracker tracker(p, IntegrityParams{}, camera);
  const cv::Mat1b image = DrawSquare(k, p, {300.0, 150.0}, 0.2, 30);
  EXPECT_EQ(tracker.Process(image, k, Hovering(), StateMatrix::Zero(), {}, 40000).status, TargetStatus::kNone);
}

// The fix's common error against closed forms: over the square, a tilt offset moves the
// ray's foot by the depth times the angle; away from it, a height error moves the fix along
// its ground offset from the camera by its share of the camera's height.
TEST(TargetIntegrityTest, TheFixesCommonErrorIsTheTiltTimesTheDepthAndTheHeightAlongTheOffset) {
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  const StateVector x = Hovering();
  TargetParams p;
  p.tilt_bias_sigma_deg = 0.1, p.height_sigma_m = 0.0;
  const StateMatrix none = StateMatrix::Zero();
  const double depth = kHeightM - p.height_m;
  // The principal point: the ray straight down (the camera looks along the body's down axis).
  const auto nadir = GroundPointOfPixel(x, {}, camera, k, Eigen::Vector2d(k.cx_px, k.cy_px));
  ASSERT_TRUE(nadir);
  ASSERT_LT(nadir->head<2>().norm(), 1e-9);
  const Eigen::Matrix2d tilt = TargetFixSystematicCovariance(p, camera, k, x, none, {}, {k.cx_px, k.cy_px});
  const double expected = std::pow(depth * Rad(0.1), 2);
  EXPECT_NEAR(tilt(0, 0), expected, 1e-3 * expected);
  EXPECT_NEAR(tilt(1, 1), expected, 1e-3 * expected);
  EXPECT_NEAR(tilt(0, 1), 0.0, 1e-3 * expected);

  p.tilt_bias_sigma_deg = 0.0, p.height_sigma_m = 0.1;
  const Eigen::Vector2d uv(k.cx_px + 150.0, k.cy_px - 60.0);
  StateVector on_plane = x;
  on_plane[kHeight] = depth;
  const auto foot = GroundPointOfPixel(on_plane, {}, camera, k, uv);
  ASSERT_TRUE(foot);
  // The foot's offset from the camera scales with the camera's height over the plane (level,
  // heading north: body axes are north, east, down).
  const Eigen::Vector2d g = foot->head<2>() - camera.p_cam_in_body.head<2>();
  const double camera_height = depth - camera.p_cam_in_body.z();
  const Eigen::Matrix2d height = TargetFixSystematicCovariance(p, camera, k, x, none, {}, uv);
  const Eigen::Matrix2d closed = std::pow(0.1 / camera_height, 2) * g * g.transpose();
  EXPECT_LT((height - closed).norm(), 1e-4 * closed.norm()) << height << "\n" << closed;
}

// A square tracked field after field: usable, its protection level below the alert limit and
// over the fix's true error; a square moving steadily (a car) is followed, never taken for a
// wrong detection; a square that jumps within the search window (another dark spot, the true
// one hidden) is: the fix is left out and the estimate coasts on its prediction.
class TargetFixCheckTest : public ::testing::Test {
 protected:
  TargetFixCheckTest() : k_(MakeFieldIntrinsics(camera_, FieldParity::kEven)) { p_.enabled = true; }

  // The field with the square `metres_u` right of the principal point (at the square's depth).
  TargetEstimate Field(double metres_u) {
    const double mu = (kHeightM - p_.height_m) / k_.fx_px;
    t_us_ += 20000;
    return tracker_.Process(DrawSquare(k_, p_, {k_.cx_px + metres_u / mu, k_.cy_px}, 0.3), k_, Hovering(), kHovering(),
                            {}, t_us_);
  }
  static StateMatrix kHovering() {
    StateMatrix p = StateMatrix::Zero();
    p(kHeight, kHeight) = 0.05 * 0.05;
    p(kHeading, kHeading) = std::pow(Rad(0.3), 2);
    return p;
  }

  const CameraGeometry camera_;
  const FieldIntrinsics k_;
  TargetParams p_;
  TargetTracker tracker_{p_, IntegrityParams{}, camera_};
  TimeUs t_us_{0};
};

TEST_F(TargetFixCheckTest, ASteadySquareIsUsableAndCovered) {
  TargetEstimate e;
  for (int i = 0; i < 100; ++i) e = Field(0.0);
  ASSERT_EQ(e.status, TargetStatus::kTracking);
  EXPECT_EQ(e.integrity, Integrity::kUsable);
  EXPECT_EQ(e.integrity_reasons, 0u);
  // The square straight below: the helicopter is over it.
  EXPECT_LT(e.p_ne_from_target.norm(), e.hpl_m);
  EXPECT_LT(e.hpl_m, IntegrityParams{}.alert_limit_m);
  EXPECT_GT(e.hpl_m, 5.0 * (kHeightM - p_.height_m) * Rad(0.1));  // the tilt offset's share at least
}

TEST_F(TargetFixCheckTest, ACarDrivingByIsFollowedNotExcluded) {
  for (int i = 0; i < 150; ++i) {
    const TargetEstimate e = Field(-1.5 + 0.02 * i);  // 1 m/s across the image
    ASSERT_EQ(e.status, TargetStatus::kTracking) << i;
    ASSERT_EQ(e.integrity_reasons & kIntegrityFeatureExcluded, 0u) << i;
  }
}

TEST_F(TargetFixCheckTest, ASquareThatJumpsIsLeftOut) {
  TargetEstimate before;
  for (int i = 0; i < 100; ++i) before = Field(0.0);
  const TargetEstimate e = Field(0.3);  // within the 0.4 m search
  EXPECT_EQ(e.status, TargetStatus::kCoasting);
  EXPECT_NE(e.integrity_reasons & kIntegrityFeatureExcluded, 0u);
  EXPECT_EQ(e.integrity, Integrity::kDegraded);
  EXPECT_LT((e.p_ne_from_target - before.p_ne_from_target).norm(), 0.01);
  EXPECT_EQ(Field(0.0).status, TargetStatus::kTracking);  // the square back where it was: found again
}

}  // namespace
}  // namespace heli::vision

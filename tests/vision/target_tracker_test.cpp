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
    TargetTracker tracker(p, camera);
    const cv::Mat1b image = DrawSquare(k, p, centre, Rad(turn_deg));
    const TargetEstimate e = tracker.Process(image, k, Hovering(), {}, 40000);
    ASSERT_EQ(e.status, TargetStatus::kTracking) << turn_deg;
    const SquareDetection& d = *tracker.last_detection();
    EXPECT_LT((d.uv_px - centre).norm(), 0.3) << turn_deg;
    const double wrapped = std::remainder(d.orientation_rad - Rad(turn_deg), std::numbers::pi / 2);
    EXPECT_LT(std::abs(Deg(wrapped)), 2.0) << turn_deg;
  }
}

TEST(TargetTrackerTest, APaleSquareIsNoTarget) {
  // contrast below min_contrast_dn: 10 DN between square and ground
  const CameraGeometry camera;
  const FieldIntrinsics k = MakeFieldIntrinsics(camera, FieldParity::kEven);
  TargetParams p;
  p.enabled = true;
  TargetTracker tracker(p, camera);
  const cv::Mat1b image = DrawSquare(k, p, {300.0, 150.0}, 0.2, 30);
  EXPECT_EQ(tracker.Process(image, k, Hovering(), {}, 40000).status, TargetStatus::kNone);
}

}  // namespace
}  // namespace heli::vision

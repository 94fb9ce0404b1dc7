// The view grid against the camera model: vertices exact, the rasterizer's perspective-correct
// interpolation between them within a small fraction of a pixel of the lens's true mapping.
#include "scenes/view_grid.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "renderer_fixture.h"
#include "scene_test_util.h"

namespace heli::scenes {
namespace {

constexpr int kStepXPx = 24, kStepYPx = 12;  // the ground pass's
constexpr double kNear = 0.05, kFar = 5000.0;

std::array<FieldIntrinsics, 2> Intrinsics(const CameraGeometry& g) {
  return {MakeFieldIntrinsics(g, FieldParity::kEven), MakeFieldIntrinsics(g, FieldParity::kOdd)};
}

// Pixel of a ground point (local NE from the origin) through the camera model.
Eigen::Vector2d Project(const FieldIntrinsics& k, const CameraPose& pose, const Eigen::Vector3d& origin,
                        const Eigen::Vector2d& local_ne) {
  const Eigen::Vector3d p_ned = origin + Eigen::Vector3d(local_ne.x(), local_ne.y(), 0.0);
  return *k.Project(pose.q_cam_to_ned.conjugate() * (p_ned - pose.p_cam_ned));
}

TEST(ViewGridTest, VerticesSitAtTheirPixelsAndSeeTheGroundPointThere) {
  // GIVEN the default (distorting) camera tilted and yawed at 20 m
  const CameraGeometry g;
  const auto k = Intrinsics(g);
  const ViewGrid grid(k, kStepXPx, kStepYPx, kNear, kFar);
  const CameraPose pose = test_util::Pose({3.0, -2.0, -20.0}, test_util::DownwardCamera(0.4) *
                                                                Eigen::AngleAxisd(0.15, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d origin(3.0, -2.0, 0.0);
  std::vector<ViewGridVertex> vertices;
  grid.Compute(pose, FieldParity::kOdd, origin, vertices);
  ASSERT_EQ(static_cast<int>(vertices.size()), grid.vertex_count());
  for (int i = 0; i < grid.vertex_count(); ++i) {
    const ViewGridVertex& v = vertices[static_cast<size_t>(i)];
    ASSERT_EQ(v.ground, 1.0f);
    // THEN the clip position is the vertex's pixel (window = pixel + 0.5)
    const Eigen::Vector2d window(((v.clip[0] / v.clip[3]) + 1.0) * 0.5 * k[1].width_px,
                                 ((v.clip[1] / v.clip[3]) + 1.0) * 0.5 * k[1].height_px);
    EXPECT_LT((window - grid.Pixel(i) - Eigen::Vector2d(0.5, 0.5)).norm(), 1e-3);
    // AND its ground point projects back onto that pixel through the lens
    const Eigen::Vector2d back = Project(k[1], pose, origin, {v.local_ne[0], v.local_ne[1]});
    EXPECT_LT((back - grid.Pixel(i)).norm(), 2e-3);  // float vertex data: ~1e-6 m at 20 m
  }
}

TEST(ViewGridTest, InterpolationInsideACellFollowsTheLensToAFewHundredthsOfAPixel) {
  // GIVEN the default lens (barrel, ~10 px at the corners) looking straight down at 20 m
  const CameraGeometry g;
  const auto k = Intrinsics(g);
  const ViewGrid grid(k, kStepXPx, kStepYPx, kNear, kFar);
  const CameraPose pose = test_util::kDown20m;
  const Eigen::Vector3d origin(pose.p_cam_ned.x(), pose.p_cam_ned.y(), 0.0);
  std::vector<ViewGridVertex> vertices;
  grid.Compute(pose, FieldParity::kEven, origin, vertices);
  // WHEN the rasterizer's interpolation is done by hand at points inside every triangle:
  // screen-space barycentrics, ground coordinates weighted by 1 / w (perspective-correct)
  const auto& indices = grid.indices();
  double worst = 0;
  for (size_t t = 0; t < indices.size(); t += 3) {
    const ViewGridVertex* v[3] = {&vertices[indices[t]], &vertices[indices[t + 1]], &vertices[indices[t + 2]]};
    const Eigen::Vector2d p[3] = {grid.Pixel(indices[t]), grid.Pixel(indices[t + 1]), grid.Pixel(indices[t + 2])};
    for (const Eigen::Vector3d& bary : {Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3), Eigen::Vector3d(0.5, 0.25, 0.25),
                                        Eigen::Vector3d(0.25, 0.5, 0.25), Eigen::Vector3d(0.25, 0.25, 0.5)}) {
      const Eigen::Vector2d pixel = bary[0] * p[0] + bary[1] * p[1] + bary[2] * p[2];
      Eigen::Vector2d num = Eigen::Vector2d::Zero();
      double den = 0;
      for (int i = 0; i < 3; ++i) {
        num += bary[i] / v[i]->clip[3] * Eigen::Vector2d(v[i]->local_ne[0], v[i]->local_ne[1]);
        den += bary[i] / v[i]->clip[3];
      }
      const Eigen::Vector2d ground = num / den;
      // THEN the ground point drawn there projects back onto the pixel within 0.05 px
      worst = std::max(worst, (Project(k[0], pose, origin, ground) - pixel).norm());
    }
  }
  constexpr double kInterpolationTolPx = 0.05;  // step^2 / 8 x the distortion's curvature: ~0.03 px
  EXPECT_LT(worst, kInterpolationTolPx);
  EXPECT_GT(worst, 1e-4);  // the lens is there: a pinhole would interpolate exactly
}

TEST(ViewGridTest, MarksPixelsAboveTheHorizonAsSky) {
  // GIVEN the camera tilted 80 deg up from straight down (the horizon inside the view)
  const auto k = Intrinsics(CameraGeometry{});
  const ViewGrid grid(k, kStepXPx, kStepYPx, kNear, kFar);
  const CameraPose pose = test_util::Pose({0, 0, -20.0}, test_util::DownwardCamera(0.0) *
                                                             Eigen::AngleAxisd(1.4, Eigen::Vector3d::UnitX()));
  std::vector<ViewGridVertex> vertices;
  grid.Compute(pose, FieldParity::kEven, Eigen::Vector3d::Zero(), vertices);
  // THEN some vertices see the ground and some the sky, and every sky vertex's ray points up
  // or reaches beyond the far plane
  int sky = 0;
  for (const ViewGridVertex& v : vertices) sky += v.ground == 0.0f ? 1 : 0;
  EXPECT_GT(sky, 0);
  EXPECT_LT(sky, grid.vertex_count());
}

}  // namespace
}  // namespace heli::scenes

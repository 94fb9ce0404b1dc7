#include "scenes/field_projection.h"

#include <gtest/gtest.h>

#include "core/rng.h"

namespace heli::scenes {
namespace {

// Window coordinates (GL: x right, y from row 0 of glReadPixels) of a point in camera axes.
Eigen::Vector3d WindowOf(const Eigen::Matrix4d& clip, const Eigen::Vector3d& p_in_cam, int w, int h) {
  const Eigen::Vector4d c = clip * p_in_cam.homogeneous();
  const Eigen::Vector3d ndc = c.head<3>() / c.w();
  return Eigen::Vector3d((ndc.x() + 1) * 0.5 * w, (ndc.y() + 1) * 0.5 * h, ndc.z());
}

TEST(FieldProjectionTest, ClipMatrixPutsProjectedPixelCentresAtWindowPixelCentres) {
  // GIVEN the odd field of a pinhole camera with an off-centre principal point
  CameraGeometry g;
  g.distortion = LensDistortion{};
  g.principal_offset_x_px = 3.25;
  g.principal_offset_y_px = -7.5;
  const FieldIntrinsics k = MakeFieldIntrinsics(g, FieldParity::kOdd);
  const Eigen::Matrix4d clip = ClipFromCamera(k, 0.1, 1000.0);
  Rng rng = Rng::ForStream(2, "test");
  for (int i = 0; i < 100; ++i) {
    // WHEN random points in view are projected by both
    const Eigen::Vector3d p(rng.Uniform() * 20 - 10, rng.Uniform() * 10 - 5, 1 + rng.Uniform() * 50);
    const Eigen::Vector2d uv = *k.Project(p);
    const Eigen::Vector3d win = WindowOf(clip, p, k.width_px, k.height_px);
    // THEN window = pixel + 0.5 (the centre of window pixel (u, v)), v not flipped
    constexpr double kRoundOffPx = 1e-9;  // double arithmetic only
    EXPECT_NEAR(win.x(), uv.x() + 0.5, kRoundOffPx);
    EXPECT_NEAR(win.y(), uv.y() + 0.5, kRoundOffPx);
  }
}

TEST(FieldProjectionTest, DepthSpansNearToFar) {
  // GIVEN near 0.5 m and far 800 m  WHEN points on the axis at both are projected
  const FieldIntrinsics k = MakeFieldIntrinsics(CameraGeometry{}, FieldParity::kEven);
  const Eigen::Matrix4d clip = ClipFromCamera(k, 0.5, 800.0);
  constexpr double kRoundOff = 1e-12;
  // THEN depth is -1 at near and +1 at far
  EXPECT_NEAR(WindowOf(clip, {0, 0, 0.5}, 1, 1).z(), -1.0, kRoundOff);
  EXPECT_NEAR(WindowOf(clip, {0, 0, 800.0}, 1, 1).z(), 1.0, kRoundOff);
}

TEST(FieldProjectionTest, CameraFromLocalIsTheInverseOfThePose) {
  // GIVEN a yawed, tilted pose far from the reference point, and a local origin near it
  CameraPose pose;
  pose.p_cam_ned = Eigen::Vector3d(1000.5, -2000.25, -20);
  pose.q_cam_to_ned = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, -0.1, 1).normalized()));
  const Eigen::Vector3d origin_ned(1000, -2000, 0);
  // WHEN a world point, given relative to the origin, is transformed
  const Eigen::Vector3d p_ned(1003, -1998, 0.5);
  const Eigen::Vector4d p_in_cam = CameraFromLocal(pose, origin_ned) * (p_ned - origin_ned).homogeneous();
  // THEN it is the point in camera axes
  const Eigen::Vector3d expected = pose.q_cam_to_ned.conjugate() * (p_ned - pose.p_cam_ned);
  constexpr double kRoundOff = 1e-9;
  EXPECT_LT((p_in_cam.head<3>() - expected).norm(), kRoundOff);
}

}  // namespace
}  // namespace heli::scenes

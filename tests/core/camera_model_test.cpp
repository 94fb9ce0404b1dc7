#include "core/camera_model.h"

#include <gtest/gtest.h>

namespace heli {
namespace {

TEST(CameraModelTest, PaperCameraFieldIntrinsics) {
  // GIVEN the paper's 8 mm lens on a 2/3-inch CCD, 756 x 576 frame
  const CameraGeometry g;
  const FieldIntrinsics even = MakeFieldIntrinsics(g, FieldParity::kEven);
  const FieldIntrinsics odd = MakeFieldIntrinsics(g, FieldParity::kOdd);
  // THEN a field is 756 x 288 with pixels twice as tall as wide
  EXPECT_EQ(even.width_px, 756);
  EXPECT_EQ(even.height_px, 288);
  constexpr double kTol = 1e-9;
  EXPECT_NEAR(even.fx_px, 8.0 / (8.8 / 756), kTol);
  EXPECT_NEAR(even.fy_px, 8.0 / (2 * 6.6 / 576), kTol);
  // and the odd field's lines lie half a field line lower (its cy is half a line smaller)
  EXPECT_NEAR(even.cy_px - odd.cy_px, 0.5, kTol);
  EXPECT_NEAR(even.cx_px, 377.5, kTol);
}

TEST(CameraModelTest, ProjectionJacobianMatchesFiniteDifferences) {
  const FieldIntrinsics k = MakeFieldIntrinsics(CameraGeometry{}, FieldParity::kEven);
  const Eigen::Vector3d p(1.3, -0.7, 19.0);
  const Eigen::Matrix<double, 2, 3> j = k.ProjectJacobian(p);
  constexpr double kStep = 1e-6;
  constexpr double kTol = 1e-5;  // central differences, O(step^2)
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[i] = kStep;
    const Eigen::Vector2d fd = (*k.Project(p + d) - *k.Project(p - d)) / (2 * kStep);
    EXPECT_NEAR((fd - j.col(i)).norm(), 0.0, kTol) << i;
  }
  EXPECT_FALSE(k.Project(Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(CameraModelTest, DefaultMountLooksDownWithImageTopForward) {
  const Eigen::Quaterniond q = CameraToBody(CameraGeometry{});
  constexpr double kTol = 1e-12;
  EXPECT_NEAR((q * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 0, kTol);  // optical axis down
  EXPECT_NEAR((q * -Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitX()).norm(), 0, kTol); // image up = nose
  EXPECT_NEAR((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, kTol);  // image right = right
}

}  // namespace
}  // namespace heli

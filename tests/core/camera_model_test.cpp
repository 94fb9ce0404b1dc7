#include "core/camera_model.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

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

// A lens with every Brown-Conrady term, stronger than the default, so each term shows.
CameraGeometry DistortedGeometry() {
  CameraGeometry g;
  g.distortion = {-0.21, 0.09, -0.02, 0.0012, -0.0008};
  g.principal_offset_x_px = 3.5;
  g.principal_offset_y_px = -2.0;
  return g;
}

TEST(CameraModelTest, ProjectionMatchesOpenCvForBothFields) {
  // GIVEN the camera with a distorting lens and an offset principal point, and world points
  // spread over the whole view (corners included) in front of it
  const CameraGeometry g = DistortedGeometry();
  std::vector<cv::Point3d> points;
  for (int i = -6; i <= 6; ++i) {
    for (int j = -5; j <= 5; ++j) points.emplace_back(0.55 * i / 6.0 * 20.0, 0.41 * j / 5.0 * 20.0, 20.0 + 0.3 * i);
  }
  for (const FieldParity parity : {FieldParity::kEven, FieldParity::kOdd}) {
    const FieldIntrinsics k = MakeFieldIntrinsics(g, parity);
    // WHEN OpenCV projects them with the same field camera matrix and coefficients
    const cv::Matx33d camera(k.fx_px, 0, k.cx_px, 0, k.fy_px, k.cy_px, 0, 0, 1);
    const std::vector<double> coefficients = {g.distortion.k1, g.distortion.k2, g.distortion.p1, g.distortion.p2,
                                              g.distortion.k3};  // OpenCV's order
    std::vector<cv::Point2d> expected;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera, coefficients, expected);
    // THEN every pixel agrees within 0.1 px (the bound; in fact to round-off)
    constexpr double kPixelTol = 0.1;
    double worst = 0;
    for (size_t n = 0; n < points.size(); ++n) {
      const auto uv = k.Project(Eigen::Vector3d(points[n].x, points[n].y, points[n].z));
      ASSERT_TRUE(uv.has_value());
      worst = std::max(worst, std::hypot(uv->x() - expected[n].x, uv->y() - expected[n].y));
    }
    EXPECT_LT(worst, kPixelTol);
    EXPECT_LT(worst, 1e-9);
  }
}

TEST(CameraModelTest, RayUndoesTheDistortionAndTheJacobianIncludesIt) {
  // GIVEN the distorting lens
  const FieldIntrinsics k = MakeFieldIntrinsics(DistortedGeometry(), FieldParity::kOdd);
  // THEN a pixel's ray projects back onto the pixel, at the corners too
  for (const Eigen::Vector2d& uv : {Eigen::Vector2d(0, 0), Eigen::Vector2d(755, 287), Eigen::Vector2d(378, 10),
                                   Eigen::Vector2d(12, 200)}) {
    const auto back = k.Project(7.0 * k.Ray(uv));
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - uv).norm(), 1e-9) << uv.transpose();
  }
  // AND the projection's Jacobian is its central difference
  const Eigen::Vector3d p(5.1, -3.7, 18.0);
  const Eigen::Matrix<double, 2, 3> j = k.ProjectJacobian(p);
  constexpr double kStep = 1e-5;
  for (int c = 0; c < 3; ++c) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[c] = kStep;
    const Eigen::Vector2d fd = (*k.Project(p + d) - *k.Project(p - d)) / (2 * kStep);
    EXPECT_LT((fd - j.col(c)).norm(), 1e-6) << c;
  }
}

TEST(CameraModelTest, RejectsALensThatFoldsTheImage) {
  CameraGeometry g;
  g.distortion.k1 = -1.5;  // the radial factor turns back inside the view
  const std::vector<std::string> problems = g.Validate();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("distortion_k1"), std::string::npos);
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

// Scene objects: trajectories against closed forms, and the rendered outline against the
// camera model's (the truth the metrics get), to a fraction of a pixel.
#include "scenes/objects.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "renderer_fixture.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

const world::SeaSurface kCalm;  // no waves: nothing rides

FlatObjectParams CircleTarget() {
  FlatObjectParams o;
  o.name = "target";
  o.length_m = 1.0;
  o.width_m = 1.0;
  o.height_m = 1.5;
  o.trajectory.kind = "circle";
  o.trajectory.centre_ne_m = Eigen::Vector2d(0.0, 40.0);
  o.trajectory.radius_m = 40.0;
  o.trajectory.speed_mps = 15.0 / 3.6;
  o.trajectory.phase_deg = 270.0;  // due west of the centre: at the origin at t = 0
  return o;
}

TEST(TrajectoryTest, CircleKeepsItsRadiusSpeedAndTangentHeading) {
  // GIVEN the car's 40 m circle at 15 km/h, clockwise, through the origin at t = 0
  const FlatObjectParams o = CircleTarget();
  const ObjectPose p0 = PoseAt(o, kCalm, 0.0);
  EXPECT_LT((p0.p_ned - Eigen::Vector3d(0, 0, -1.5)).norm(), 1e-9);
  EXPECT_NEAR(std::remainder(p0.heading_rad, 2 * kPi), 0.0, 1e-12);  // heading north there
  // THEN after t it is on the circle, the arc speed t along, heading along the tangent
  constexpr double kT = 7.3;
  const ObjectPose p = PoseAt(o, kCalm, kT);
  const Eigen::Vector2d r = p.p_ned.head<2>() - o.trajectory.centre_ne_m;
  EXPECT_NEAR(r.norm(), 40.0, 1e-9);
  const double swept = std::acos(std::clamp(r.normalized().dot(Eigen::Vector2d(0, -1)), -1.0, 1.0));
  EXPECT_NEAR(swept * 40.0, o.trajectory.speed_mps * kT, 1e-9);
  const Eigen::Vector2d tangent(std::cos(p.heading_rad), std::sin(p.heading_rad));
  EXPECT_NEAR(tangent.dot(r.normalized()), 0.0, 1e-12);
  // AND clockwise seen from above: from west of the centre it moves north first
  EXPECT_GT(PoseAt(o, kCalm, 0.1).p_ned.x(), 0.0);
}

TEST(TrajectoryTest, DriftMovesAtItsVelocityAndABoatRidesTheWaves) {
  // GIVEN a hatch 0.9 m up on the lifeboat, drifting at (0.3, -0.2) m/s heading 60 deg in SS4
  FlatObjectParams o;
  o.height_m = 0.9;
  o.trajectory.kind = "drift";
  o.trajectory.heading_deg = 60.0;
  o.trajectory.velocity_ne_mps = Eigen::Vector2d(0.3, -0.2);
  o.trajectory.boat = "lifeboat";
  o.trajectory.seakeeping = world::BoatSeakeepingParams{};
  world::SeaSpectrumParams ss4;
  ss4.significant_height_m = 1.88;
  ss4.peak_period_s = 8.8;
  const world::SeaSurface sea(ss4, 2);
  // THEN on a calm sea it is at start + v t, 0.9 m up, level
  const ObjectPose calm = PoseAt(o, kCalm, 1.25);
  EXPECT_NEAR(calm.p_ned.x(), 0.375, 1e-12);
  EXPECT_NEAR(calm.p_ned.y(), -0.25, 1e-12);
  EXPECT_NEAR(calm.p_ned.z(), -0.9, 1e-12);
  EXPECT_EQ(calm.roll_rad, 0.0);
  // AND on the waves the waterplane heaves, rolls and pitches as world::BoatResponse says, the
  // hatch turning with it about the waterplane's centre (0.9 m along the boat's up axis)
  const world::BoatMotion m =
      world::BoatResponse(sea, *o.trajectory.seakeeping, {{0.375, -0.25}, Rad(60.0), {0.3, -0.2}}, 1.25);
  const ObjectPose riding = PoseAt(o, sea, 1.25);
  EXPECT_EQ(riding.roll_rad, m.roll_rad);
  EXPECT_EQ(riding.pitch_rad, m.pitch_rad);
  EXPECT_GT(std::abs(m.roll_rad), 1e-3);
  const Eigen::Vector3d up_axis = riding.Rotation() * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d waterplane(0.375, -0.25, -m.heave_m);
  EXPECT_LT((riding.p_ned - (waterplane + 0.9 * up_axis)).norm(), 1e-12);
  EXPECT_NEAR((CornersAt(o, sea, 1.25)[0] - riding.p_ned).dot(up_axis), 0.0, 1e-12);  // the deck's plane
}

TEST(TrajectoryTest, ValidateNamesTheKeys) {
  FlatObjectParams o;
  o.trajectory.kind = "orbit";
  o.width_m = -1;
  const auto problems = o.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("width_m"), std::string::npos);
  EXPECT_NE(problems[1].find("trajectory.kind"), std::string::npos);
}

// Area and centroid of a polygon (shoelace).
std::pair<double, Eigen::Vector2d> AreaCentroid(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& u = p[i];
    const Eigen::Vector2d& v = p[(i + 1) % p.size()];
    const double cross = u.x() * v.y() - v.x() * u.y();
    a += cross;
    c += (u + v) * cross;
  }
  return {0.5 * std::abs(a), c / (3.0 * a)};
}

class ObjectRenderTest : public test_util::RendererFixture {};

TEST_F(ObjectRenderTest, RenderedTargetHasTheTrueOutlineToAFractionOfAPixel) {
  // GIVEN the black square 1.5 m up under a camera 20 m up, yawed and a little tilted, at an
  // instant when the car is a few metres along its circle
  SceneParams with;
  with.objects = {CircleTarget()};
  with.lighting.ambient_fraction = 1.0;  // no shadow: the darkening is the target's alone
  const auto renderer = Renderer::Create(with, CameraGeometry{}, test_util::kSeed, RenderBackend::kSoftware);
  constexpr double kT = 1.0;
  const Eigen::Vector3d target = PoseAt(with.objects[0], kCalm, kT).p_ned;
  const CameraPose pose = test_util::Pose({target.x() + 1.3, target.y() - 0.7, -20.0},
                                          test_util::DownwardCamera(0.5) * Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()));
  const auto t_us = static_cast<TimeUs>(kT * 1e6);
  // WHEN the field is rendered with it and without it (the ground alone, same pose)
  const Image on = renderer->RenderField(pose, FieldParity::kOdd, t_us - 1000, t_us + 1000);
  const Image off = renderer_->RenderField(pose, FieldParity::kOdd, t_us - 1000, t_us + 1000);
  // THEN the share of each pixel it darkens to its radiance, summed, is the true outline's area,
  // and the share-weighted centroid is the outline's centroid
  const double target_dn = 255.0 * 0.04;
  double area = 0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int v = 0; v < on.height; ++v) {
    for (int u = 0; u < on.width; ++u) {
      const double ground = off.at(v, u), here = on.at(v, u);
      if (ground - target_dn < 20.0) continue;  // too dark a ground pixel to tell the share
      const double share = std::clamp((ground - here) / (ground - target_dn), 0.0, 1.0);
      area += share;
      moment += share * Eigen::Vector2d(u, v);
    }
  }
  const FieldIntrinsics k = MakeFieldIntrinsics(CameraGeometry{}, FieldParity::kOdd);
  const VisibleObject truth = VisibleObjects(with.objects, kCalm, k, pose, kT)[0];
  ASSERT_TRUE(truth.fully_in_view);
  const auto [true_area, true_centroid] = AreaCentroid(truth.corners_px);
  ASSERT_GT(true_area, 500.0);  // ~36 x 18 field pixels
  constexpr double kAreaTol = 0.01;        // 8-bit rounding of the edge pixels' shares
  constexpr double kCentroidTolPx = 0.05;  // and the coverage approximation at the corners
  EXPECT_NEAR(area / true_area, 1.0, kAreaTol);
  EXPECT_LT((moment / area - true_centroid).norm(), kCentroidTolPx);
}

TEST_F(ObjectRenderTest, ShadowFallsWhereTheSunCastsTheOutlineAndKeepsTheAmbientLight) {
  // GIVEN a 1 m square 3 m up, the sun in the east 45 deg high: its shadow 3 m west on the ground
  SceneParams with;
  FlatObjectParams o;
  o.name = "board";
  o.height_m = 3.0;
  with.objects = {o};
  with.lighting.sun_azimuth_deg = 90.0;
  with.lighting.sun_elevation_deg = 45.0;
  const auto renderer = Renderer::Create(with, CameraGeometry{}, test_util::kSeed, RenderBackend::kSoftware);
  const CameraPose pose = test_util::Pose({0.4, -1.2, -20.0}, test_util::DownwardCamera(0.3));
  const Image on = renderer->RenderField(pose, FieldParity::kEven, 0, 2000);
  const Image off = renderer_->RenderField(pose, FieldParity::kEven, 0, 2000);
  // WHEN the darkening away from the board is measured as the share of each pixel in shadow
  const FieldIntrinsics k = MakeFieldIntrinsics(CameraGeometry{}, FieldParity::kEven);
  const VisibleObject board = VisibleObjects(with.objects, kCalm, k, pose, 0.0)[0];
  std::vector<Eigen::Vector2d> shadow;
  for (const Eigen::Vector3d& c : CornersAt(o, kCalm, 0.0)) {
    const Eigen::Vector3d p(c.x(), c.y() - 3.0, 0.0);  // 3 m west
    shadow.push_back(*k.Project(pose.q_cam_to_ned.conjugate() * (p - pose.p_cam_ned)));
  }
  const double keep = with.lighting.ambient_fraction;
  double area = 0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int v = 0; v < on.height; ++v) {
    for (int u = 0; u < on.width; ++u) {
      if ((Eigen::Vector2d(u, v) - board.centre_px).norm() < 60.0) continue;  // the board itself
      const double ground = off.at(v, u);
      if (ground < 40.0) continue;  // too dark to tell the share
      const double share = std::clamp((ground - on.at(v, u)) / (ground * (1.0 - keep)), 0.0, 1.0);
      area += share;
      moment += share * Eigen::Vector2d(u, v);
    }
  }
  // THEN it is the cast outline: its area and centroid through the lens
  const auto [true_area, true_centroid] = AreaCentroid(shadow);
  constexpr double kAreaTol = 0.03;       // 8-bit rounding of a darkening by 0.7 of ~100 DN
  constexpr double kCentroidTolPx = 0.1;
  EXPECT_NEAR(area / true_area, 1.0, kAreaTol);
  EXPECT_LT((moment / area - true_centroid).norm(), kCentroidTolPx);
}

TEST_F(ObjectRenderTest, BoxCoversTheHullOfItsCornersWithTheFacesItShows) {
  // GIVEN a near-black 4 x 2 x 3 m box seen from beside and above (top and two sides in view),
  // no shadows
  SceneParams with;
  BoxObjectParams b;
  b.length_m = 4.0;
  b.width_m = 2.0;
  b.height_m = 3.0;
  b.albedo = 0.0;
  b.trajectory.heading_deg = 30.0;
  with.boxes = {b};
  with.lighting.ambient_fraction = 1.0;
  const auto renderer = Renderer::Create(with, CameraGeometry{}, test_util::kSeed, RenderBackend::kSoftware);
  const CameraPose pose = test_util::Pose({-4.0, -5.0, -20.0}, test_util::DownwardCamera(0.0));
  const Image on = renderer->RenderField(pose, FieldParity::kEven, 0, 2000);
  const Image off = renderer_->RenderField(pose, FieldParity::kEven, 0, 2000);
  // WHEN the share of each pixel it darkens to black is summed
  double area = 0;
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (int v = 0; v < on.height; ++v) {
    for (int u = 0; u < on.width; ++u) {
      const double ground = off.at(v, u);
      if (ground < 30.0) continue;
      const double share = std::clamp((ground - on.at(v, u)) / ground, 0.0, 1.0);
      area += share;
      moment += share * Eigen::Vector2d(u, v);
    }
  }
  // THEN it is the convex hull of its eight corners through the lens (the visible faces tile it)
  const FieldIntrinsics k = MakeFieldIntrinsics(CameraGeometry{}, FieldParity::kEven);
  const VisibleObject truth = VisibleBoxes(with.boxes, kCalm, k, pose, 0.0)[0];
  ASSERT_TRUE(truth.fully_in_view);
  ASSERT_EQ(truth.corners_px.size(), 6u);  // top and two sides: a hexagon
  const auto [true_area, true_centroid] = AreaCentroid(truth.corners_px);
  // Shared edges between drawn faces are hard steps (the faces split their pixels); only the
  // silhouette is ramped: area and centroid as the flat target's.
  constexpr double kAreaTol = 0.01;
  constexpr double kCentroidTolPx = 0.05;
  EXPECT_NEAR(area / true_area, 1.0, kAreaTol);
  EXPECT_LT((moment / area - true_centroid).norm(), kCentroidTolPx);
}

}  // namespace
}  // namespace heli::scenes

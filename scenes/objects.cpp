#include "scenes/objects.h"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::scenes {

std::vector<std::string> TrajectoryParams::Validate() const {
  config::Problems p;
  p.Require(kind == "fixed" || kind == "circle" || kind == "drift", "kind",
            "must be one of: fixed, circle, drift (got \"" + kind + "\")");
  p.Require(centre_ne_m.allFinite(), "centre_ne_m", "must be finite");
  p.Require(std::isfinite(radius_m) && radius_m > 0, "radius_m", "must be > 0");
  p.Require(std::isfinite(speed_mps) && speed_mps >= 0 && speed_mps < 100, "speed_mps", "must be in 0..100 m/s");
  p.Require(velocity_ne_mps.allFinite() && velocity_ne_mps.norm() < 100, "velocity_ne_mps", "must be below 100 m/s");
  p.Require(std::isfinite(bob_amplitude_m) && bob_amplitude_m >= 0 && bob_amplitude_m < 10, "bob_amplitude_m",
            "must be in 0..10 m");
  p.Require(std::isfinite(bob_period_s) && bob_period_s > 0, "bob_period_s", "must be > 0");
  p.Require(std::isfinite(roll_amplitude_deg) && std::abs(roll_amplitude_deg) < 45, "roll_amplitude_deg",
            "must be within +-45 deg");
  return p.Take();
}

std::vector<std::string> FlatObjectParams::Validate() const {
  config::Problems p;
  p.Require(!name.empty(), "name", "must not be empty");
  p.Require(std::isfinite(length_m) && length_m > 0 && length_m < 1000, "length_m", "must be in (0, 1000) m");
  p.Require(std::isfinite(width_m) && width_m > 0 && width_m < 1000, "width_m", "must be in (0, 1000) m");
  p.Require(std::isfinite(height_m) && height_m >= 0 && height_m < 100, "height_m", "must be in 0..100 m");
  p.Require(std::isfinite(albedo) && albedo >= 0 && albedo <= 1, "albedo", "must be in 0..1");
  p.Nest("trajectory", trajectory.Validate());
  return p.Take();
}

namespace {

// A trajectory's pose at t_s for a surface `height_m` above the ground.
ObjectPose TrajectoryPose(const TrajectoryParams& tr, double height_m, double t_s) {
  ObjectPose pose;
  Eigen::Vector2d ne = tr.centre_ne_m;
  double down = -height_m;
  if (tr.kind == "circle") {
    // Bearing from the centre advances by speed / radius; the heading is along the path.
    const double sign = tr.clockwise ? 1.0 : -1.0;
    const double bearing = Rad(tr.phase_deg) + sign * tr.speed_mps / tr.radius_m * t_s;
    ne += tr.radius_m * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    pose.heading_rad = bearing + sign * 0.5 * kPi;
  } else {
    pose.heading_rad = Rad(tr.heading_deg);
    if (tr.kind == "drift") {
      ne += tr.velocity_ne_mps * t_s;
      const double phase = 2.0 * kPi * t_s / tr.bob_period_s;
      down -= tr.bob_amplitude_m * std::sin(phase);
      pose.roll_rad = Rad(tr.roll_amplitude_deg) * std::cos(phase);
    }
  }
  pose.p_ned = Eigen::Vector3d(ne.x(), ne.y(), down);
  return pose;
}

}  // namespace

ObjectPose PoseAt(const FlatObjectParams& o, double t_s) { return TrajectoryPose(o.trajectory, o.height_m, t_s); }

std::vector<std::string> BoxObjectParams::Validate() const {
  config::Problems p;
  p.Require(!name.empty(), "name", "must not be empty");
  p.Require(std::isfinite(length_m) && length_m > 0 && length_m < 1000, "length_m", "must be in (0, 1000) m");
  p.Require(std::isfinite(width_m) && width_m > 0 && width_m < 1000, "width_m", "must be in (0, 1000) m");
  p.Require(std::isfinite(height_m) && height_m > 0 && height_m < 500, "height_m", "must be in (0, 500) m");
  p.Require(std::isfinite(albedo) && albedo >= 0 && albedo <= 1, "albedo", "must be in 0..1");
  p.Nest("trajectory", trajectory.Validate());
  return p.Take();
}

std::vector<Eigen::Vector3d> BoxCornersAt(const BoxObjectParams& box, double t_s) {
  const ObjectPose base = TrajectoryPose(box.trajectory, 0.0, t_s);
  const Eigen::Matrix3d r = QuatFromEuler321({base.heading_rad, 0.0, base.roll_rad}).toRotationMatrix();
  const double l = 0.5 * box.length_m, w = 0.5 * box.width_m;
  std::vector<Eigen::Vector3d> corners;
  for (const double up : {0.0, box.height_m}) {
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(l, -w), Eigen::Vector2d(l, w), Eigen::Vector2d(-l, w), Eigen::Vector2d(-l, -w)}) {
      corners.push_back(base.p_ned + r * Eigen::Vector3d(c.x(), c.y(), -up));
    }
  }
  return corners;
}

std::vector<Eigen::Vector3d> CornersAt(const FlatObjectParams& o, double t_s) {
  const ObjectPose pose = PoseAt(o, t_s);
  const Eigen::Matrix3d r = QuatFromEuler321({pose.heading_rad, 0.0, pose.roll_rad}).toRotationMatrix();
  const double l = 0.5 * o.length_m, w = 0.5 * o.width_m;
  std::vector<Eigen::Vector3d> corners;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(l, -w), Eigen::Vector2d(l, w), Eigen::Vector2d(-l, w), Eigen::Vector2d(-l, -w)}) {
    corners.push_back(pose.p_ned + r * Eigen::Vector3d(c.x(), c.y(), 0.0));
  }
  return corners;
}

namespace {

// What the camera sees of an object with these corners (centre: their mean's pixel); with
// `hull`, the outline is the convex hull of the corners' pixels, else the corners in order.
VisibleObject SeeCorners(const std::string& name, const std::vector<Eigen::Vector3d>& corners, const FieldIntrinsics& k,
                         const CameraPose& pose, bool hull) {
  const Eigen::Quaterniond q_ned_to_cam = pose.q_cam_to_ned.normalized().conjugate();
  VisibleObject v;
  v.name = name;
  bool all_in_front = true, all_in = true, any_in = false;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& c : corners) {
    centre += c / static_cast<double>(corners.size());
    const auto uv = k.Project(q_ned_to_cam * (c - pose.p_cam_ned));
    if (!uv) {
      all_in_front = false;
      continue;
    }
    v.corners_px.push_back(*uv);
    const bool in = k.Contains(*uv, 0.0);
    all_in = all_in && in;
    any_in = any_in || in;
  }
  if (!all_in_front) {
    v.corners_px.clear();
  } else if (hull) {
    std::vector<cv::Point2f> pixels, outline;
    for (const Eigen::Vector2d& p : v.corners_px) pixels.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
    cv::convexHull(pixels, outline);
    v.corners_px.clear();
    for (const cv::Point2f& p : outline) v.corners_px.emplace_back(p.x, p.y);
  }
  if (const auto c = k.Project(q_ned_to_cam * (centre - pose.p_cam_ned))) v.centre_px = *c;
  v.fully_in_view = all_in_front && all_in;
  v.partly_in_view = all_in_front && any_in;
  return v;
}

}  // namespace

std::vector<VisibleObject> VisibleObjects(const std::vector<FlatObjectParams>& objects, const FieldIntrinsics& k,
                                          const CameraPose& pose, double t_s) {
  std::vector<VisibleObject> out;
  for (const FlatObjectParams& o : objects) out.push_back(SeeCorners(o.name, CornersAt(o, t_s), k, pose, false));
  return out;
}

std::vector<VisibleObject> VisibleBoxes(const std::vector<BoxObjectParams>& boxes, const FieldIntrinsics& k,
                                        const CameraPose& pose, double t_s) {
  std::vector<VisibleObject> out;
  for (const BoxObjectParams& b : boxes) out.push_back(SeeCorners(b.name, BoxCornersAt(b, t_s), k, pose, true));
  return out;
}

}  // namespace heli::scenes

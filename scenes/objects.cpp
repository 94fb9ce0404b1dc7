#include "scenes/objects.h"

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::scenes {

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

ObjectPose PoseAt(const FlatObjectParams& o, const world::SeaSurface& sea, double t_s) {
  ObjectPose pose = world::TrajectoryPose(o.trajectory, sea, t_s);
  pose.p_ned = pose.Point(Eigen::Vector3d(0.0, 0.0, -o.height_m));
  return pose;
}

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

namespace {

// The rectangle's corners `up` above the pose's reference point, in the pose's axes.
void AddCorners(const ObjectPose& pose, double length_m, double width_m, double up, std::vector<Eigen::Vector3d>& out) {
  const Eigen::Matrix3d r = pose.Rotation();  // once for the four (ObjectPose::Point turns one point)
  const double l = 0.5 * length_m, w = 0.5 * width_m;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(l, -w), Eigen::Vector2d(l, w), Eigen::Vector2d(-l, w), Eigen::Vector2d(-l, -w)}) {
    out.push_back(pose.p_ned + r * Eigen::Vector3d(c.x(), c.y(), -up));
  }
}

}  // namespace

std::vector<Eigen::Vector3d> BoxCornersAt(const BoxObjectParams& box, const world::SeaSurface& sea, double t_s) {
  const ObjectPose base = world::TrajectoryPose(box.trajectory, sea, t_s);
  std::vector<Eigen::Vector3d> corners;
  AddCorners(base, box.length_m, box.width_m, 0.0, corners);
  AddCorners(base, box.length_m, box.width_m, box.height_m, corners);
  return corners;
}

std::vector<Eigen::Vector3d> CornersAt(const FlatObjectParams& o, const world::SeaSurface& sea, double t_s) {
  std::vector<Eigen::Vector3d> corners;
  AddCorners(world::TrajectoryPose(o.trajectory, sea, t_s), o.length_m, o.width_m, o.height_m, corners);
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

std::vector<VisibleObject> VisibleObjects(const std::vector<FlatObjectParams>& objects, const world::SeaSurface& sea,
                                          const FieldIntrinsics& k, const CameraPose& pose, double t_s) {
  std::vector<VisibleObject> out;
  for (const FlatObjectParams& o : objects) out.push_back(SeeCorners(o.name, CornersAt(o, sea, t_s), k, pose, false));
  return out;
}

std::vector<VisibleObject> VisibleBoxes(const std::vector<BoxObjectParams>& boxes, const world::SeaSurface& sea,
                                        const FieldIntrinsics& k, const CameraPose& pose, double t_s) {
  std::vector<VisibleObject> out;
  for (const BoxObjectParams& b : boxes) out.push_back(SeeCorners(b.name, BoxCornersAt(b, sea, t_s), k, pose, true));
  return out;
}

}  // namespace heli::scenes

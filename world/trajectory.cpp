#include "world/trajectory.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::world {

std::vector<std::string> TrajectoryParams::Validate() const {
  config::Problems p;
  p.Require(kind == "fixed" || kind == "circle" || kind == "drift", "kind",
            "must be one of: fixed, circle, drift (got \"" + kind + "\")");
  p.Require(centre_ne_m.allFinite(), "centre_ne_m", "must be finite");
  p.Require(std::isfinite(radius_m) && radius_m > 0, "radius_m", "must be > 0");
  p.Require(std::isfinite(speed_mps) && speed_mps >= 0 && speed_mps < 100, "speed_mps", "must be in 0..100 m/s");
  p.Require(velocity_ne_mps.allFinite() && velocity_ne_mps.norm() < 100, "velocity_ne_mps", "must be below 100 m/s");
  p.Require((boat.empty() && !seakeeping) || kind != "circle", "boat",
            "rides the waves adrift or moored (kind: drift or fixed), not on a circle");
  p.Require(boat.empty() || seakeeping.has_value(), "boat",
            "must name a boat of world/boats.yaml (its seakeeping is filled from there when the scene is loaded)");
  if (seakeeping) p.Nest("seakeeping", seakeeping->Validate());
  return p.Take();
}

Eigen::Matrix3d ObjectPose::Rotation() const {
  return QuatFromEuler321({heading_rad, pitch_rad, roll_rad}).toRotationMatrix();
}

ObjectPose TrajectoryPose(const TrajectoryParams& tr, const SeaSurface& sea, double t_s) {
  ObjectPose pose;
  Eigen::Vector2d ne = tr.centre_ne_m;
  if (tr.kind == "circle") {
    // Bearing from the centre advances by speed / radius; the heading is along the path.
    const double sign = tr.clockwise ? 1.0 : -1.0;
    const double bearing = Rad(tr.phase_deg) + sign * tr.speed_mps / tr.radius_m * t_s;
    ne += tr.radius_m * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
    pose.heading_rad = bearing + sign * 0.5 * kPi;
  } else {
    pose.heading_rad = Rad(tr.heading_deg);
    if (tr.kind == "drift") ne += tr.velocity_ne_mps * t_s;
  }
  pose.p_ned = Eigen::Vector3d(ne.x(), ne.y(), 0.0);
  if (tr.seakeeping) {
    const Eigen::Vector2d v_ne = tr.kind == "drift" ? tr.velocity_ne_mps : Eigen::Vector2d::Zero();
    const BoatMotion m = BoatResponse(sea, *tr.seakeeping, {ne, pose.heading_rad, v_ne}, t_s);
    pose.p_ned.z() = -m.heave_m;
    pose.roll_rad = m.roll_rad;
    pose.pitch_rad = m.pitch_rad;
  }
  return pose;
}

}  // namespace heli::world

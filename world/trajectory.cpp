#include "world/trajectory.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <tuple>
#include <utility>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::world {

std::vector<std::string> TrajectoryParams::Validate() const {
  config::Problems p;
  p.Require(kind == "fixed" || kind == "circle" || kind == "drift" || kind == "under_way", "kind",
            "must be one of: fixed, circle, drift, under_way (got \"" + kind + "\")");
  p.Require(centre_ne_m.allFinite(), "centre_ne_m", "must be finite");
  p.Require(std::isfinite(radius_m) && radius_m > 0, "radius_m", "must be > 0");
  p.Require(std::isfinite(speed_mps) && speed_mps >= 0 && speed_mps < 100, "speed_mps", "must be in 0..100 m/s");
  p.Require(velocity_ne_mps.allFinite() && velocity_ne_mps.norm() < 100, "velocity_ne_mps", "must be below 100 m/s");
  p.Require(std::isfinite(turn_start_s) && turn_start_s >= 0, "turn_start_s", "must be >= 0");
  p.Require(std::isfinite(turn_deg) && std::abs(turn_deg) <= 360, "turn_deg", "must be in -360..360 deg");
  p.Require(std::isfinite(turn_rate_dps) && turn_rate_dps > 0 && turn_rate_dps <= 30, "turn_rate_dps",
            "must be in (0, 30] deg/s");
  p.Require((boat.empty() && !seakeeping) || kind != "circle", "boat",
            "rides the waves moored, adrift or under way (kind: fixed, drift or under_way), not on a circle");
  p.Require(boat.empty() || seakeeping.has_value(), "boat",
            "must name a boat of world/boats.yaml (its seakeeping is filled from there when the scene is loaded)");
  if (seakeeping) p.Nest("seakeeping", seakeeping->Validate());
  return p.Take();
}

Eigen::Matrix3d ObjectPose::Rotation() const {
  return QuatFromEuler321({heading_rad, pitch_rad, roll_rad}).toRotationMatrix();
}

namespace {

Eigen::Vector2d Along(double heading_rad) { return {std::cos(heading_rad), std::sin(heading_rad)}; }

// Under way: the position and heading at t_s, in closed form over the straight legs and the arc
// between them (on the arc the heading turns at the rate w and the position follows it:
// d(ne)/dt = v (cos psi, sin psi), so ne gains (v / w) (sin psi - sin psi0, cos psi0 - cos psi)).
std::pair<Eigen::Vector2d, double> UnderWay(const TrajectoryParams& tr, double t_s) {
  const double psi0 = Rad(tr.heading_deg), v = tr.speed_mps;
  const double w = std::copysign(Rad(tr.turn_rate_dps), tr.turn_deg);
  const double turn_s = std::abs(tr.turn_deg) / tr.turn_rate_dps;
  if (tr.turn_deg == 0 || t_s <= tr.turn_start_s) return {tr.centre_ne_m + v * t_s * Along(psi0), psi0};
  const Eigen::Vector2d start = tr.centre_ne_m + v * tr.turn_start_s * Along(psi0);
  const double on_arc_s = std::min(t_s - tr.turn_start_s, turn_s), psi = psi0 + w * on_arc_s;
  const Eigen::Vector2d arc = (v / w) * Eigen::Vector2d(std::sin(psi) - std::sin(psi0), std::cos(psi0) - std::cos(psi));
  const double after_s = std::max(t_s - tr.turn_start_s - turn_s, 0.0);
  return {start + arc + v * after_s * Along(psi), psi};
}

// Where the trajectory is at t_s and its heading (the object's length along it).
std::pair<Eigen::Vector2d, double> Course(const TrajectoryParams& tr, double t_s) {
  if (tr.kind == "under_way") return UnderWay(tr, t_s);
  if (tr.kind == "circle") {
    // Bearing from the centre advances by speed / radius; the heading is along the path.
    const double sign = tr.clockwise ? 1.0 : -1.0;
    const double bearing = Rad(tr.phase_deg) + sign * tr.speed_mps / tr.radius_m * t_s;
    return {tr.centre_ne_m + tr.radius_m * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)),
            bearing + sign * 0.5 * kPi};
  }
  if (tr.kind == "drift") return {tr.centre_ne_m + tr.velocity_ne_mps * t_s, Rad(tr.heading_deg)};
  return {tr.centre_ne_m, Rad(tr.heading_deg)};
}

// The velocity over the ground on a course at `heading_rad`: along the path for those that
// follow one, the drift's own, none for a fixed object.
Eigen::Vector2d VelocityOnCourse(const TrajectoryParams& tr, double heading_rad) {
  if (tr.kind == "drift") return tr.velocity_ne_mps;
  if (tr.kind == "under_way" || tr.kind == "circle") return tr.speed_mps * Along(heading_rad);
  return Eigen::Vector2d::Zero();
}

}  // namespace

Eigen::Vector2d TrajectoryVelocity(const TrajectoryParams& tr, double t_s) {
  return VelocityOnCourse(tr, Course(tr, t_s).second);
}

ObjectPose TrajectoryPose(const TrajectoryParams& tr, const SeaSurface& sea, double t_s) {
  ObjectPose pose;
  Eigen::Vector2d ne;
  std::tie(ne, pose.heading_rad) = Course(tr, t_s);
  pose.p_ned = Eigen::Vector3d(ne.x(), ne.y(), 0.0);
  if (tr.seakeeping) {
    // Its response at the present heading and speed (steady state: a turn slow beside its periods).
    const BoatMotion m =
        BoatResponse(sea, *tr.seakeeping, {ne, pose.heading_rad, VelocityOnCourse(tr, pose.heading_rad)}, t_s);
    pose.p_ned.z() = -m.heave_m;
    pose.roll_rad = m.roll_rad;
    pose.pitch_rad = m.pitch_rad;
  }
  return pose;
}

}  // namespace heli::world

#pragma once
// Where a moving thing of the world is over time: fixed, on a circle (the paper's car), or
// drifting with wind and current, a boat riding the sea's waves as its seakeeping says.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "world/boat_motion.h"
#include "world/sea_surface.h"

namespace heli::world {

/// A trajectory (scene files: an object's or a box's `trajectory`).
struct TrajectoryParams {
  /// fixed, circle (constant speed), drift (constant velocity) or under_way (a boat's course:
  /// straight at speed_mps along heading_deg, then a turn of turn_deg at turn_rate_dps from
  /// turn_start_s, then straight on the new heading)
  std::string kind{"fixed"};
  Eigen::Vector2d centre_ne_m{0, 0};     ///< fixed: the position; circle: the centre; drift, under_way: at t = 0 [m]
  double heading_deg{0};                 ///< fixed, drift: the object's heading (its length along it); under_way: at t = 0
  double radius_m{40};                   ///< circle
  double speed_mps{15.0 / 3.6};          ///< circle, under_way: along the path (15 km/h)
  double turn_start_s{0};                ///< under_way: when the turn begins
  double turn_deg{0};                    ///< under_way: the turn, to starboard positive (0: straight on)
  double turn_rate_dps{3};               ///< under_way: its rate (a standard-rate turn)
  double phase_deg{0};                   ///< circle: bearing from the centre at t = 0 (0: north)
  bool clockwise{true};                  ///< circle: seen from above
  Eigen::Vector2d velocity_ne_mps{0, 0}; ///< drift
  std::string boat;                      ///< fixed (moored), drift or under_way: a boat of world/boats.yaml riding the scene's waves ("" none)
  /// Its seakeeping: world/boats.yaml's for `boat` unless given here (a run's config.yaml gives it).
  std::optional<BoatSeakeepingParams> seakeeping;

  template <class V>
  void Visit(V& v) {
    v("kind", kind); v("centre_ne_m", centre_ne_m); v("heading_deg", heading_deg); v("radius_m", radius_m);
    v("speed_mps", speed_mps); v("phase_deg", phase_deg); v("clockwise", clockwise);
    v("velocity_ne_mps", velocity_ne_mps); v("turn_start_s", turn_start_s); v("turn_deg", turn_deg);
    v("turn_rate_dps", turn_rate_dps); v("boat", boat); v("seakeeping", seakeeping);
  }
  std::vector<std::string> Validate() const;
};

/// The trajectory's velocity over the ground at t_s [m/s] (fixed: zero).
Eigen::Vector2d TrajectoryVelocity(const TrajectoryParams& tr, double t_s);

/// A pose at the trajectory's reference point (a boat's: the waterplane's centre): position
/// (down negative above the mean ground or sea), heading, and the roll and pitch of riding waves.
struct ObjectPose {
  Eigen::Vector3d p_ned{Eigen::Vector3d::Zero()};
  double heading_rad{0};
  double roll_rad{0};   ///< starboard down
  double pitch_rad{0};  ///< bow up

  /// The rotation from the object's axes (x along its length, y to starboard, z down) to NED.
  Eigen::Matrix3d Rotation() const;
  /// A point given in the object's axes, in NED.
  Eigen::Vector3d Point(const Eigen::Vector3d& p_in_object) const { return p_ned + Rotation() * p_in_object; }
};

/// The trajectory's pose at t_s on `sea` (a calm one for anything but a riding boat).
ObjectPose TrajectoryPose(const TrajectoryParams& trajectory, const SeaSurface& sea, double t_s);

}  // namespace heli::world

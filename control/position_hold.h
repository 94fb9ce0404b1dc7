#pragma once
// Hover position hold from the vision estimate and the inertial sensors: position ->
// velocity -> attitude -> rate on the cyclic, height -> climb rate on the collective,
// heading -> yaw rate on the pedal. Inputs are sensor signals and the NavEstimate only. In
// moving-target mode the position held is an offset from the tracked target, its velocity
// fed forward into the ground-speed demand.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"

namespace heli::control {

/// Gains and limits (control/control.yaml). Control units: normalized stick (-1..1).
struct PositionHoldParams {
  double position_gain{0.35};       ///< ground-speed demand per metre of position error [1/s]
  double max_speed_mps{3.0};        ///< ground-speed demand limit
  double velocity_gain{0.9};        ///< acceleration demand per m/s of velocity error [1/s]
  double velocity_integral_gain{0.12};  ///< [1/s^2]
  double max_tilt_deg{12.0};        ///< attitude demand limit about the trim attitude
  double attitude_gain{4.0};        ///< rate demand per rad of attitude error [1/s]
  double pitch_rate_gain{0.45};     ///< longitudinal stick per rad/s of pitch-rate error
  double roll_rate_gain{0.4};       ///< lateral stick per rad/s of roll-rate error
  double height_gain{0.6};          ///< climb-rate demand per metre [1/s]
  double max_climb_rate_mps{2.0};
  double climb_rate_gain{0.12};     ///< collective per m/s of climb-rate error
  double height_integral_gain{0.04};///< collective per m s
  double heading_gain{1.5};         ///< yaw-rate demand per rad [1/s]
  double max_yaw_rate_deg_s{15.0};
  double yaw_rate_gain{0.6};        ///< pedal per rad/s of yaw-rate error
  double heading_integral_gain{0.1};///< pedal per rad s
  double integrator_limit{0.3};     ///< each integrator's authority [stick units]

  template <class V>
  void Visit(V& v) {
    v("position_gain", position_gain); v("max_speed_mps", max_speed_mps);
    v("velocity_gain", velocity_gain); v("velocity_integral_gain", velocity_integral_gain);
    v("max_tilt_deg", max_tilt_deg); v("attitude_gain", attitude_gain);
    v("pitch_rate_gain", pitch_rate_gain); v("roll_rate_gain", roll_rate_gain);
    v("height_gain", height_gain); v("max_climb_rate_mps", max_climb_rate_mps);
    v("climb_rate_gain", climb_rate_gain); v("height_integral_gain", height_integral_gain);
    v("heading_gain", heading_gain); v("max_yaw_rate_deg_s", max_yaw_rate_deg_s);
    v("yaw_rate_gain", yaw_rate_gain); v("heading_integral_gain", heading_integral_gain);
    v("integrator_limit", integrator_limit);
  }
  std::vector<std::string> Validate() const;
};

/// The design point the controller is built around: the model's hover trim.
struct DesignPoint {
  Command trim;             ///< servo positions in trimmed hover
  double trim_theta{0};     ///< pitch attitude in trimmed hover [rad]
  double trim_phi{0};       ///< roll attitude [rad]
};

/// What to hold.
struct Reference {
  double north_m{0};
  double east_m{0};
  double height_m{20};
  double psi{0};  ///< [rad]
  /// Moving-target mode: hold this position relative to the tracked target (north, east of
  /// it) instead of the point over the ground, its velocity fed forward; while it is not seen,
  /// hold the point over the ground where it was last followed.
  bool follow_target{false};
  Eigen::Vector2d offset_from_target_ne{Eigen::Vector2d::Zero()};  ///< [m]
};

/// The latest sensor signals and estimate seen by the controller.
struct ControlInputs {
  TimeUs t_us{0};
  NavEstimate nav;
  ImuSample imu;
  AhrsSample ahrs;
};

/// Integrator states.
struct PositionHoldState {
  double velocity_integral_fwd{0};    ///< [m/s s] in the heading frame
  double velocity_integral_right{0};
  double height_integral{0};          ///< [m s]
  double heading_integral{0};         ///< [rad s]
  TimeUs last_t_us{-1};
  std::optional<Eigen::Vector2d> followed_ne;  ///< following: the estimated position when last seen
};

/// One controller cycle: the command to apply from the next tick on.
Command StepPositionHold(const PositionHoldParams& params, const DesignPoint& design,
                         const Reference& reference, const ControlInputs& inputs,
                         PositionHoldState& state);

}  // namespace heli::control

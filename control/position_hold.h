#pragma once
// Hover position hold from the vision estimate and the inertial sensors. The outer loops
// (position -> ground speed -> acceleration -> attitude command, in the heading frame) feed the
// model-following inner loops (control/model_following.h), which also hold the commanded
// heading and height. Inputs are sensor signals and the NavEstimate only. In moving-target
// mode the position held is an offset from the tracked target, its velocity fed forward into
// the ground-speed demand, or, where the ground velocity is not known (over water), the speed
// held is the relative one. Without a horizontal estimate it holds attitude and height.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "control/model_following.h"
#include "control/servo_monitor.h"
#include "core/signals.h"

namespace heli::control {

/// The gravity the controller assumes (tilt from acceleration, the accelerometers' ground
/// acceleration) [m/s^2].
constexpr double kStandardGravity = 9.80665;

/// A point of the gain schedule: the gains it names at this height over the ground; the
/// others are the unscheduled ones (PositionHoldParams's own) there.
struct GainPoint {
  double height_m{0};
  std::optional<double> position_gain{}, velocity_gain{}, velocity_integral_gain{}, velocity_smoothing_s{};
  std::optional<double> height_rate_gain{}, height_gain{}, height_integral_gain{};  ///< inner.height's

  template <class V>
  void Visit(V& v) {
    v("height_m", height_m);
    v("position_gain", position_gain); v("velocity_gain", velocity_gain);
    v("velocity_integral_gain", velocity_integral_gain); v("velocity_smoothing_s", velocity_smoothing_s);
    v("height_rate_gain", height_rate_gain); v("height_gain", height_gain);
    v("height_integral_gain", height_integral_gain);
  }
  std::vector<std::string> Validate() const;
};

/// Gains and limits (control/control.yaml). Control units: normalized stick (-1..1).
struct PositionHoldParams {
  double position_model_gain{0.8};      ///< the hold point's command model: speed per metre [1/s]
  double position_model_time_constant_s{0.6};  ///< and its speed response
  double position_gain{0.6};            ///< ground-speed demand per metre of position error [1/s]
  double max_speed_mps{3.0};            ///< the model's speed limit, and the correction's
  double velocity_gain{1.5};            ///< acceleration demand per m/s of velocity error [1/s]
  double velocity_integral_gain{0.6};   ///< [1/s^2]
  double max_tilt_deg{12.0};            ///< attitude command limit about the trim attitude
  double max_integral_tilt_deg{8.0};    ///< the velocity integrals' share of it
  /// Position hold needs a velocity known better than this (1-sigma, per axis): a coast that
  /// only extrapolates (no features, no inertial aiding) soon is not, and chasing it would
  /// accelerate the helicopter away from where it thinks it is. (The seed observer tracks at
  /// 0.19 m/s and passes 0.3 m/s two cycles into a coast; the extended one coasts below it.)
  double max_velocity_sigma_mps{0.3};
  /// The hold's alert limit [m]: it flies on an estimate whose protection level (NavEstimate::
  /// hpl_m) is within it. ADS-33E's adequate hover box: the integrity monitor's own alert limit
  /// (the desired box) says whether desired is assured; beyond this not even adequate is, and
  /// attitude hold is no worse.
  double hold_alert_limit_m{1.83};
  /// The estimate's velocity complemented by the accelerometers above 1/this [s] (0: not). A
  /// bias b in the sensed acceleration (accelerometer, attitude) holds the position off by
  /// b tau / position_gain: 1 mg gives 0.8 cm.
  double velocity_smoothing_s{0.5};
  ModelFollowingParams inner;           ///< attitude, heading and height loops
  ServoMonitorParams servo_monitor;     ///< the servos' positions against the commands (onboard/controller.h)
  /// Gains that follow the height over the ground, points in increasing height: a gain is
  /// linear between two points (at a point that does not name it, the unscheduled one), and
  /// below the first and above the last held. Empty: the same gains everywhere.
  std::vector<GainPoint> schedule;
  // Takeoff and landing.
  double collective_rate_per_s{0.8};    ///< the collective's ramp from flat pitch and back [1/s]
  double liftoff_height_m{0.5};         ///< airborne once this far above where it stood
  double landing_rate_mps{0.5};         ///< the descent's climb rate (negative) magnitude
  double touchdown_height_m{3.0};       ///< below this height: the final descent, and touchdown looked for
  double final_descent_rate_mps{0.25};  ///< the final descent's rate
  double touchdown_rate_mps{0.1};       ///< moving up or down slower than this, once a descent was under way, ...
  double touchdown_confirm_s{0.3};      ///< ... for this long: on the skids
  double touchdown_stand_margin_m{0.3}; ///< ... and, where it took off from the ground, this near the height it stood at

  template <class V>
  void Visit(V& v) {
    v("position_model_gain", position_model_gain);
    v("position_model_time_constant_s", position_model_time_constant_s);
    v("position_gain", position_gain); v("max_speed_mps", max_speed_mps);
    v("velocity_gain", velocity_gain); v("velocity_integral_gain", velocity_integral_gain);
    v("max_tilt_deg", max_tilt_deg); v("max_integral_tilt_deg", max_integral_tilt_deg);
    v("max_velocity_sigma_mps", max_velocity_sigma_mps); v("hold_alert_limit_m", hold_alert_limit_m);
    v("velocity_smoothing_s", velocity_smoothing_s);
    v("inner", inner);
    v("collective_rate_per_s", collective_rate_per_s); v("liftoff_height_m", liftoff_height_m);
    v("landing_rate_mps", landing_rate_mps); v("touchdown_height_m", touchdown_height_m);
    v("final_descent_rate_mps", final_descent_rate_mps);
    v("touchdown_rate_mps", touchdown_rate_mps); v("touchdown_confirm_s", touchdown_confirm_s);
    v("touchdown_stand_margin_m", touchdown_stand_margin_m);
    v("servo_monitor", servo_monitor);
    v("schedule", schedule);
  }
  std::vector<std::string> Validate() const;
  /// The gains flown at this height over the ground: the schedule's there (no schedule left in
  /// the result).
  PositionHoldParams At(double height_m) const;
};

/// The design point the controller is built around: the model's trim and its linearized
/// control response there.
struct DesignPoint {
  Command trim;             ///< servo positions in trimmed hover
  double trim_theta{0};     ///< pitch attitude in trimmed hover [rad]
  double trim_phi{0};       ///< roll attitude [rad]
  ControlResponse response;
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
  /// false: stay on (or land back on) the ground; true: take off to, or hold, the height.
  bool fly{true};
  Eigen::Vector2d offset_from_target_ne{Eigen::Vector2d::Zero()};  ///< [m]
};

/// The latest sensor signals and estimate seen by the controller.
struct ControlInputs {
  TimeUs t_us{0};
  NavEstimate nav;
  ImuSample imu;
  AhrsSample ahrs;
};

/// What the controller does: holds position, or (no usable horizontal estimate) attitude and height.
enum class ControlMode { kPositionHold, kAttitudeHold };

/// Where the helicopter is in its flight: on the skids, lifting off, flying, landing.
enum class FlightPhase { kOnGround, kTakeoff, kFlying, kLanding };

/// The controller's states.
struct PositionHoldState {
  double velocity_integral_fwd{0};    ///< [m/s s] in the heading frame
  double velocity_integral_right{0};
  ModelFollowingState inner;
  Eigen::Vector2d model_p_ne{Eigen::Vector2d::Zero()};  ///< the hold point's command model [m]
  Eigen::Vector2d model_v_ne{Eigen::Vector2d::Zero()};  ///< [m/s]
  bool position_model_running{false};  ///< false: it starts where the helicopter is
  Eigen::Vector2d v_smoothed_ne{Eigen::Vector2d::Zero()};  ///< the estimate's velocity and the IMU's [m/s]
  bool smoothing_running{false};
  bool smoothing_relative{false};  ///< v_smoothed_ne is relative to the followed target, not over the ground
  ControlMode mode{ControlMode::kAttitudeHold};
  std::optional<FlightPhase> phase;  ///< set at the first cycle: flying, or on the ground if not asked to fly
  double max_collective{1.0};        ///< the collective's ramped upper limit
  std::optional<double> ground_height_m;  ///< the height it stood at before takeoff (none: started flying)
  double touchdown_s{0};             ///< how long the descent has looked stopped
  bool descent_seen{false};          ///< landing: the descent got under way
  double last_collective{0};         ///< the last command's

  TimeUs last_t_us{-1};
  std::optional<Eigen::Vector2d> followed_ne;  ///< following: the estimated position when last seen
  std::uint32_t servo_faults{0};  ///< SensorFault bits the servo monitor found (kServoTracking)
  /// The integral gains of the last cycle (none before the first): a scheduled gain that
  /// changes rescales its integral, so that what the integral adds does not jump.
  std::optional<double> height_integral_gain, velocity_integral_gain;
};

/// The continuous states as one vector (for the tuning tools' linearization): the velocity
/// integrals, per inner axis the model, its rate and the error integral, the hold point's
/// model (north, east, their rates), then the smoothed velocity (north, east).
constexpr int kStateSize = 2 + 3 * kAxes + 4 + 2;
Eigen::VectorXd StateVector(const PositionHoldState& state);
void SetStateVector(const Eigen::VectorXd& x, PositionHoldState& state);

/// The height over the ground the gain schedule is read at: the estimate's (radio height
/// fused), carried forward to now; the commanded one until the height is known.
double ScheduleHeight(const Reference& reference, const ControlInputs& inputs);

/// One controller cycle: the command to apply from the next tick on. `params` with a schedule
/// are flown as scheduled at ScheduleHeight; without one, as they are.
Command StepPositionHold(const PositionHoldParams& params, const DesignPoint& design,
                         const Reference& reference, const ControlInputs& inputs,
                         PositionHoldState& state);

}  // namespace heli::control

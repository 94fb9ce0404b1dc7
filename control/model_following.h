#pragma once
// The inner loops of the hover hold, after the paper's model-following controller: a command
// model per axis gives the desired response (roll and pitch attitude, heading, height); the
// feedforward turns the models' accelerations into sticks through the inverse of the plant's
// linearized control response; feedback on the model-following errors (rate, angle or height,
// and their integral) corrects what the inverse gets wrong and what the air does to the
// helicopter. The inverse is a constant matrix, so the feedback also acts through it: every
// gain is an acceleration per unit of error, and the axes are decoupled (collective-to-yaw
// torque, roll-pitch cross-coupling) as far as the linear model knows them.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/signals.h"

namespace heli::control {

/// The axes the inner loops control, in the order of the vectors below.
enum Axis { kRoll, kPitch, kYaw, kHeave, kAxes };

/// The plant's linearized response about the design trim (computed at start from the
/// linearization): rows the body angular accelerations p', q', r' [rad/s^2] and the climb
/// acceleration h'' [m/s^2]; columns per unit of the sticks [collective, lon, lat, pedal], and
/// per unit of [p, q, r, h'] (the damping and the rates' cross-coupling).
struct ControlResponse {
  Eigen::Matrix4d per_stick{Eigen::Matrix4d::Identity()};
  Eigen::Matrix4d per_rate{Eigen::Matrix4d::Zero()};
};

/// One axis: its command model x'' = (min(max_rate, model_gain (x_c - x)) - x') / tau and the
/// feedback that makes the helicopter follow it.
struct FollowingLoop {
  double model_gain{2.5};              ///< the model's rate command per unit of its error [1/s]
  double model_time_constant_s{0.16};  ///< the model's rate response
  double rate_gain{0};                 ///< acceleration demand per unit of rate error [1/s]
  double gain{0};                      ///< per unit of angle or height error [1/s^2]
  double integral_gain{0};             ///< per unit of the error's integral [1/s^3]

  template <class V>
  void Visit(V& v) {
    v("model_gain", model_gain); v("model_time_constant_s", model_time_constant_s);
    v("rate_gain", rate_gain); v("gain", gain); v("integral_gain", integral_gain);
  }
  std::vector<std::string> Validate() const;
};

/// The inner loops' gains and limits (control/control.yaml).
struct ModelFollowingParams {
  // Roll and pitch apart: the roll axis has four times the pitch axis's natural rate damping
  // (the hingeless rotor against the smaller inertia) and takes a stiffer attitude loop.
  FollowingLoop roll{4.0, 0.08, 6.0, 60.0, 30.0};
  FollowingLoop pitch{3.0, 0.12, 5.0, 20.0, 10.0};
  FollowingLoop heading{1.5, 0.3, 4.0, 10.0, 4.0};
  FollowingLoop height{0.6, 0.5, 3.0, 3.0, 1.0};
  double max_tilt_rate_deg_s{30};     ///< the attitude models' rate limit
  double max_yaw_rate_deg_s{15};      ///< the heading model's: the turn rate
  double max_climb_rate_mps{2.0};     ///< the height model's
  double integrator_limit{0.3};       ///< each integral's authority [stick units, on its own stick]

  template <class V>
  void Visit(V& v) {
    v("roll", roll); v("pitch", pitch); v("heading", heading); v("height", height);
    v("max_tilt_rate_deg_s", max_tilt_rate_deg_s); v("max_yaw_rate_deg_s", max_yaw_rate_deg_s);
    v("max_climb_rate_mps", max_climb_rate_mps); v("integrator_limit", integrator_limit);
  }
  std::vector<std::string> Validate() const;
};

/// What the inner loops are asked to hold: attitude [rad], heading [rad], height [m].
struct InnerCommand {
  double phi{0}, theta{0}, psi{0}, height{0};
  std::optional<double> climb_rate_mps{};  ///< instead of the height: a climb rate (landing)
  double max_collective{1.0};  ///< the collective's upper limit (ramped at takeoff and touchdown)
  /// Standing or lifting off: the skids hold attitude and heading, so nothing is integrated
  /// and a limited collective is not made up for on the other sticks.
  bool on_skids{false};
};

/// What they measure: AHRS attitude and heading, IMU body rates, height and climb rate.
struct InnerMeasurement {
  double phi{0}, theta{0}, psi{0};
  Eigen::Vector3d omega_body{Eigen::Vector3d::Zero()};
  double height{0}, height_rate{0};
  bool height_known{true};  ///< false: no height or climb feedback (nothing measures them)
};

/// The models' states (each axis its value and rate: phi theta psi [rad], height [m]) and the
/// integrals of the model-following errors, in body axes for the angles.
struct ModelFollowingState {
  std::array<double, kAxes> model{}, model_rate{}, integral{};
  bool started{false};  ///< the models start where the helicopter is
};

/// One cycle of dt seconds: the sticks (about the trim sticks) and the models advanced.
Command StepModelFollowing(const ModelFollowingParams& params, const ControlResponse& response,
                           const Command& trim, const InnerCommand& command, const InnerMeasurement& measured,
                           double dt_s, ModelFollowingState& state);

}  // namespace heli::control

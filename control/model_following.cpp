#include "control/model_following.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::control {
namespace {

// The stick each axis is mainly flown with: [collective, lon, lat, pedal] indices.
constexpr int kStickOf[kAxes] = {2, 1, 3, 0};

// Body rates from Euler-angle rates: omega_body = T(phi, theta) [phi' theta' psi'].
Eigen::Matrix3d EulerRatesToBody(double phi, double theta) {
  Eigen::Matrix3d t;
  t << 1, 0, -std::sin(theta),
       0, std::cos(phi), std::sin(phi) * std::cos(theta),
       0, -std::sin(phi), std::cos(phi) * std::cos(theta);
  return t;
}

double AngleDifference(int axis, double a, double b) { return axis == kYaw ? WrapPi(a - b) : a - b; }

// The sticks within their travel. A stick beyond its limit is held there and the others are
// solved again for the demands of the remaining axes (the held stick's own axis gives way):
// a collective at its stop must not take the heading with it through the decoupling, which
// had its pedal sized for the torque of the collective asked for, not the one given.
Eigen::Vector4d LimitSticks(const ControlResponse& response, const Eigen::Vector4d& trim, const Eigen::Vector4d& demand,
                            const Eigen::Vector4d& unlimited, const Eigen::Vector4d& upper) {
  Eigen::Vector4d sticks = unlimited;
  bool held[4] = {false, false, false, false};
  for (int pass = 0; pass < 4; ++pass) {
    int worst = -1;
    double excess = 0;
    for (int j = 0; j < 4; ++j) {
      const double e = std::max(sticks[j] - upper[j], -1.0 - sticks[j]);
      if (!held[j] && e > excess) worst = j, excess = e;
    }
    if (worst < 0) break;
    held[worst] = true;
    sticks[worst] = std::clamp(sticks[worst], -1.0, upper[worst]);
    // The free sticks for the axes whose own stick is free (as many of one as of the other).
    std::vector<int> free, axes;
    for (int i = 0; i < kAxes; ++i) {
      if (!held[kStickOf[i]]) axes.push_back(i), free.push_back(kStickOf[i]);
    }
    if (free.empty()) break;
    const int n = static_cast<int>(free.size());
    Eigen::MatrixXd m(n, n);
    Eigen::VectorXd rhs(n);
    for (int a = 0; a < n; ++a) {
      rhs[a] = demand[axes[a]];
      for (int j = 0; j < 4; ++j) {
        if (held[j]) rhs[a] -= response.per_stick(axes[a], j) * (sticks[j] - trim[j]);
      }
      for (int b = 0; b < n; ++b) m(a, b) = response.per_stick(axes[a], free[b]);
    }
    const Eigen::VectorXd x = m.partialPivLu().solve(rhs);
    for (int b = 0; b < n; ++b) sticks[free[b]] = trim[free[b]] + x[b];
  }
  return sticks.cwiseMax(-1.0).cwiseMin(upper);
}

}  // namespace

std::vector<std::string> FollowingLoop::Validate() const {
  config::Problems p;
  p.Require(model_gain > 0, "model_gain", "must be > 0");
  p.Require(model_time_constant_s > 0, "model_time_constant_s", "must be > 0");
  p.Require(rate_gain >= 0, "rate_gain", "must be >= 0");
  p.Require(gain >= 0, "gain", "must be >= 0");
  p.Require(integral_gain >= 0, "integral_gain", "must be >= 0");
  return p.Take();
}

std::vector<std::string> ModelFollowingParams::Validate() const {
  config::Problems p;
  p.Nest("roll", roll.Validate());
  p.Nest("pitch", pitch.Validate());
  p.Nest("heading", heading.Validate());
  p.Nest("height", height.Validate());
  p.Require(max_tilt_rate_deg_s > 0, "max_tilt_rate_deg_s", "must be > 0");
  p.Require(max_yaw_rate_deg_s > 0, "max_yaw_rate_deg_s", "must be > 0");
  p.Require(max_climb_rate_mps > 0, "max_climb_rate_mps", "must be > 0");
  p.Require(integrator_limit > 0, "integrator_limit", "must be > 0");
  return p.Take();
}

Command StepModelFollowing(const ModelFollowingParams& k, const ControlResponse& response, const Command& trim,
                           const InnerCommand& command, const InnerMeasurement& measured, double dt_s,
                           ModelFollowingState& s) {
  const FollowingLoop* loop[kAxes] = {&k.roll, &k.pitch, &k.heading, &k.height};
  const double max_rate[kAxes] = {Rad(k.max_tilt_rate_deg_s), Rad(k.max_tilt_rate_deg_s),
                                  Rad(k.max_yaw_rate_deg_s), k.max_climb_rate_mps};
  const double target[kAxes] = {command.phi, command.theta, command.psi, command.height};
  const double value[kAxes] = {measured.phi, measured.theta, measured.psi,
                               measured.height_known ? measured.height : command.height};
  if (!s.started) {
    // The models start where the helicopter is, moving as it moves (Euler rates from the body
    // rates), so that taking over from the ground or a coast is not a step.
    const Eigen::Vector3d euler_rates = EulerRatesToBody(measured.phi, measured.theta).inverse() * measured.omega_body;
    for (int i = 0; i < kAxes; ++i) {
      s.model[i] = value[i], s.integral[i] = 0;
      s.model_rate[i] = i == kHeave ? (measured.height_known ? measured.height_rate : 0.0) : euler_rates[i];
    }
    s.started = true;
  }
  // The models' accelerations toward their commands.
  Eigen::Vector4d model_accel;
  for (int i = 0; i < kAxes; ++i) {
    const double rate_demand =
        i == kHeave && command.climb_rate_mps
            ? std::clamp(*command.climb_rate_mps, -max_rate[i], max_rate[i])
            : std::clamp(loop[i]->model_gain * AngleDifference(i, target[i], s.model[i]), -max_rate[i], max_rate[i]);
    model_accel[i] = (rate_demand - s.model_rate[i]) / loop[i]->model_time_constant_s;
  }
  // Feedforward: the accelerations the models ask of the plant, less what its own damping and
  // cross-coupling give at the models' rates (Euler rates turned into body rates).
  const Eigen::Matrix3d t_model = EulerRatesToBody(s.model[kRoll], s.model[kPitch]);
  Eigen::Vector4d x_model, xdot_model;
  x_model << t_model * Eigen::Vector3d(s.model_rate[kRoll], s.model_rate[kPitch], s.model_rate[kYaw]),
      s.model_rate[kHeave];
  xdot_model << t_model * model_accel.head<3>(), model_accel[kHeave];
  const Eigen::Vector4d feedforward = xdot_model - response.per_rate * x_model;

  // Feedback on the model-following errors (angles turned into body axes).
  const Eigen::Matrix3d t_measured = EulerRatesToBody(measured.phi, measured.theta);
  Eigen::Vector4d e_value, e_rate;
  e_value << t_measured * Eigen::Vector3d(AngleDifference(kRoll, s.model[kRoll], measured.phi),
                                          AngleDifference(kPitch, s.model[kPitch], measured.theta),
                                          AngleDifference(kYaw, s.model[kYaw], measured.psi)),
      measured.height_known ? s.model[kHeave] - measured.height : 0.0;
  e_rate << x_model.head<3>() - measured.omega_body,
      measured.height_known ? s.model_rate[kHeave] - measured.height_rate : 0.0;
  Eigen::Vector4d feedback;
  for (int i = 0; i < kAxes; ++i) {
    feedback[i] = loop[i]->rate_gain * e_rate[i] + loop[i]->gain * e_value[i] + loop[i]->integral_gain * s.integral[i];
  }

  // Through the inverse of the control response; sticks limited to their travel.
  const Eigen::Matrix4d stick_per_accel = response.per_stick.inverse();
  const Eigen::Vector4d demand = feedforward + feedback;
  const Eigen::Vector4d unlimited = trim.Sticks() + stick_per_accel * demand;
  const Eigen::Vector4d upper(std::clamp(command.max_collective, -1.0, 1.0), 1.0, 1.0, 1.0);
  const Eigen::Vector4d sticks = command.on_skids ? Eigen::Vector4d(unlimited.cwiseMax(-1.0).cwiseMin(upper))
                                                  : LimitSticks(response, trim.Sticks(), demand, unlimited, upper);

  // Graceful saturation: what a limited stick cannot give, the models do not ask for (they
  // slow down with the helicopter instead of running away from it), and an integral that
  // would push a limited stick further holds still.
  const Eigen::Vector4d lost = demand - response.per_stick * (sticks - trim.Sticks());
  Eigen::Vector4d lost_euler;
  lost_euler << t_model.inverse() * lost.head<3>(), lost[kHeave];
  for (int i = 0; i < kAxes; ++i) {
    // (Only sticks the integral really moves count: a decoupling term a thousandth of its own
    // stick's would otherwise freeze it whenever that other stick is limited.)
    const Eigen::Vector4d push = stick_per_accel.col(i) * loop[i]->integral_gain * e_value[i];
    const double significant = 0.1 * push.cwiseAbs().maxCoeff();
    bool pushes_limit = false;
    for (int j = 0; j < 4; ++j) {
      if (std::abs(push[j]) < significant) continue;
      pushes_limit |= (unlimited[j] > upper[j] && push[j] > 0) || (unlimited[j] < -1.0 && push[j] < 0);
    }
    const double authority = std::abs(stick_per_accel(kStickOf[i], i)) * loop[i]->integral_gain;
    const double limit = authority > 0 ? k.integrator_limit / authority : 0.0;
    if (!pushes_limit && !command.on_skids) s.integral[i] = std::clamp(s.integral[i] + e_value[i] * dt_s, -limit, limit);
    s.model[i] += s.model_rate[i] * dt_s;
    s.model_rate[i] += (model_accel[i] - lost_euler[i]) * dt_s;
  }
  s.model[kYaw] = WrapPi(s.model[kYaw]);

  Command c;
  c.collective = sticks[0];
  c.lon_cyclic = sticks[1];
  c.lat_cyclic = sticks[2];
  c.pedal = sticks[3];
  return c;
}

}  // namespace heli::control

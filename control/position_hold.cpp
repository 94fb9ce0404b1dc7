#include "control/position_hold.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::control {
namespace {

double Clamp(double x, double limit) { return std::clamp(x, -limit, limit); }

// Horizontal position and velocity of the estimate carried forward from its image time to
// now with its own velocity: the estimate is one latency old when it arrives.
Eigen::Vector2d CurrentPosition(const NavEstimate& nav, TimeUs t_us) {
  return nav.p_ne + nav.v_ne * SecondsFromUs(t_us - nav.t_us);
}

// The ground-speed demand: towards the hold point over the ground, or (following a target)
// towards the offset from it plus the target's own velocity. The correction is limited, not
// the feedforward: the helicopter keeps up with the target whatever its error.
Eigen::Vector2d SpeedDemand(const PositionHoldParams& k, const Reference& ref, const NavEstimate& nav, TimeUs t_us,
                            PositionHoldState& s) {
  const Eigen::Vector2d p_ne = CurrentPosition(nav, t_us);
  // A field without the target leaves its estimate coasting: still followed, until it is lost.
  const bool following = ref.follow_target && nav.target.status != TargetStatus::kNone;
  if (!ref.follow_target) s.followed_ne.reset();
  Eigen::Vector2d error_ne, feedforward_ne = Eigen::Vector2d::Zero();
  if (following) {
    const Eigen::Vector2d from_target =
        nav.target.p_ne_from_target + nav.target.v_ne_from_target * SecondsFromUs(t_us - nav.t_us);
    error_ne = ref.offset_from_target_ne - from_target;
    feedforward_ne = nav.target.v_target_ne;
    s.followed_ne = p_ne;
  } else if (ref.follow_target && s.followed_ne) {
    error_ne = *s.followed_ne - p_ne;  // target not seen: hold where it was last followed
  } else {
    error_ne = Eigen::Vector2d(ref.north_m, ref.east_m) - p_ne;
  }
  Eigen::Vector2d correction = k.position_gain * error_ne;
  if (correction.norm() > k.max_speed_mps) correction *= k.max_speed_mps / correction.norm();
  return feedforward_ne + correction;
}

}  // namespace

std::vector<std::string> PositionHoldParams::Validate() const {
  config::Problems p;
  const std::pair<const char*, double> positive[] = {
      {"position_gain", position_gain}, {"max_speed_mps", max_speed_mps},
      {"velocity_gain", velocity_gain}, {"max_tilt_deg", max_tilt_deg},
      {"attitude_gain", attitude_gain}, {"pitch_rate_gain", pitch_rate_gain},
      {"roll_rate_gain", roll_rate_gain}, {"height_gain", height_gain},
      {"max_climb_rate_mps", max_climb_rate_mps}, {"climb_rate_gain", climb_rate_gain},
      {"heading_gain", heading_gain}, {"max_yaw_rate_deg_s", max_yaw_rate_deg_s},
      {"yaw_rate_gain", yaw_rate_gain}, {"integrator_limit", integrator_limit}};
  for (const auto& [key, value] : positive) p.Require(value > 0, key, "must be > 0");
  p.Require(velocity_integral_gain >= 0, "velocity_integral_gain", "must be >= 0");
  p.Require(height_integral_gain >= 0, "height_integral_gain", "must be >= 0");
  p.Require(heading_integral_gain >= 0, "heading_integral_gain", "must be >= 0");
  p.Require(max_tilt_deg < 30, "max_tilt_deg", "must be < 30 deg");
  return p.Take();
}

Command StepPositionHold(const PositionHoldParams& k, const DesignPoint& design,
                         const Reference& ref, const ControlInputs& in, PositionHoldState& s) {
  const double dt = s.last_t_us < 0 ? 0.0 : SecondsFromUs(in.t_us - s.last_t_us);
  s.last_t_us = in.t_us;
  const bool have_nav = in.nav.status != NavStatus::kLost;
  const double psi = in.ahrs.psi;
  const double c = std::cos(psi), sn = std::sin(psi);

  // Horizontal: position -> ground speed -> acceleration -> attitude, in the heading frame.
  double accel_fwd = 0, accel_right = 0;
  if (have_nav) {
    const Eigen::Vector2d ev_ne = SpeedDemand(k, ref, in.nav, in.t_us, s) - in.nav.v_ne;
    const double ev_fwd = c * ev_ne.x() + sn * ev_ne.y();
    const double ev_right = -sn * ev_ne.x() + c * ev_ne.y();
    const double i_limit = k.integrator_limit / std::max(k.velocity_integral_gain, 1e-9);
    s.velocity_integral_fwd = Clamp(s.velocity_integral_fwd + ev_fwd * dt, i_limit);
    s.velocity_integral_right = Clamp(s.velocity_integral_right + ev_right * dt, i_limit);
    accel_fwd = k.velocity_gain * ev_fwd + k.velocity_integral_gain * s.velocity_integral_fwd;
    accel_right = k.velocity_gain * ev_right + k.velocity_integral_gain * s.velocity_integral_right;
  }
  // Without an estimate this is attitude hold at the trim attitude (plus the integrators'
  // last correction), which keeps the drift slow.
  constexpr double kG = 9.80665;
  const double max_tilt = Rad(k.max_tilt_deg);
  const double theta_demand = design.trim_theta + Clamp(-accel_fwd / kG, max_tilt);
  const double phi_demand = design.trim_phi + Clamp(accel_right / kG, max_tilt);
  const double q_demand = k.attitude_gain * (theta_demand - in.ahrs.theta);
  const double p_demand = k.attitude_gain * (phi_demand - in.ahrs.phi);
  const Eigen::Vector3d& w = in.imu.omega_body;

  Command cmd;
  cmd.t_us = in.t_us;
  // Forward stick pitches nose down: a pitch-rate deficit needs aft (negative) stick.
  cmd.lon_cyclic = design.trim.lon_cyclic - k.pitch_rate_gain * (q_demand - w.y());
  cmd.lat_cyclic = design.trim.lat_cyclic + k.roll_rate_gain * (p_demand - w.x());

  // Height: the estimate's height (radio height fused) -> climb rate -> collective.
  const double height = have_nav ? in.nav.height + in.nav.height_rate * SecondsFromUs(in.t_us - in.nav.t_us)
                                 : ref.height_m;
  const double climb_demand = Clamp(k.height_gain * (ref.height_m - height), k.max_climb_rate_mps);
  const double climb = have_nav ? in.nav.height_rate : 0.0;
  if (have_nav) {
    s.height_integral = Clamp(s.height_integral + (ref.height_m - height) * dt,
                              k.integrator_limit / std::max(k.height_integral_gain, 1e-9));
  }
  cmd.collective = design.trim.collective + k.climb_rate_gain * (climb_demand - climb) +
                   k.height_integral_gain * s.height_integral;

  // Heading: AHRS heading -> yaw rate -> pedal (right pedal yaws nose right).
  const double e_psi = WrapPi(ref.psi - psi);
  const double r_unlimited = k.heading_gain * e_psi;
  const double r_demand = Clamp(r_unlimited, Rad(k.max_yaw_rate_deg_s));
  // Anti-windup: while the turn runs at its rate limit the heading error is the turn's, not a
  // trim error; integrating it would wind the pedal up and overshoot the new heading.
  if (r_demand == r_unlimited) {
    s.heading_integral = Clamp(s.heading_integral + e_psi * dt,
                               k.integrator_limit / std::max(k.heading_integral_gain, 1e-9));
  }
  cmd.pedal = design.trim.pedal + k.yaw_rate_gain * (r_demand - w.z()) +
              k.heading_integral_gain * s.heading_integral;

  cmd.collective = std::clamp(cmd.collective, -1.0, 1.0);
  cmd.lon_cyclic = std::clamp(cmd.lon_cyclic, -1.0, 1.0);
  cmd.lat_cyclic = std::clamp(cmd.lat_cyclic, -1.0, 1.0);
  cmd.pedal = std::clamp(cmd.pedal, -1.0, 1.0);
  return cmd;
}

}  // namespace heli::control

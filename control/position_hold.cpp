#include "control/position_hold.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::control {
namespace {

constexpr double kG = kStandardGravity;

double Clamp(double x, double limit) { return std::clamp(x, -limit, limit); }

// Horizontal position and velocity of the estimate carried forward from its image time to
// now with its own velocity: the estimate is one latency old when it arrives.
Eigen::Vector2d CurrentPosition(const NavEstimate& nav, TimeUs t_us) {
  return nav.p_ne + nav.v_ne * SecondsFromUs(t_us - nav.t_us);
}

Eigen::Vector2d LimitNorm(const Eigen::Vector2d& x, double limit) {
  return x.norm() > limit ? Eigen::Vector2d(x * (limit / x.norm())) : x;
}

// What the horizontal loops ask for: a speed and an acceleration fed forward. The speed is
// over the ground, or, following a target where the ground velocity is not known (a boat at
// sea), relative to the target.
struct HorizontalDemand {
  Eigen::Vector2d v_ne{Eigen::Vector2d::Zero()};
  Eigen::Vector2d a_ne{Eigen::Vector2d::Zero()};
  bool relative{false};
};

// The estimate's velocity over the ground is known: not lost, the scene not found moving (over
// water it is the water's), and a coast still young enough. A coast that only extrapolates soon
// is not, and chasing it would accelerate the helicopter away from where it thinks it is.
bool GroundVelocityKnown(const PositionHoldParams& k, const NavEstimate& nav) {
  constexpr int kNorthRate = 4, kEastRate = 5;
  if (nav.status == NavStatus::kLost || (nav.integrity_reasons & kIntegritySceneMoves)) return false;
  const double variance = std::max(nav.covariance(kNorthRate, kNorthRate), nav.covariance(kEastRate, kEastRate));
  return nav.status != NavStatus::kCoasting || variance <= k.max_velocity_sigma_mps * k.max_velocity_sigma_mps;
}

// Holding a point over the ground, the point is flown to through a command model,
// x'' = (limit(K (x_c - x)) - x') / tau, whose velocity and acceleration are fed forward and
// whose position the feedback holds the helicopter to: a new hold point is a smooth transition
// at the model's pace, not a step into the velocity loop (which winds its integral up and
// overshoots). Following a target (its velocity fed forward, the correction towards the offset
// limited, not the feedforward: the helicopter keeps up whatever its error), the model waits
// where the helicopter is, so that holding resumes from there.
// Following a target: asked to, and its relative estimate (tracking, or coasting through a
// field without it, until it is lost) not called unusable by its integrity check.
bool Following(const Reference& ref, const NavEstimate& nav) {
  return ref.follow_target && nav.target.status != TargetStatus::kNone && nav.target.integrity != Integrity::kUnusable;
}

HorizontalDemand Demand(const PositionHoldParams& k, const Reference& ref, const NavEstimate& nav, TimeUs t_us,
                        double dt, PositionHoldState& s) {
  const Eigen::Vector2d p_ne = CurrentPosition(nav, t_us);
  const bool following = Following(ref, nav);
  if (!ref.follow_target) s.followed_ne.reset();
  if (following) {
    const Eigen::Vector2d from_target =
        nav.target.p_ne_from_target + nav.target.v_ne_from_target * SecondsFromUs(t_us - nav.t_us);
    s.followed_ne = p_ne;
    s.position_model_running = false;
    const Eigen::Vector2d correction =
        LimitNorm(k.position_gain * (ref.offset_from_target_ne - from_target), k.max_speed_mps);
    // Without a ground velocity the speed held is the relative one, the target's velocity taken
    // as steady over the smoothing's time constant (the target's over the ground would be the
    // helicopter's, unknown, less their relative rate).
    if (!GroundVelocityKnown(k, nav)) return {correction, Eigen::Vector2d::Zero(), true};
    return {nav.target.v_target_ne + correction, Eigen::Vector2d::Zero()};
  }
  // Target not seen: hold where it was last followed.
  const Eigen::Vector2d hold_ne =
      ref.follow_target && s.followed_ne ? *s.followed_ne : Eigen::Vector2d(ref.north_m, ref.east_m);
  if (!s.position_model_running) {
    s.model_p_ne = p_ne;
    s.model_v_ne = nav.v_ne;
    s.position_model_running = true;
  }
  // The model asks for at most half the tilt authority, leaving the rest to the feedback.
  const Eigen::Vector2d rate_demand = LimitNorm(k.position_model_gain * (hold_ne - s.model_p_ne), k.max_speed_mps);
  const Eigen::Vector2d a_model = LimitNorm((rate_demand - s.model_v_ne) / k.position_model_time_constant_s,
                                            0.5 * kG * std::tan(Rad(k.max_tilt_deg)));
  const HorizontalDemand d{s.model_v_ne + LimitNorm(k.position_gain * (s.model_p_ne - p_ne), k.max_speed_mps), a_model};
  s.model_p_ne += s.model_v_ne * dt;
  s.model_v_ne += a_model * dt;
  return d;
}

// The estimate may be flown on: its velocity over the ground known and its protection level
// within the hold's alert limit, else attitude and height hold, as in a total occlusion. The
// limit is the hold's, not the integrity monitor's (the desired box): its `unusable` for an HPL
// past that says desired is not assured, which at 120 m it is not, while holding on it still
// keeps the helicopter within the adequate box where attitude hold drifts away. Following a
// target in view the position over the ground is not flown on (the target's relative one is),
// and without a ground velocity the relative one is: it is held on as long as the target is
// followed (its coast ends when it is lost).
bool UsableForPositionHold(const PositionHoldParams& k, const Reference& ref, const NavEstimate& nav) {
  if (Following(ref, nav)) return true;
  return GroundVelocityKnown(k, nav) && !(nav.integrity_reasons & kIntegrityLost) && nav.hpl_m <= k.hold_alert_limit_m;
}

// Takeoff and landing: on the ground the collective sits at flat pitch; asked to fly, it is
// ramped up (the heave model waits on it) until the helicopter is clear of where it stood;
// asked to land, it descends at the landing rate until the descent stops near the ground for a
// while (the skids carry it), and the collective is ramped back down.
void AdvancePhase(const PositionHoldParams& k, const Reference& ref, const InnerMeasurement& m, double dt,
                  double last_collective, PositionHoldState& s) {
  if (!s.phase) {
    s.phase = ref.fly ? FlightPhase::kFlying : FlightPhase::kOnGround;
    s.max_collective = ref.fly ? 1.0 : -1.0;
  }
  // On the skids the collective comes down from where it is, not from its limit.
  const auto set_down = [&] {
    s.phase = FlightPhase::kOnGround;
    s.max_collective = std::min(s.max_collective, last_collective);
  };
  switch (*s.phase) {
    case FlightPhase::kOnGround:
      if (ref.fly && m.height_known) s.phase = FlightPhase::kTakeoff, s.ground_height_m = m.height;
      break;
    case FlightPhase::kTakeoff:
      if (!ref.fly) {
        // Aborted: still standing, it is down; already light on the skids or off them, it lands,
        // and a stop back near where it stood is a touchdown (no descent may come first: it
        // may not have risen).
        if (m.height > *s.ground_height_m + k.touchdown_rate_mps * k.touchdown_confirm_s) {
          s.phase = FlightPhase::kLanding, s.touchdown_s = 0, s.descent_seen = true;
        } else {
          set_down();
        }
      } else if (m.height > *s.ground_height_m + k.liftoff_height_m) {
        s.phase = FlightPhase::kFlying;
      }
      break;
    case FlightPhase::kFlying:
      if (!ref.fly) s.phase = FlightPhase::kLanding, s.touchdown_s = 0, s.descent_seen = false;
      break;
    case FlightPhase::kLanding: {
      if (ref.fly) {
        s.phase = FlightPhase::kFlying;  // go around
        break;
      }
      // A touchdown ends a descent: only after one is under way (half the final rate) does a
      // stop near the ground count, not a climb or a hover low down; a stop, neither sinking
      // nor rising (the top of a bounce is not one); and where it stood before, near that
      // height (a stop higher up, the air cushion under the rotor, is not the ground).
      s.descent_seen |= m.height_known && m.height_rate < -0.5 * k.final_descent_rate_mps;
      const bool near_stand = !s.ground_height_m || m.height < *s.ground_height_m + k.touchdown_stand_margin_m;
      const bool stopped = s.descent_seen && m.height_known && m.height < k.touchdown_height_m && near_stand &&
                           std::abs(m.height_rate) < k.touchdown_rate_mps;
      s.touchdown_s = stopped ? s.touchdown_s + dt : 0.0;
      if (s.touchdown_s >= k.touchdown_confirm_s) set_down();
      break;
    }
  }
  const double target = *s.phase == FlightPhase::kOnGround ? -1.0 : 1.0;
  const double step = k.collective_rate_per_s * dt;
  s.max_collective = std::clamp(target, s.max_collective - step, s.max_collective + step);
}

// The ground velocity held: the estimate's, complemented by the accelerometers (the IMU's
// specific force turned to NED by the AHRS attitude, gravity added). Below 1/tau it is the
// estimate's, above it the integrated accelerations': the vision estimate's noise (the seed
// observer's velocity is a constant-velocity filter's, steps at 25 Hz) stays out of the sticks
// and its latency out of the loop's fast part. tau = 0, or the accelerometers found biased (a
// bias would hold the helicopter off by tau times it over the velocity gain): the estimate's own.
// `relative`: the velocity relative to the target instead (the smoothing starts afresh where
// one turns into the other: they differ by the target's velocity).
Eigen::Vector2d SmoothedVelocity(const PositionHoldParams& k, const ControlInputs& in, bool relative, double psi,
                                 double dt, PositionHoldState& s) {
  const Eigen::Vector2d v_estimate = relative ? in.nav.target.v_ne_from_target : in.nav.v_ne;
  if (relative != s.smoothing_relative) s.smoothing_running = false;
  s.smoothing_relative = relative;
  const bool accelerometers_biased = (in.nav.sensor_faults & kAccelBias) != 0;
  if (k.velocity_smoothing_s <= 0 || !in.imu.valid || !in.ahrs.valid || accelerometers_biased) {
    s.smoothing_running = false;  // resumes from the estimate
    return v_estimate;
  }
  if (!s.smoothing_running) {
    s.v_smoothed_ne = v_estimate;
    s.smoothing_running = true;
  }
  const Eigen::Vector3d a_ned =
      QuatFromEuler321({psi, in.ahrs.theta, in.ahrs.phi}) * in.imu.f_body + Eigen::Vector3d(0, 0, kG);
  const Eigen::Vector2d v = s.v_smoothed_ne;
  s.v_smoothed_ne += (a_ned.head<2>() + (v_estimate - v) / k.velocity_smoothing_s) * dt;
  return v;
}

// The heading the loops fly on: the AHRS's, unless the vision sensor has found it faulty (frozen,
// or outside its gate again and again); then the estimate's own, the features', carried forward
// to now. A pilot whose compass has failed flies on what the ground shows.
double HeadingForControl(const ControlInputs& in) {
  const bool faulty = in.nav.aided && (in.nav.sensor_faults & (kHeadingFrozen | kHeadingInconsistent));
  if (!faulty) return in.ahrs.psi;
  return WrapPi(in.nav.psi + in.nav.psi_rate * SecondsFromUs(in.t_us - in.nav.t_us));
}

bool Airborne(const PositionHoldState& s) {
  return s.phase == FlightPhase::kFlying || s.phase == FlightPhase::kLanding;
}

// Horizontal: position -> ground speed -> acceleration (forward, right: the heading frame).
// Without a usable estimate only the integrals' last correction, which keeps the drift slow
// (attitude hold at the trim attitude plus that).
Eigen::Vector2d HorizontalAcceleration(const PositionHoldParams& k, const Reference& ref, const ControlInputs& in,
                                       double psi, double dt, bool have_position, PositionHoldState& s) {
  const double c = std::cos(psi), sn = std::sin(psi);
  const double max_tilt = Rad(k.max_tilt_deg);
  const double i_limit = Rad(k.max_integral_tilt_deg) * kG / std::max(k.velocity_integral_gain, 1e-9);
  double accel_fwd = k.velocity_integral_gain * s.velocity_integral_fwd;
  double accel_right = k.velocity_integral_gain * s.velocity_integral_right;
  if (!have_position) {
    s.position_model_running = false;  // resumes from wherever the helicopter is then
    s.smoothing_running = false;
    return {accel_fwd, accel_right};
  }
  const HorizontalDemand demand = Demand(k, ref, in.nav, in.t_us, dt, s);
  const Eigen::Vector2d ev_ne = demand.v_ne - SmoothedVelocity(k, in, demand.relative, psi, dt, s);
  const double ev_fwd = c * ev_ne.x() + sn * ev_ne.y();
  const double ev_right = -sn * ev_ne.x() + c * ev_ne.y();
  accel_fwd = accel_fwd + k.velocity_gain * ev_fwd + c * demand.a_ne.x() + sn * demand.a_ne.y();
  accel_right = accel_right + k.velocity_gain * ev_right - sn * demand.a_ne.x() + c * demand.a_ne.y();
  // Anti-windup: an integral holds still while the tilt it adds to is limited.
  if (std::abs(accel_fwd) < kG * max_tilt || accel_fwd * ev_fwd < 0) {
    s.velocity_integral_fwd = Clamp(s.velocity_integral_fwd + ev_fwd * dt, i_limit);
  }
  if (std::abs(accel_right) < kG * max_tilt || accel_right * ev_right < 0) {
    s.velocity_integral_right = Clamp(s.velocity_integral_right + ev_right * dt, i_limit);
  }
  return {accel_fwd, accel_right};
}

// A scheduled gain: its key, where a schedule point names it, where the parameters hold it.
struct ScheduledGain {
  const char* key;
  std::optional<double> GainPoint::*point;
  double& (*of)(PositionHoldParams&);
  bool positive;  ///< > 0, or else >= 0
};
const ScheduledGain kScheduledGains[] = {
    {"position_gain", &GainPoint::position_gain, [](PositionHoldParams& k) -> double& { return k.position_gain; }, true},
    {"velocity_gain", &GainPoint::velocity_gain, [](PositionHoldParams& k) -> double& { return k.velocity_gain; }, true},
    {"velocity_integral_gain", &GainPoint::velocity_integral_gain,
     [](PositionHoldParams& k) -> double& { return k.velocity_integral_gain; }, false},
    {"velocity_smoothing_s", &GainPoint::velocity_smoothing_s,
     [](PositionHoldParams& k) -> double& { return k.velocity_smoothing_s; }, false},
    {"height_rate_gain", &GainPoint::height_rate_gain,
     [](PositionHoldParams& k) -> double& { return k.inner.height.rate_gain; }, false},
    {"height_gain", &GainPoint::height_gain, [](PositionHoldParams& k) -> double& { return k.inner.height.gain; }, false},
    {"height_integral_gain", &GainPoint::height_integral_gain,
     [](PositionHoldParams& k) -> double& { return k.inner.height.integral_gain; }, false},
};

// The estimate's height carried forward to now.
double HeightNow(const NavEstimate& nav, TimeUs t_us) { return nav.height + nav.height_rate * SecondsFromUs(t_us - nav.t_us); }

// Bumpless through the schedule: an integral keeps what it adds (its gain times its state)
// when its gain changes with the height.
void RescaleIntegrals(const PositionHoldParams& k, PositionHoldState& s) {
  const auto rescale = [](std::optional<double>& last_gain, double gain, std::initializer_list<double*> states) {
    if (last_gain && *last_gain != gain && gain > 0) {
      for (double* x : states) *x *= *last_gain / gain;
    }
    last_gain = gain;
  };
  rescale(s.height_integral_gain, k.inner.height.integral_gain, {&s.inner.integral[kHeave]});
  rescale(s.velocity_integral_gain, k.velocity_integral_gain, {&s.velocity_integral_fwd, &s.velocity_integral_right});
}

}  // namespace

std::vector<std::string> GainPoint::Validate() const {
  config::Problems p;
  p.Require(height_m >= 0 && height_m <= 1000, "height_m", "must be in 0..1000 m");
  for (const ScheduledGain& g : kScheduledGains) {
    const std::optional<double>& value = this->*g.point;
    if (value) p.Require(g.positive ? *value > 0 : *value >= 0, g.key, g.positive ? "must be > 0" : "must be >= 0");
  }
  return p.Take();
}

PositionHoldParams PositionHoldParams::At(double height_m) const {
  PositionHoldParams k = *this;
  k.schedule.clear();
  if (schedule.empty()) return k;
  // The points either side (beyond the ends the end one, twice) and the upper one's weight.
  size_t hi = 0;
  while (hi < schedule.size() && schedule[hi].height_m < height_m) ++hi;
  const size_t lo = hi == 0 ? 0 : hi - 1;
  hi = std::min(hi, schedule.size() - 1);
  const double span = schedule[hi].height_m - schedule[lo].height_m;
  const double w = span > 0 ? (height_m - schedule[lo].height_m) / span : 0.0;
  for (const ScheduledGain& g : kScheduledGains) {
    double& value = g.of(k);
    const double a = (schedule[lo].*g.point).value_or(value), b = (schedule[hi].*g.point).value_or(value);
    value = a + w * (b - a);
  }
  return k;
}

std::vector<std::string> PositionHoldParams::Validate() const {
  config::Problems p;
  const std::pair<const char*, double> positive[] = {
      {"position_gain", position_gain}, {"max_speed_mps", max_speed_mps},
      {"velocity_gain", velocity_gain}, {"max_tilt_deg", max_tilt_deg},
      {"max_velocity_sigma_mps", max_velocity_sigma_mps}, {"hold_alert_limit_m", hold_alert_limit_m},
      {"position_model_gain", position_model_gain},
      {"position_model_time_constant_s", position_model_time_constant_s},
      {"collective_rate_per_s", collective_rate_per_s}, {"liftoff_height_m", liftoff_height_m},
      {"landing_rate_mps", landing_rate_mps}, {"touchdown_height_m", touchdown_height_m},
      {"touchdown_rate_mps", touchdown_rate_mps}};
  for (const auto& [key, value] : positive) p.Require(value > 0, key, "must be > 0");
  p.Require(velocity_integral_gain >= 0, "velocity_integral_gain", "must be >= 0");
  p.Require(max_tilt_deg < 30, "max_tilt_deg", "must be < 30 deg");
  p.Require(max_integral_tilt_deg >= 0 && max_integral_tilt_deg <= max_tilt_deg, "max_integral_tilt_deg",
            "must be in 0..max_tilt_deg");
  p.Require(touchdown_confirm_s >= 0, "touchdown_confirm_s", "must be >= 0");
  p.Require(touchdown_stand_margin_m > touchdown_rate_mps * touchdown_confirm_s &&
                touchdown_stand_margin_m < liftoff_height_m,
            "touchdown_stand_margin_m", "must be above touchdown_rate_mps x touchdown_confirm_s and below liftoff_height_m");
  p.Require(velocity_smoothing_s >= 0, "velocity_smoothing_s", "must be >= 0 (0: the estimate's velocity)");
  p.Require(final_descent_rate_mps > 0 && final_descent_rate_mps <= landing_rate_mps, "final_descent_rate_mps",
            "must be in (0, landing_rate_mps]");
  p.Require(touchdown_rate_mps < 0.5 * final_descent_rate_mps, "touchdown_rate_mps",
            "must be below half the final_descent_rate_mps (a descent under way is told from a stop)");
  p.Nest("inner", inner.Validate());
  for (size_t i = 0; i < schedule.size(); ++i) {
    const std::string key = "schedule." + std::to_string(i);
    p.Nest(key, schedule[i].Validate());
    p.Require(i == 0 || schedule[i].height_m > schedule[i - 1].height_m, key + ".height_m",
              "must be above the point before's (points in increasing height)");
  }
  p.Nest("servo_monitor", servo_monitor.Validate());
  return p.Take();
}

Eigen::VectorXd StateVector(const PositionHoldState& s) {
  Eigen::VectorXd x(kStateSize);
  x[0] = s.velocity_integral_fwd;
  x[1] = s.velocity_integral_right;
  for (int i = 0; i < kAxes; ++i) {
    x[2 + 3 * i] = s.inner.model[i], x[3 + 3 * i] = s.inner.model_rate[i], x[4 + 3 * i] = s.inner.integral[i];
  }
  x.tail<6>() << s.model_p_ne, s.model_v_ne, s.v_smoothed_ne;
  return x;
}

void SetStateVector(const Eigen::VectorXd& x, PositionHoldState& s) {
  s.velocity_integral_fwd = x[0];
  s.velocity_integral_right = x[1];
  for (int i = 0; i < kAxes; ++i) {
    s.inner.model[i] = x[2 + 3 * i], s.inner.model_rate[i] = x[3 + 3 * i], s.inner.integral[i] = x[4 + 3 * i];
  }
  s.model_p_ne = x.segment<2>(kStateSize - 6);
  s.model_v_ne = x.segment<2>(kStateSize - 4);
  s.v_smoothed_ne = x.tail<2>();
  s.inner.started = s.position_model_running = s.smoothing_running = true;
}

double ScheduleHeight(const Reference& ref, const ControlInputs& in) {
  return in.nav.aided ? HeightNow(in.nav, in.t_us) : ref.height_m;
}

Command StepPositionHold(const PositionHoldParams& params, const DesignPoint& design,
                         const Reference& ref, const ControlInputs& in, PositionHoldState& s) {
  const double dt = s.last_t_us < 0 ? 0.0 : SecondsFromUs(in.t_us - s.last_t_us);
  s.last_t_us = in.t_us;
  const double psi = HeadingForControl(in);

  // Height from the estimate (radio height fused; it stays aided when the features are lost),
  // carried forward to now.
  InnerMeasurement measured;
  measured.phi = in.ahrs.phi, measured.theta = in.ahrs.theta, measured.psi = psi;
  measured.omega_body = in.imu.omega_body;
  measured.height_known = in.nav.aided;
  measured.height = HeightNow(in.nav, in.t_us);
  measured.height_rate = in.nav.height_rate;
  PositionHoldParams scheduled;
  const PositionHoldParams& k = params.schedule.empty() ? params : (scheduled = params.At(ScheduleHeight(ref, in)));
  RescaleIntegrals(k, s);
  AdvancePhase(k, ref, measured, dt, s.last_collective, s);
  const bool airborne = Airborne(s);
  const bool have_position = airborne && UsableForPositionHold(k, ref, in.nav);
  s.mode = have_position ? ControlMode::kPositionHold : ControlMode::kAttitudeHold;

  const Eigen::Vector2d accel_fr = HorizontalAcceleration(k, ref, in, psi, dt, have_position, s);
  const double max_tilt = Rad(k.max_tilt_deg);
  InnerCommand command;
  command.theta = design.trim_theta + Clamp(-accel_fr.x() / kG, max_tilt);
  command.phi = design.trim_phi + Clamp(accel_fr.y() / kG, max_tilt);
  if (!airborne) s.velocity_integral_fwd = s.velocity_integral_right = 0;
  if (s.phase == FlightPhase::kOnGround) {
    // Standing, the attitude is the ground's: asked for what it is, the cyclic rests at its trim
    // position. Lifting off, the trim attitude is asked for, so that it hangs in its hover
    // attitude as it gets light instead of sliding off sideways under the tail rotor's thrust
    // (measured: 0.5 m of drift, which the vision's first features then inherit).
    command.theta = in.ahrs.theta, command.phi = in.ahrs.phi;
  }
  command.psi = ref.psi;
  command.height = ref.height_m;
  if (s.phase == FlightPhase::kLanding) {
    // The last metres slower: the skids meet the ground at the final rate, not the descent's.
    command.climb_rate_mps = measured.height_known && measured.height < k.touchdown_height_m ? -k.final_descent_rate_mps
                                                                                              : -k.landing_rate_mps;
  }
  command.max_collective = s.max_collective;
  // On the skids (and lifting off them, the collective's ramp the limit) nothing is integrated
  // and the models wait where the helicopter is, moving with it: airborne, they take over from
  // its height and climb rate.
  command.on_skids = !airborne;
  if (!airborne) s.inner.started = false;
  Command cmd = StepModelFollowing(k.inner, design.response, design.trim, command, measured, dt, s.inner);
  cmd.t_us = in.t_us;
  s.last_collective = cmd.collective;
  return cmd;
}

}  // namespace heli::control

#include "control/position_hold.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bo105_like.h"
#include "core/rotation.h"

namespace heli::control {
namespace {

ControlInputs Hovering(double north_m, double east_m, double height_m, double psi) {
  ControlInputs in;
  in.t_us = 1'000'000;
  in.nav.t_us = in.t_us;
  in.nav.status = NavStatus::kTracking;
  in.nav.aided = true;
  in.nav.covariance *= 1e-4;
  in.nav.integrity = Integrity::kUsable;  // its protection level within the alert limit
  in.nav.hpl_m = 0.1;
  in.nav.integrity_reasons = 0;
  in.nav.p_ne = Eigen::Vector2d(north_m, east_m);
  in.nav.height = height_m;
  in.nav.psi = psi;
  in.ahrs.psi = psi;
  in.ahrs.valid = true;
  in.imu.valid = true;
  return in;
}

const DesignPoint kDesign{Command{0, 0.8, -0.5, -0.16, -0.08}, Rad(2.2), Rad(-2.9), Bo105Like()};

// The models' accelerations after a first cycle (dt = 0: the models' rates are still zero, so
// their accelerations are what the cycle asked of them): what the outer loops command.
double ModelAccel(const PositionHoldState& s, Axis axis, double dt) { return s.inner.model_rate[axis] / dt; }


TEST(PositionHoldTest, AtTheReferenceInTrimItCommandsTrim) {
  // GIVEN the helicopter exactly at the hold point in its trim attitude
  const PositionHoldParams params;
  PositionHoldState state;
  ControlInputs in = Hovering(0, 0, 20, 0);
  in.ahrs.theta = kDesign.trim_theta;
  in.ahrs.phi = kDesign.trim_phi;
  const Command c = StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  constexpr double kTol = 1e-12;  // no error: exactly the trim
  EXPECT_NEAR(c.collective, kDesign.trim.collective, kTol);
  EXPECT_NEAR(c.lon_cyclic, kDesign.trim.lon_cyclic, kTol);
  EXPECT_NEAR(c.lat_cyclic, kDesign.trim.lat_cyclic, kTol);
  EXPECT_NEAR(c.pedal, kDesign.trim.pedal, kTol);
}

TEST(PositionHoldTest, CorrectionsPointTowardsTheReference) {
  const PositionHoldParams params;
  // GIVEN a helicopter heading east, 2 m south of the hold point (the point is to its left),
  // 1 m low, and 10 deg right of the reference heading, two 20 ms cycles
  PositionHoldState state;
  ControlInputs in = Hovering(-2, 0, 19, Rad(90));
  in.ahrs.theta = kDesign.trim_theta;
  in.ahrs.phi = kDesign.trim_phi;
  const auto two_cycles = [&](const Reference& ref, PositionHoldState& s) {
    ControlInputs now = in;
    StepPositionHold(params, kDesign, ref, now, s);
    now.t_us += 20'000;
    return StepPositionHold(params, kDesign, ref, now, s);
  };
  const Command c = two_cycles(Reference{0, 0, 20, Rad(80)}, state);
  PositionHoldState on_heading_state;
  const Command on_heading = two_cycles(Reference{0, 0, 20, Rad(90)}, on_heading_state);
  // THEN the models roll left, climb and yaw left, nothing ahead or behind ...
  EXPECT_LT(ModelAccel(state, kRoll, 0.02), 0);
  EXPECT_NEAR(ModelAccel(state, kPitch, 0.02), 0, 1e-9);
  EXPECT_GT(ModelAccel(state, kHeave, 0.02), 0);
  EXPECT_LT(ModelAccel(state, kYaw, 0.02), 0);
  // ... and the sticks go that way: left, more collective, and left pedal (against what the
  // decoupling adds for the collective's torque, which alone moves it right)
  EXPECT_LT(c.lat_cyclic, kDesign.trim.lat_cyclic);
  EXPECT_GT(c.collective, kDesign.trim.collective);
  EXPECT_LT(c.pedal, on_heading.pedal);
  EXPECT_GT(on_heading.pedal, kDesign.trim.pedal);
  EXPECT_EQ(state.mode, ControlMode::kPositionHold);
}

TEST(PositionHoldTest, ACoastThatOnlyExtrapolatesHoldsAttitude) {
  // GIVEN an estimate far from the hold point whose velocity is no longer known (coasting)
  const PositionHoldParams params;
  PositionHoldState state;
  ControlInputs in = Hovering(-5, 3, 20, 0);
  in.nav.status = NavStatus::kCoasting;
  in.nav.covariance(4, 4) = in.nav.covariance(5, 5) = 0.5 * 0.5;
  in.ahrs.theta = kDesign.trim_theta;
  in.ahrs.phi = kDesign.trim_phi;
  StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  in.t_us += 20'000;
  StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  // THEN it holds the trim attitude and says so; with a known velocity it would correct
  EXPECT_EQ(state.mode, ControlMode::kAttitudeHold);
  EXPECT_NEAR(ModelAccel(state, kRoll, 0.02), 0, 1e-9);
  EXPECT_NEAR(ModelAccel(state, kPitch, 0.02), 0, 1e-9);
  in.nav.covariance(4, 4) = in.nav.covariance(5, 5) = 0.2 * 0.2;
  StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  EXPECT_EQ(state.mode, ControlMode::kPositionHold);
}

// One cycle's mode, for an estimate far from the hold point (a hold would correct).
ControlMode ModeFor(const NavEstimate& nav, const PositionHoldParams& params = {}) {
  PositionHoldState state;
  ControlInputs in = Hovering(-5, 3, 120, 0);
  in.nav = nav;
  StepPositionHold(params, kDesign, Reference{0, 0, 120, 0}, in, state);
  return state.mode;
}

TEST(PositionHoldTest, AnEstimateBoundWithinTheHoldsAlertLimitIsHeldOnPastTheDesiredBox) {
  // GIVEN a tracking estimate whose protection level is past the integrity monitor's alert limit
  // (the desired box: unusable for it) but within the hold's, its velocity noisy (high up)
  const PositionHoldParams params;
  NavEstimate nav = Hovering(-5, 3, 120, 0).nav;
  nav.covariance(4, 4) = nav.covariance(5, 5) = 0.5 * 0.5;
  nav.integrity = Integrity::kUnusable;
  nav.integrity_reasons = kIntegrityAboveAlertLimit;
  nav.hpl_m = params.hold_alert_limit_m - 0.01;
  // THEN it holds position on it; past the hold's limit it gives up to attitude hold
  EXPECT_EQ(ModeFor(nav, params), ControlMode::kPositionHold);
  nav.hpl_m = params.hold_alert_limit_m + 0.01;
  EXPECT_EQ(ModeFor(nav, params), ControlMode::kAttitudeHold);
}

TEST(PositionHoldTest, AMovingSceneOrAnEstimateNeverCapturedIsNotHeldOn) {
  // GIVEN a tight protection level, but the scene found moving, or the estimate not yet captured
  NavEstimate nav = Hovering(-5, 3, 120, 0).nav;
  nav.integrity = Integrity::kUnusable;
  nav.integrity_reasons = kIntegritySceneMoves;
  // THEN it holds attitude
  EXPECT_EQ(ModeFor(nav), ControlMode::kAttitudeHold);
  nav.integrity_reasons = kIntegrityLost;
  EXPECT_EQ(ModeFor(nav), ControlMode::kAttitudeHold);
}

TEST(PositionHoldTest, LostEstimateHoldsTrimAttitude) {
  const PositionHoldParams params;
  PositionHoldState state;
  ControlInputs in = Hovering(-50, 30, 20, 0);  // far away, but the estimate is lost
  in.nav.status = NavStatus::kLost;
  in.ahrs.theta = kDesign.trim_theta;
  in.ahrs.phi = kDesign.trim_phi;
  const Command c = StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  constexpr double kTol = 1e-12;  // no position loop without an estimate
  EXPECT_NEAR(c.lon_cyclic, kDesign.trim.lon_cyclic, kTol);
  EXPECT_NEAR(c.lat_cyclic, kDesign.trim.lat_cyclic, kTol);
  EXPECT_EQ(state.mode, ControlMode::kAttitudeHold);
}

ControlInputs AboveATargetMovingEast(double east_of_target_m) {
  ControlInputs in = Hovering(0, 0, 20, 0);  // heading north: east is to the right
  in.ahrs.theta = kDesign.trim_theta;
  in.ahrs.phi = kDesign.trim_phi;
  in.nav.target.status = TargetStatus::kTracking;
  in.nav.target.p_ne_from_target = Eigen::Vector2d(0, east_of_target_m);
  in.nav.target.v_target_ne = Eigen::Vector2d(0, 4.0);
  in.nav.target.v_ne_from_target = Eigen::Vector2d(0, -4.0);  // the helicopter still at rest
  in.nav.target.hpl_m = 0.2;
  in.nav.target.integrity = Integrity::kUsable;
  in.nav.target.integrity_reasons = 0;
  return in;
}

TEST(PositionHoldTest, FollowingATargetFeedsItsVelocityForward) {
  const PositionHoldParams params;
  Reference follow{0, 0, 20, 0};
  follow.follow_target = true;
  // GIVEN the helicopter right over a target driving east at 4 m/s, itself at rest
  const auto two_cycles = [&](const Reference& ref, PositionHoldState& state) {
    ControlInputs in = AboveATargetMovingEast(0.0);
    StepPositionHold(params, kDesign, ref, in, state);
    in.t_us += 20'000;
    return StepPositionHold(params, kDesign, ref, in, state);
  };
  PositionHoldState state;
  const Command c = two_cycles(follow, state);
  // THEN it rolls right to keep up, though it is exactly where it should be
  EXPECT_GT(ModelAccel(state, kRoll, 0.02), 0);
  EXPECT_NEAR(ModelAccel(state, kPitch, 0.02), 0, 1e-9);
  EXPECT_GT(c.lat_cyclic, kDesign.trim.lat_cyclic);
  // AND without following, at its hold point, it would not move
  PositionHoldState hold_state;
  const Command h = two_cycles(Reference{0, 0, 20, 0}, hold_state);
  EXPECT_NEAR(ModelAccel(hold_state, kRoll, 0.02), 0, 1e-9);
  EXPECT_NEAR(h.lat_cyclic, kDesign.trim.lat_cyclic, 1e-9);
}

TEST(PositionHoldTest, ATargetOutOfSightLeavesTheHelicopterWhereItLastFollowedIt) {
  const PositionHoldParams params;
  Reference follow{0, 0, 20, 0};
  follow.follow_target = true;
  PositionHoldState state;
  // GIVEN it followed the target while at (0, 0) ...
  StepPositionHold(params, kDesign, follow, AboveATargetMovingEast(0.0), state);
  ASSERT_TRUE(state.followed_ne);
  // ... WHEN the target is lost with the helicopter 3 m north of there, at rest
  ControlInputs lost = Hovering(3, 0, 20, 0);
  lost.t_us += 20'000;
  lost.ahrs.theta = kDesign.trim_theta;
  lost.ahrs.phi = kDesign.trim_phi;
  const Command c = StepPositionHold(params, kDesign, follow, lost, state);
  // THEN it flies back to that point (south: stick aft), not to the scenario's hold point
  EXPECT_LT(c.lon_cyclic, kDesign.trim.lon_cyclic);
}

TEST(PositionHoldTest, ATargetWhoseFixCannotBeTrustedIsNotFollowed) {
  const PositionHoldParams params;
  Reference follow{0, 0, 20, 0};
  follow.follow_target = true;
  PositionHoldState state;
  StepPositionHold(params, kDesign, follow, AboveATargetMovingEast(0.0), state);
  ASSERT_TRUE(state.followed_ne);
  // GIVEN the target in view but its relative estimate unusable (its protection level beyond
  // the alert limit), the helicopter 3 m north of where it last followed it, at rest
  ControlInputs in = AboveATargetMovingEast(0.0);
  in.nav.p_ne = Eigen::Vector2d(3, 0);
  in.t_us += 20'000;
  in.nav.target.hpl_m = 2.0;
  in.nav.target.integrity = Integrity::kUnusable;
  in.nav.target.integrity_reasons = kIntegrityAboveAlertLimit;
  const Command c = StepPositionHold(params, kDesign, follow, in, state);
  // THEN its velocity is not fed forward (no roll to the east): it holds the last followed point
  EXPECT_LT(c.lon_cyclic, kDesign.trim.lon_cyclic);
  EXPECT_LE(ModelAccel(state, kRoll, 0.02), 1e-9);
}

TEST(PositionHoldTest, OverAMovingSceneATargetIsFollowedOnItsRelativeVelocityAlone) {
  const PositionHoldParams params;
  Reference follow{0, 0, 20, 0};
  follow.follow_target = true;
  // GIVEN a boat 2 m east of the helicopter, both at rest, over water: the ground estimate found
  // moving and unusable, its velocity (and so the target's over the ground) the water's
  const auto at_sea = [](const Eigen::Vector2d& water_v_ne) {
    ControlInputs in = AboveATargetMovingEast(-2.0);
    in.nav.integrity = Integrity::kUnusable;
    in.nav.integrity_reasons = kIntegritySceneMoves;
    in.nav.status = NavStatus::kCoasting;
    in.nav.covariance *= 1e4;  // its velocity not known either
    in.nav.v_ne = water_v_ne;
    in.nav.target.v_ne_from_target = Eigen::Vector2d::Zero();
    in.nav.target.v_target_ne = -water_v_ne;
    return in;
  };
  const auto two_cycles = [&](const Eigen::Vector2d& water_v_ne, PositionHoldState& state) {
    ControlInputs in = at_sea(water_v_ne);
    StepPositionHold(params, kDesign, follow, in, state);
    in.t_us += 20'000;
    return StepPositionHold(params, kDesign, follow, in, state);
  };
  PositionHoldState calm, drifting;
  const Command c = two_cycles(Eigen::Vector2d::Zero(), calm);
  const Command d = two_cycles(Eigen::Vector2d(1.5, -0.7), drifting);
  // THEN it holds position on the relative estimate, rolling right towards the boat
  EXPECT_EQ(calm.mode, ControlMode::kPositionHold);
  EXPECT_GT(ModelAccel(calm, kRoll, 0.02), 0);
  EXPECT_GT(c.lat_cyclic, kDesign.trim.lat_cyclic);
  // AND whatever the water does, the same: nothing of the ground velocity reaches the sticks
  EXPECT_EQ(d.lon_cyclic, c.lon_cyclic);
  EXPECT_EQ(d.lat_cyclic, c.lat_cyclic);
  // AND with the boat lost it holds attitude (no ground to hold a position over)
  PositionHoldState lost_state;
  ControlInputs lost = at_sea(Eigen::Vector2d::Zero());
  lost.nav.target.status = TargetStatus::kNone;
  StepPositionHold(params, kDesign, follow, lost, lost_state);
  EXPECT_EQ(lost_state.mode, ControlMode::kAttitudeHold);
}

// Cycles of 20 ms at a given height and climb rate (the helicopter's, as measured).
struct Cycles {
  const PositionHoldParams& params;
  PositionHoldState& state;
  ControlInputs in = Hovering(0, 0, 1.5, 0);
  Command Run(const Reference& ref, double seconds, double height_m, double climb_mps) {
    Command c;
    for (int i = 0; i < static_cast<int>(std::lround(seconds / 0.02)); ++i) {
      in.t_us += 20'000;
      in.nav.t_us = in.t_us;
      in.nav.height = height_m, in.nav.height_rate = climb_mps;
      c = StepPositionHold(params, kDesign, ref, in, state);
    }
    return c;
  }
  /// Standing on the skids for a moment, then asked to fly (returns that reference).
  Reference StandThenTakeOff() {
    Reference ref{0, 0, 20, 0};
    ref.fly = false;
    Run(ref, 0.2, 1.5, 0.0);
    ref.fly = true;
    return ref;
  }
};

TEST(PositionHoldTest, TakeoffRampsTheCollectiveFromFlatPitchUntilLiftoff) {
  const PositionHoldParams params;
  PositionHoldState state;
  Cycles cycles{params, state};
  Reference ground{0, 0, 20, 0};
  ground.fly = false;
  // GIVEN the helicopter on its skids, not asked to fly: flat pitch, nothing integrated
  Command c = cycles.Run(ground, 1.0, 1.5, 0.0);
  EXPECT_EQ(c.collective, -1.0);
  EXPECT_EQ(state.phase, FlightPhase::kOnGround);
  EXPECT_EQ(state.mode, ControlMode::kAttitudeHold);
  // WHEN asked to fly, still standing: the collective rises at its ramp rate, not at once
  Reference fly = ground;
  fly.fly = true;
  c = cycles.Run(fly, 1.0, 1.5, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kTakeoff);
  EXPECT_NEAR(c.collective, -1.0 + params.collective_rate_per_s * 1.0, 0.02);
  EXPECT_EQ(state.inner.integral[kHeave], 0.0);
  // THEN clear of where it stood by the liftoff height it is flying, holding position
  cycles.Run(fly, 0.1, 1.5 + params.liftoff_height_m + 0.01, 1.0);
  EXPECT_EQ(state.phase, FlightPhase::kFlying);
  EXPECT_EQ(state.mode, ControlMode::kPositionHold);
}

TEST(PositionHoldTest, LandingDescendsUntilTheDescentStopsThenLowersTheCollective) {
  const PositionHoldParams params;
  PositionHoldState state;
  Cycles cycles{params, state};
  Reference land{0, 0, 20, 0};
  cycles.Run(land, 0.5, 20.0, 0.0);
  land.fly = false;
  // GIVEN a landing asked for at 20 m: the height model descends at the landing rate
  cycles.Run(land, 2.0, 20.0, -0.5);
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  // (its rate response: first order, 2 s = 4 time constants, Euler-integrated at 50 Hz)
  EXPECT_NEAR(state.inner.model_rate[kHeave],
              -params.landing_rate_mps * (1 - std::exp(-2.0 / params.inner.height.model_time_constant_s)), 2e-3);
  // WHEN the descent stops high up (a hover taken for the ground), it keeps on landing
  cycles.Run(land, 1.0, 10.0, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  // ... but stopped near the ground for the confirmation time, it is on the skids
  const Command before = cycles.Run(land, params.touchdown_confirm_s - 0.04, 1.5, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  cycles.Run(land, 0.06, 1.5, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kOnGround);
  // THEN the collective comes down at the ramp rate to flat pitch
  const Command after = cycles.Run(land, 0.5, 1.5, 0.0);
  EXPECT_LT(after.collective, before.collective);
  EXPECT_GE(after.collective, before.collective - params.collective_rate_per_s * 0.6);
  EXPECT_EQ(cycles.Run(land, 5.0, 1.5, 0.0).collective, -1.0);
}

// Specific force of a level helicopter accelerating north at a_north [m/s^2].
Eigen::Vector3d AcceleratingNorth(double a_north) { return Eigen::Vector3d(a_north, 0, -9.80665); }

TEST(PositionHoldTest, TheAccelerometersCarryTheVelocityBetweenEstimates) {
  // GIVEN a hover, then 1 m/s^2 north for 0.5 s that the (slow, delayed) estimate has not seen
  const PositionHoldParams params;
  PositionHoldState state;
  ControlInputs in = Hovering(0, 0, 20, 0);
  for (int i = 0; i < 50; ++i) {
    in.t_us += 20'000;
    in.imu.f_body = AcceleratingNorth(i < 25 ? 0.0 : 1.0);
    StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  }
  // THEN the velocity held is the integrated acceleration less the estimate's pull toward its
  // 0 m/s: v' = a - v / tau, 0.32 m/s after 0.5 s (the estimate alone would say 0)
  const double tau = params.velocity_smoothing_s, t = 0.5;
  const double closed_form = 1.0 * tau * (1 - std::exp(-t / tau));  // v' = a - v / tau from 0
  EXPECT_NEAR(state.v_smoothed_ne.x(), closed_form, 0.02);
  EXPECT_NEAR(state.v_smoothed_ne.y(), 0.0, 1e-9);
}

TEST(PositionHoldTest, TheEstimatesVelocityNoiseIsFilteredOut) {
  // GIVEN a still helicopter whose estimate's velocity alternates +-0.1 m/s each cycle
  const PositionHoldParams params;
  PositionHoldState state;
  ControlInputs in = Hovering(0, 0, 20, 0);
  in.imu.f_body = AcceleratingNorth(0.0);
  double sum_sq = 0;
  for (int i = 0; i < 500; ++i) {
    in.t_us += 20'000;
    in.nav.v_ne = Eigen::Vector2d(i % 2 ? 0.1 : -0.1, 0);
    StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
    if (i >= 250) sum_sq += state.v_smoothed_ne.x() * state.v_smoothed_ne.x();
  }
  // THEN what is held varies by a small fraction of it: at the Nyquist rate the first-order
  // filter passes dt / (2 tau) = 2 % of the amplitude
  const double rms = std::sqrt(sum_sq / 250);
  EXPECT_LT(rms, 0.1 * 0.03);
  EXPECT_GT(rms, 0.1 * 0.01);
}

TEST(GainScheduleTest, AGainIsLinearBetweenPointsHeldBeyondAndUnscheduledWhereAPointDoesNotNameIt) {
  // GIVEN a schedule whose first point names the height gain and the velocity gain, the
  // second nothing, the third the velocity gain only
  PositionHoldParams k;
  k.inner.height.gain = 8.0;
  k.velocity_gain = 1.5;
  k.schedule = {{3.0, {}, 1.0, {}, {}, {}, 3.0, {}}, {8.0}, {60.0, {}, 0.9, {}, {}, {}, {}, {}}};
  ASSERT_TRUE(k.Validate().empty());
  // THEN below the first point it holds the first's, between two points it is linear (a point
  // that does not name a gain has the unscheduled one there), above the last it holds the last's
  EXPECT_DOUBLE_EQ(k.At(1.0).inner.height.gain, 3.0);
  EXPECT_DOUBLE_EQ(k.At(3.0).inner.height.gain, 3.0);
  EXPECT_DOUBLE_EQ(k.At(5.5).inner.height.gain, 5.5);
  EXPECT_DOUBLE_EQ(k.At(20.0).inner.height.gain, 8.0);
  EXPECT_DOUBLE_EQ(k.At(500.0).inner.height.gain, 8.0);
  EXPECT_DOUBLE_EQ(k.At(5.5).velocity_gain, 1.25);
  EXPECT_DOUBLE_EQ(k.At(34.0).velocity_gain, 1.2);
  EXPECT_DOUBLE_EQ(k.At(500.0).velocity_gain, 0.9);
  // what no point names is the same everywhere, and the result has no schedule of its own
  EXPECT_DOUBLE_EQ(k.At(34.0).position_gain, k.position_gain);
  EXPECT_TRUE(k.At(34.0).schedule.empty());
  PositionHoldParams flat;
  EXPECT_DOUBLE_EQ(flat.At(100.0).velocity_gain, flat.velocity_gain);
}

TEST(GainScheduleTest, AnIntegralKeepsWhatItAddsWhenTheScheduleChangesItsGain) {
  // GIVEN a velocity integral gain halved above 60 m, and a hold at rest on its point (no
  // velocity error to integrate) whose integral has built up at 20 m
  PositionHoldParams params;
  params.velocity_integral_gain = 0.6;
  params.schedule = {{20.0}, {60.0, {}, {}, 0.3, {}, {}, {}, {}}};
  PositionHoldState state;
  ControlInputs in = Hovering(0, 0, 20, 0);
  StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  state.velocity_integral_fwd = 0.5;
  StepPositionHold(params, kDesign, Reference{0, 0, 20, 0}, in, state);
  const double added = 0.6 * state.velocity_integral_fwd;
  // WHEN the next cycle is flown at 100 m
  in = Hovering(0, 0, 100, 0);
  in.t_us += 20'000;
  StepPositionHold(params, kDesign, Reference{0, 0, 100, 0}, in, state);
  // THEN the integral is doubled: it adds what it added
  EXPECT_NEAR(0.3 * state.velocity_integral_fwd, added, 1e-9);
}

TEST(GainScheduleTest, PointsOutOfOrderOrAGainOutOfRangeAreNamed) {
  PositionHoldParams k;
  k.schedule = {{10.0}, {10.0}, {20.0, 0.0}};
  const std::vector<std::string> problems = k.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_EQ(problems[0], "schedule.1.height_m: must be above the point before's (points in increasing height)");
  EXPECT_EQ(problems[1], "schedule.2.position_gain: must be > 0");
}

TEST(PositionHoldTest, ALandingAskedForWhileClimbingLowDownIsNotATouchdown) {
  // GIVEN a takeoff just clear of the ground, climbing at 1.5 m/s, when a landing is asked for
  const PositionHoldParams params;
  PositionHoldState state;
  Cycles cycles{params, state};
  Reference ref = cycles.StandThenTakeOff();
  cycles.Run(ref, 1.0, 1.5, 0.0);
  cycles.Run(ref, 0.2, 2.1, 1.5);
  ASSERT_EQ(state.phase, FlightPhase::kFlying);
  ref.fly = false;
  // WHEN it levels off at 2.3 m (below the touchdown height, no descent yet)
  cycles.Run(ref, 1.0, 2.3, 0.0);
  // THEN it is still landing: a stop only counts after a descent
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  EXPECT_LT(state.inner.model_rate[kHeave], 0);  // the final descent is asked for
}

TEST(PositionHoldTest, ATakeoffAbortedOnTheSkidsLowersTheCollectiveFromWhereItIs) {
  const PositionHoldParams params;
  PositionHoldState state;
  Cycles cycles{params, state};
  Reference ref = cycles.StandThenTakeOff();
  const Command raised = cycles.Run(ref, 1.5, 1.5, 0.0);  // collective half way up, still standing
  ref.fly = false;
  const Command next = cycles.Run(ref, 0.02, 1.5, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kOnGround);
  EXPECT_LE(next.collective, raised.collective);
  EXPECT_GE(next.collective, raised.collective - 0.02 * params.collective_rate_per_s - 1e-9);
}

TEST(PositionHoldTest, ATakeoffAbortedLightOnTheSkidsEndsOnTheGround) {
  // GIVEN a takeoff under way, the skids unloading (reading 5 cm above where it stood)
  const PositionHoldParams params;
  PositionHoldState state;
  Cycles cycles{params, state};
  Reference ref = cycles.StandThenTakeOff();
  cycles.Run(ref, 0.5, 1.5, 0.0);  // the takeoff starts where it stands
  cycles.Run(ref, 1.0, 1.55, 0.0);
  // WHEN the takeoff is called off and it never climbs or descends
  ref.fly = false;
  cycles.Run(ref, 0.1, 1.55, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  cycles.Run(ref, params.touchdown_confirm_s + 0.1, 1.55, 0.0);
  // THEN the stop there is its touchdown: on the ground (it used to wait for a descent forever)
  EXPECT_EQ(state.phase, FlightPhase::kOnGround);
}

TEST(PositionHoldTest, AStopAboveWhereItStoodOrTheTopOfABounceIsNotATouchdown) {
  // GIVEN a landing after a takeoff from 1.5 m: a descent seen, then at 2.1 m (0.6 m above the
  // skids' height) a pause in the descent (the air cushion), then the top of a bounce lower down
  const PositionHoldParams params;
  PositionHoldState state;
  Cycles cycles{params, state};
  Reference ref = cycles.StandThenTakeOff();
  cycles.Run(ref, 0.5, 1.5, 0.0);  // the takeoff starts where it stands
  cycles.Run(ref, 3.0, 2.5, 1.0);
  ASSERT_EQ(state.phase, FlightPhase::kFlying);
  ref.fly = false;
  cycles.Run(ref, 0.5, 2.4, -0.4);
  cycles.Run(ref, 1.0, 2.1, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  // rising out of the bounce at 0.2 m/s, 10 cm above the skids: neither sinking nor stopped
  cycles.Run(ref, 1.0, 1.6, 0.2);
  EXPECT_EQ(state.phase, FlightPhase::kLanding);
  // THEN only a stop at the skids' height is the touchdown
  cycles.Run(ref, params.touchdown_confirm_s + 0.1, 1.52, 0.0);
  EXPECT_EQ(state.phase, FlightPhase::kOnGround);
}

}  // namespace
}  // namespace heli::control

// The model-following inner loops on a linear plant whose response is exactly the design
// model's (and on ones that are not): the helicopter follows the command models' closed-form
// responses, the feedback corrects a wrong model and rejects a steady moment, and limited
// sticks neither wind the integrals up nor leave the models running away.
#include "control/model_following.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "bo105_like.h"

namespace heli::control {
namespace {

const Command kTrim{0, 0.7, -0.3, 0.0, -0.2};

// The plant: body rates and climb rate driven by the response and a disturbance (angular
// and climb accelerations), small-angle kinematics, integrated at 1 kHz under sticks held
// for each 20 ms controller cycle.
struct LinearPlant {
  ControlResponse response;
  Eigen::Vector4d disturbance{Eigen::Vector4d::Zero()};
  Eigen::Vector4d rates{Eigen::Vector4d::Zero()};   // p q r h'
  Eigen::Vector4d angles{0, 0, 0, 20.0};            // phi theta psi h

  void Advance(const Command& c, double dt) {
    const Eigen::Vector4d sticks = c.Sticks() - kTrim.Sticks();
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector4d accel = response.per_rate * rates + response.per_stick * sticks + disturbance;
      angles += rates * (dt / 20);
      rates += accel * (dt / 20);
    }
  }
  InnerMeasurement Measure() const {
    InnerMeasurement m;
    m.phi = angles[0], m.theta = angles[1], m.psi = angles[2], m.height = angles[3];
    m.omega_body = rates.head<3>();
    m.height_rate = rates[3];
    return m;
  }
};

constexpr double kDt = 0.02;

struct Flight {
  std::vector<double> value;  // of the axis stepped, each cycle
  std::vector<double> model;
  std::vector<Command> sticks;
  ModelFollowingState state;
};

Flight Fly(const ModelFollowingParams& k, LinearPlant& plant, const InnerCommand& command, int cycles, int axis) {
  Flight run;
  for (int i = 0; i < cycles; ++i) {
    const Command c = StepModelFollowing(k, Bo105Like(), kTrim, command, plant.Measure(), kDt, run.state);
    plant.Advance(c, kDt);
    run.value.push_back(plant.angles[axis]);
    run.model.push_back(run.state.model[axis]);
    run.sticks.push_back(c);
  }
  return run;
}

// The command model's step response in closed form: x'' + x'/tau + (K/tau) x = (K/tau) c.
double ModelStep(const FollowingLoop& l, double step, double t) {
  const double w = std::sqrt(l.model_gain / l.model_time_constant_s);
  const double zeta = 1.0 / (2.0 * w * l.model_time_constant_s);
  if (zeta < 1) {
    const double wd = w * std::sqrt(1 - zeta * zeta);
    return step * (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t)));
  }
  const double s1 = -w * (zeta - std::sqrt(zeta * zeta - 1)), s2 = -w * (zeta + std::sqrt(zeta * zeta - 1));
  return step * (1 + (s2 * std::exp(s1 * t) - s1 * std::exp(s2 * t)) / (s1 - s2));
}

TEST(ModelFollowingTest, OnTheDesignModelTheHelicopterFollowsTheCommandModel) {
  // GIVEN the plant the inverse was made for, a 3 deg roll command (below the rate limit)
  const ModelFollowingParams k;
  LinearPlant plant{Bo105Like()};
  InnerCommand command{Rad(3), 0, 0, 20};
  const Flight run = Fly(k, plant, command, 100, 0);
  // THEN the roll follows the command model's closed form, and nothing else moves: the
  // feedforward did the work, decoupled
  double worst = 0;
  for (int i = 0; i < 100; ++i) worst = std::max(worst, std::abs(run.value[i] - ModelStep(k.roll, Rad(3), (i + 1) * kDt)));
  EXPECT_LT(worst, 0.06 * Rad(3));  // Euler integration of the model at 50 Hz, sticks held per cycle
  EXPECT_NEAR(run.value.back(), Rad(3), 1e-3 * Rad(3));
  EXPECT_LT(std::abs(plant.angles[1]), 0.02 * Rad(3));
  EXPECT_LT(std::abs(plant.angles[2]), 0.02 * Rad(3));
  EXPECT_LT(std::abs(plant.angles[3] - 20), 1e-3);
}

TEST(ModelFollowingTest, TheFeedbackMakesAWrongModelFollowToo) {
  // GIVEN a plant with half the roll control power the inverse assumes
  const ModelFollowingParams k;
  LinearPlant plant{Bo105Like()};
  plant.response.per_stick.row(0) *= 0.5;
  const Flight run = Fly(k, plant, InnerCommand{Rad(3), 0, 0, 20}, 500, 0);
  // THEN it still reaches the command, later than the model
  EXPECT_NEAR(run.value.back(), Rad(3), 0.01 * Rad(3));
  EXPECT_LT(run.value[10], run.model[10]);
}

TEST(ModelFollowingTest, TheIntegralsRejectASteadyMomentAndClimbForce) {
  // GIVEN a gust's steady rolling moment and downdraft (as accelerations)
  const ModelFollowingParams k;
  LinearPlant plant{Bo105Like()};
  plant.disturbance = Eigen::Vector4d(-2.0, 0.5, 0.3, -1.0);
  Fly(k, plant, InnerCommand{0, 0, 0, 20}, 1500, 0);
  // THEN after 30 s the attitude, heading and height are back where they were held
  EXPECT_NEAR(plant.angles[0], 0, Rad(0.05));
  EXPECT_NEAR(plant.angles[1], 0, Rad(0.05));
  EXPECT_NEAR(plant.angles[2], 0, Rad(0.05));
  EXPECT_NEAR(plant.angles[3], 20, 0.01);
}

TEST(ModelFollowingTest, TheHeadingModelTurnsAtTheRateLimit) {
  const ModelFollowingParams k;
  LinearPlant plant{Bo105Like()};
  const Flight run = Fly(k, plant, InnerCommand{0, 0, Rad(90), 20}, 600, 2);
  double fastest = 0;
  for (size_t i = 1; i < run.model.size(); ++i) fastest = std::max(fastest, (run.model[i] - run.model[i - 1]) / kDt);
  EXPECT_NEAR(fastest, Rad(k.max_yaw_rate_deg_s), Rad(0.01));
  EXPECT_NEAR(plant.angles[2], Rad(90), Rad(0.1));
}

TEST(ModelFollowingTest, ALimitedStickHoldsTheIntegralsAndSlowsTheModel) {
  // GIVEN a plant with a tenth of the collective power: a 10 m climb demand saturates it
  const ModelFollowingParams k;
  LinearPlant plant{Bo105Like()};
  plant.response.per_stick.row(3) *= 0.1;
  const Flight run = Fly(k, plant, InnerCommand{0, 0, 0, 30}, 200, 3);
  ASSERT_DOUBLE_EQ(run.sticks[50].collective, 1.0);
  // THEN the height integral never grew toward more collective (its error pushes up) ...
  EXPECT_LE(run.state.integral[kHeave], 0.0);
  // ... and the model climbs with the helicopter, not on its own: an unhedged model (the same
  // equations, nothing lost to the limit) would lead it by far more
  double free_height = 20, free_rate = 0;
  for (int i = 0; i < 200; ++i) {
    const double rate_demand = std::clamp(k.height.model_gain * (30 - free_height), -k.max_climb_rate_mps, k.max_climb_rate_mps);
    const double accel = (rate_demand - free_rate) / k.height.model_time_constant_s;
    free_height += free_rate * kDt;
    free_rate += accel * kDt;
  }
  const double hedged_lead = run.model.back() - plant.angles[3], free_lead = free_height - plant.angles[3];
  ASSERT_GT(free_lead, 3.0);
  EXPECT_LT(hedged_lead, 0.3 * free_lead);
}

TEST(ModelFollowingTest, WithoutHeightTheHeaveLoopHoldsTrim) {
  // GIVEN no height measurement (the observer not yet started)
  const ModelFollowingParams k;
  ModelFollowingState state;
  InnerMeasurement m;
  m.height_known = false;
  m.height = 0;  // meaningless
  const Command c = StepModelFollowing(k, Bo105Like(), kTrim, InnerCommand{0, 0, 0, 20}, m, kDt, state);
  EXPECT_NEAR(c.collective, kTrim.collective, 1e-12);
}

TEST(ModelFollowingTest, ACollectiveAtItsStopDoesNotTakeTheHeadingWithIt) {
  // GIVEN a climb asked for near the collective's top (trim 0.9): the collective stops at 1
  const ModelFollowingParams k;
  ControlResponse response = Bo105Like();
  response.per_rate.setZero();  // nothing asked of roll, pitch and yaw by the climb's rate
  const Command high_trim{0, 0.9, -0.3, 0.0, -0.2};
  const InnerCommand climb{0, 0, 0, 30};
  InnerMeasurement m;
  m.height = 20;
  const auto step = [&](bool on_skids, ModelFollowingState& s) {
    InnerCommand c = climb;
    c.on_skids = on_skids;
    StepModelFollowing(k, response, high_trim, c, m, kDt, s);  // starts the models
    return StepModelFollowing(k, response, high_trim, c, m, kDt, s);
  };
  ModelFollowingState flying;
  const Command sticks = step(false, flying);
  ASSERT_DOUBLE_EQ(sticks.collective, 1.0);
  // THEN the other sticks are solved again with the collective held: roll, pitch and yaw get
  // what they asked for (nothing), only the climb gives way
  const Eigen::Vector4d given = response.per_stick * (sticks.Sticks() - high_trim.Sticks());
  EXPECT_NEAR(given[kRoll], 0, 1e-9);
  EXPECT_NEAR(given[kPitch], 0, 1e-9);
  EXPECT_NEAR(given[kYaw], 0, 1e-9);
  EXPECT_NEAR(flying.model_rate[kYaw], 0, 1e-12);  // the heading model is not hedged
  EXPECT_LT(flying.model_rate[kHeave], (k.max_climb_rate_mps / k.height.model_time_constant_s) * 2 * kDt);
  // ... where only clipping it (as on the skids) would have yawed the helicopter
  ModelFollowingState standing;
  const Command clipped = step(true, standing);
  EXPECT_NE(clipped.pedal, sticks.pedal);
}

}  // namespace
}  // namespace heli::control

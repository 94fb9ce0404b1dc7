#include "sim/trim.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "sim/airframe.h"
#include "sim/atmosphere.h"

namespace heli::sim {
namespace {

constexpr double kSeaLevelDensity = 1.225;

TEST(TrimTest, HoverBalancesForcesAndMoments) {
  // GIVEN the BO 105 defaults at sea level
  const PlantParams params;
  // WHEN trimmed in hover
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  // THEN the residual vanishes
  constexpr double kResidualTol = 1e-9;  // KINSOL converges to 1e-12 on the scaled residual
  EXPECT_LT(trim.residual_norm, kResidualTol);
  const double weight = params.mass.mass * params.environment.gravity;
  // the airframe's download in the rotor wash (fuselage and tailplane; the tail rotor's force is
  // along y): the thrust carries it with the weight
  const double download = (trim.loads.f_body - trim.loads.main_rotor.f_body).z();
  constexpr double kThrustTol = 0.01;  // thrust carries weight and download up to the tilt's cosine
  EXPECT_NEAR(trim.loads.main_rotor.thrust / (weight + download), 1.0, kThrustTol);
}

TEST(TrimTest, HoverFuselageDownloadIsThreeToFivePercentOfTheWeight) {
  // GIVEN the trimmed hover (the airframe in the main rotor's wash)
  const PlantParams params;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  // WHEN the fuselage's loads are taken apart at the trim's wake
  AirRelativeMotion air;
  air.air_density = kSeaLevelDensity;
  const RotorWake wake = BuildRotorWake(params.main_rotor, params.rotor_wake, air, trim.loads.main_rotor.inflow);
  const double download = ComputeFuselage(params.fuselage, air, wake).f_body.z();
  // THEN it pushes down by 3..5 % of the weight (the literature range for conventional
  // single-rotor helicopters: Leishman, Prouty; an assumption for the BO 105, sim/bo105.yaml)
  const double weight = params.mass.mass * params.environment.gravity;
  constexpr double kMinDownloadFraction = 0.03, kMaxDownloadFraction = 0.05;
  EXPECT_GT(download / weight, kMinDownloadFraction);
  EXPECT_LT(download / weight, kMaxDownloadFraction);
}

TEST(TrimTest, HoverMatchesFlightTestWithinModelFidelity) {
  // GIVEN the reference hover trim (Padfield flight test, bo105.md)
  const PlantParams params;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  const BladePitch pitch = MixControls(params.mixing, trim.servo);
  // THEN collective and tail collective match within a degree, and the attitudes have the
  // reference signs (nose up; left roll against the tail rotor's side force)
  constexpr double kCollectiveTolDeg = 1.0;  // uniform-inflow blade element vs. flight test
  EXPECT_NEAR(Deg(pitch.theta0), 14.26, kCollectiveTolDeg);
  // 1.7 deg low: no fin blockage or tip loss yet, and the uniform-inflow blade-element
  // main-rotor torque is 337 kW against the measured 393 kW
  constexpr double kTailTolDeg = 2.0;
  EXPECT_NEAR(Deg(pitch.theta0_tail), 10.57, kTailTolDeg);
  EXPECT_GT(trim.theta, 0.0);
  EXPECT_LT(trim.phi, 0.0);
  constexpr double kAttitudeTolDeg = 0.5;  // model references' hover attitudes, no fuselage moments here
  EXPECT_NEAR(Deg(trim.theta), 2.25, kAttitudeTolDeg);  // Helisim
  // Roll: the two model references disagree by 0.37 deg (Helisim -2.60, CR-3144 case 29 -2.97;
  // the flight test has none); the trim must lie within the tolerance of the nearer one.
  const double roll_deg = Deg(trim.phi);
  EXPECT_LT(std::min(std::abs(roll_deg + 2.60), std::abs(roll_deg + 2.97)), kAttitudeTolDeg) << roll_deg;
}

TEST(TrimTest, InflowMatchesMomentumTheory) {
  // GIVEN the trimmed hover
  const PlantParams params;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  // THEN lambda_0 = sqrt(C_T / 2) (momentum theory in hover)
  const MainRotorParams& r = params.main_rotor;
  const double omega_r = r.omega * r.radius;
  const double ct = trim.loads.main_rotor.thrust / (kSeaLevelDensity * kPi * r.radius * r.radius * omega_r * omega_r);
  constexpr double kInflowTol = 1e-6;  // Newton iteration converges to 1e-12
  EXPECT_NEAR(trim.loads.main_rotor.inflow, std::sqrt(ct / 2.0), kInflowTol);
  // AND the weight's share of C_T is bo105.md's (the rest carries the airframe's download)
  const double weight = params.mass.mass * params.environment.gravity;
  const double download = (trim.loads.f_body - trim.loads.main_rotor.f_body).z();
  constexpr double kReferenceCtTol = 1e-4;  // bo105.md: C_T ~ 0.0049 at 2200 kg
  EXPECT_NEAR(ct * weight / (weight + download), 0.0049, kReferenceCtTol);
}

TEST(AtmosphereTest, IsaDensityAtSeaLevelAndAltitude) {
  constexpr double kDensityTol = 1e-3;  // table values to four digits
  EXPECT_NEAR(IsaDensity(0.0), 1.2250, kDensityTol);
  EXPECT_NEAR(IsaDensity(1000.0), 1.1117, kDensityTol);
}

}  // namespace
}  // namespace heli::sim

namespace heli::sim {
namespace {

constexpr double kMpsPerKt = 1852.0 / 3600.0;

TEST(TrimFlightTest, LevelFlightVelocityIsHorizontalWithoutSideslip) {
  // GIVEN a nose-down, rolled attitude
  const double theta = Rad(-5.0), phi = Rad(-3.0);
  // WHEN the level-flight body velocity at 50 m/s is formed
  const Eigen::Vector3d v_body = LevelFlightVelocityBody(50.0, theta, phi);
  // THEN it has the speed, no side component, and no vertical component in NED
  const Eigen::Vector3d v_ned = QuatFromEuler321({0.0, theta, phi}) * v_body;
  constexpr double kVelocityTol = 1e-12;  // round-off [m/s]
  EXPECT_NEAR(v_body.norm(), 50.0, kVelocityTol);
  EXPECT_EQ(v_body.y(), 0.0);
  EXPECT_NEAR(v_ned.z(), 0.0, kVelocityTol);
}

TEST(TrimFlightTest, ConvergesFromHoverTo120ktWithThePowerBucket) {
  // GIVEN the BO 105 at sea level
  const PlantParams params;
  constexpr double kResidualTol = 1e-9;  // KINSOL converges to 1e-12 on the scaled residual
  int min_power_kt = -1, min_collective_kt = -1;
  double min_power = 1e30, min_collective = 1e30, hover_power = 0, hover_pitch = 0, pitch_120 = 0;
  // WHEN trimmed in level flight from 0 to 120 kt in 10 kt steps
  for (int kt = 0; kt <= 120; kt += 10) {
    const TrimResult trim = TrimFlight(params, kSeaLevelDensity, kt * kMpsPerKt);
    // THEN every trim converges
    EXPECT_LT(trim.residual_norm, kResidualTol) << kt << " kt";
    const double power = trim.loads.main_rotor.torque * params.main_rotor.omega;
    const double collective = MixControls(params.mixing, trim.servo).theta0;
    if (power < min_power) { min_power = power; min_power_kt = kt; }
    if (collective < min_collective) { min_collective = collective; min_collective_kt = kt; }
    if (kt == 0) { hover_power = power; hover_pitch = trim.theta; }
    if (kt == 120) pitch_120 = trim.theta;
  }
  // AND power has its bucket between 40 and 90 kt, well below hover power (induced power falls
  // as 1/V, parasite rises as V^3), collective its minimum between 50 and 90 kt
  EXPECT_GE(min_power_kt, 40);
  EXPECT_LE(min_power_kt, 90);
  EXPECT_GE(min_collective_kt, 50);
  EXPECT_LE(min_collective_kt, 90);
  constexpr double kBucketDepth = 0.75;  // minimum power is typically half to two thirds of hover's
  EXPECT_LT(min_power, kBucketDepth * hover_power);
  // AND the nose goes down with speed to tilt the thrust against the drag
  EXPECT_LT(pitch_120, hover_pitch - Rad(5.0));
}

TEST(TrimFlightTest, FlightConditionWithoutSideslipOrClimbIsLevelFlight) {
  // GIVEN a nose-down, rolled attitude and a zero-sideslip level condition at 50 m/s
  const double theta = Rad(-5.0), phi = Rad(-3.0);
  FlightCondition c;
  c.speed_mps = 50.0;
  // THEN its body velocity is LevelFlightVelocityBody's
  EXPECT_LT((FlightVelocityBody(c, theta, phi) - LevelFlightVelocityBody(50.0, theta, phi)).norm(), 1e-12);
}

double SideslipDeg(const TrimResult& t) { return Deg(std::asin(t.v_body.y() / t.v_body.norm())); }

TEST(TrimFlightTest, SideslipTrimHasTheSideslipAndBanksIntoTheRelativeWind) {
  // GIVEN 60 kt level flight with 10 deg of sideslip (the air from the right), and without
  const PlantParams params;
  FlightCondition c;
  c.speed_mps = 60.0 * kMpsPerKt;
  const TrimResult straight = TrimFlight(params, kSeaLevelDensity, c);
  c.sideslip_rad = Rad(10.0);
  const TrimResult slipping = TrimFlight(params, kSeaLevelDensity, c);
  // THEN it converges with that sideslip, the flight path horizontal at the speed
  constexpr double kResidualTol = 1e-9;
  EXPECT_LT(slipping.residual_norm, kResidualTol);
  EXPECT_NEAR(SideslipDeg(slipping), 10.0, 1e-9);
  const Eigen::Vector3d v_ned = QuatFromEuler321({0.0, slipping.theta, slipping.phi}) * slipping.v_body;
  EXPECT_NEAR(v_ned.z(), 0.0, 1e-9);
  EXPECT_NEAR(v_ned.head<2>().norm(), c.speed_mps, 1e-9);
  // AND the fuselage's side force (toward the left, Y_v < 0) is held by banking right
  EXPECT_GT(slipping.phi, straight.phi + Rad(1.0));
}

TEST(TrimFlightTest, ClimbPowerFollowsMomentumTheory) {
  // GIVEN the hover and a 2 m/s vertical climb
  const PlantParams params;
  FlightCondition c;
  const TrimResult hover = TrimFlight(params, kSeaLevelDensity, c);
  c.climb_rate_mps = 2.0;
  const TrimResult climb = TrimFlight(params, kSeaLevelDensity, c);
  // THEN the air comes from above along the body (mostly -w)
  EXPECT_LT(climb.v_body.z(), -1.9);
  // AND the main rotor's power rises as momentum theory says for the two thrusts (the climb's
  // is higher: the fuselage's vertical drag in the wash grows with the climb rate):
  // P = kappa T v + T V_c, v_c = -V_c / 2 + sqrt(V_c^2 / 4 + v_h'^2), v_h' = v_h sqrt(T_c / T_h)
  const MainRotorParams& r = params.main_rotor;
  const double omega_r = r.omega * r.radius;
  const double t_h = hover.loads.main_rotor.thrust, t_c = climb.loads.main_rotor.thrust;
  EXPECT_GT(t_c, t_h);
  const double v_h = hover.loads.main_rotor.inflow * omega_r;
  const double v_h_at_t_c = v_h * std::sqrt(t_c / t_h);
  const double v_c = -1.0 + std::sqrt(1.0 + v_h_at_t_c * v_h_at_t_c);
  const double expected = t_c * 2.0 + r.induced_power_factor * (t_c * v_c - t_h * v_h);
  const double actual = (climb.loads.main_rotor.torque - hover.loads.main_rotor.torque) * r.omega;
  // Beyond momentum theory: the profile power's change (a few per cent of the climb power).
  constexpr double kClimbPowerTol = 0.05;
  EXPECT_NEAR(actual / expected, 1.0, kClimbPowerTol) << actual << " vs " << expected;
}

TEST(TrimFlightTest, HoverInAWindIsFlightThroughTheAir) {
  // GIVEN a 10 m/s wind from the north, the helicopter facing it
  const PlantParams params;
  const TrimResult in_wind = TrimHoverInWind(params, kSeaLevelDensity, Eigen::Vector3d(-10.0, 0, 0), 0.0);
  // THEN the trim is the 10 m/s forward-flight trim (the track along the nose instead of zero
  // sideslip: the same within the bank's tiny side component)
  const TrimResult forward = TrimFlight(params, kSeaLevelDensity, 10.0);
  EXPECT_LT((in_wind.servo - forward.servo).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_NEAR(in_wind.theta, forward.theta, Rad(0.05));
  // AND facing east in the same wind the air comes from the left: the nose-left sideslip
  const TrimResult crosswind = TrimHoverInWind(params, kSeaLevelDensity, Eigen::Vector3d(-10.0, 0, 0), kPi / 2);
  EXPECT_NEAR(SideslipDeg(crosswind), -90.0, 5.0);
}

TEST(TrimFlightTest, RejectsImpossibleConditions) {
  FlightCondition c;
  c.climb_rate_mps = -8.0;  // vortex-ring state
  EXPECT_THROW(TrimFlight(PlantParams{}, kSeaLevelDensity, c), TrimError);
  c = FlightCondition{};
  c.sideslip_rad = Rad(40.0);
  EXPECT_THROW(TrimFlight(PlantParams{}, kSeaLevelDensity, c), TrimError);
}

TEST(TrimFlightTest, RejectsNegativeSpeed) {
  EXPECT_THROW(TrimFlight(PlantParams{}, kSeaLevelDensity, -1.0), TrimError);
}

}  // namespace
}  // namespace heli::sim

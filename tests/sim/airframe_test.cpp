#include "sim/airframe.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>

#include "core/rotation.h"
#include "sim/loads.h"

namespace heli::sim {
namespace {

constexpr double kReferenceSpeed = 30.48;  // bo105.md: polynomial values at 1/2 rho 30.48^2
constexpr double kDensity = 1.225;
constexpr double kForceTol = 1e-9;  // same arithmetic in another order: round-off only [N]

AirRelativeMotion AtAlpha(double speed, double alpha, double beta = 0.0) {
  AirRelativeMotion air;
  air.air_density = kDensity;
  air.v_air_body = speed * Eigen::Vector3d(std::cos(alpha) * std::cos(beta), std::sin(beta), std::sin(alpha) * std::cos(beta));
  return air;
}

TEST(FuselageTest, ReproducesTheReferencePolynomialsAndScalesWithDynamicPressure) {
  // GIVEN the BO 105 fuselage at the reference speed, alpha = 5 deg, no sideslip, its moments
  // at the polynomials' own scale
  FuselageParams p;
  p.moment_factor = 1.0;
  const double a = Rad(5.0);
  // WHEN its loads are computed at 30.48 m/s and at twice that
  const AirframeLoads at_ref = ComputeFuselage(p, AtAlpha(kReferenceSpeed, a));
  const AirframeLoads at_double = ComputeFuselage(p, AtAlpha(2.0 * kReferenceSpeed, a));
  // THEN they are bo105.md's X_f, Z_f, M_f, and four times those at twice the speed
  EXPECT_NEAR(at_ref.f_body.x(), -580.6 - 454 * a + 6.2 * a * a + 4648.9 * a * a * a, kForceTol);
  EXPECT_NEAR(at_ref.f_body.z(), -51.1 - 1202 * a + 1515.7 * a * a - 604.2 * a * a * a, kForceTol);
  EXPECT_NEAR(at_ref.tau_body.y(), -1191.8 + 12752 * a + 8201.3 * a * a - 5796.7 * a * a * a, kForceTol);
  EXPECT_NEAR(at_double.f_body.x(), 4.0 * at_ref.f_body.x(), 4.0 * kForceTol);
  // AND in sideslip Y_f and N_f
  const double b = Rad(-4.0);
  const AirframeLoads slipping = ComputeFuselage(p, AtAlpha(kReferenceSpeed, 0.0, b));
  EXPECT_NEAR(slipping.f_body.y(), -6.9 - 2399 * b - 1.7 * b * b + 12.7 * b * b * b, kForceTol);
  EXPECT_NEAR(slipping.tau_body.z(), -10028 * b, kForceTol);
  // AND the moment factor scales the moments, not the forces
  FuselageParams scaled = p;
  scaled.moment_factor = 0.26;
  const AirframeLoads scaled_slip = ComputeFuselage(scaled, AtAlpha(kReferenceSpeed, 0.0, b));
  EXPECT_NEAR(scaled_slip.tau_body.z(), 0.26 * -10028 * b, kForceTol);
  EXPECT_NEAR(scaled_slip.f_body.y(), slipping.f_body.y(), kForceTol);
}

TEST(FuselageTest, IsFlatPlateDragAtLowSpeedAndBlendsContinuously) {
  // GIVEN the fuselage at 3 m/s climbing vertically (alpha -90 deg, where no polynomial holds)
  const FuselageParams p;
  AirRelativeMotion air;
  air.v_air_body = Eigen::Vector3d(0.0, 0.0, -3.0);
  // THEN it is the flat plate: 1/2 rho V^2 A_z downward, no moment
  const AirframeLoads hover = ComputeFuselage(p, air);
  EXPECT_NEAR(hover.f_body.z(), 0.5 * air.air_density * 9.0 * p.drag_area_m2.z(), kForceTol);
  EXPECT_EQ(hover.tau_body, Eigen::Vector3d::Zero());
  // AND the blend weight runs 0 -> 1 over the blend speeds, continuous at both ends
  constexpr double kEdge = 1e-9;  // [m/s] either side of a corner
  constexpr double kContinuityTol = 1e-6;  // smoothstep slope is zero at the corners
  EXPECT_EQ(FuselagePolynomialWeight(p, p.blend_start_mps, 0.0, 0.0), 0.0);
  EXPECT_EQ(FuselagePolynomialWeight(p, p.blend_end_mps, 0.0, 0.0), 1.0);
  EXPECT_NEAR(FuselagePolynomialWeight(p, p.blend_end_mps - kEdge, 0.0, 0.0), 1.0, kContinuityTol);
  EXPECT_NEAR(FuselagePolynomialWeight(p, 0.5 * (p.blend_start_mps + p.blend_end_mps), 0.0, 0.0), 0.5, kContinuityTol);
  // AND beyond the polynomials' 20 deg plus fade the flat plate takes over at speed too
  EXPECT_EQ(FuselagePolynomialWeight(p, 40.0, Rad(p.max_angle_deg + p.angle_fade_deg + 1.0), 0.0), 0.0);
  EXPECT_EQ(FuselagePolynomialWeight(p, 40.0, Rad(p.max_angle_deg - 1.0), 0.0), 1.0);
}

TEST(EmpennageTest, TailplaneAndFinLiftFromIncidenceAndStallAtTwo) {
  // GIVEN the BO 105 empennage at 40 m/s straight ahead
  const EmpennageParams p;
  const AirRelativeMotion air = AtAlpha(40.0, 0.0);
  const double q = 0.5 * kDensity * 40.0 * 40.0;
  // WHEN its loads are computed
  const AirframeLoads level = ComputeEmpennage(p, air);
  // THEN the tailplane lifts q S a i up, the fin pushes q S a i toward +y
  const double tailplane_lift = q * p.horizontal.area_m2 * p.horizontal.lift_slope * Rad(p.horizontal.incidence_deg);
  const double fin_force = q * p.vertical.area_m2 * p.vertical.lift_slope * Rad(p.vertical.incidence_deg);
  EXPECT_NEAR(level.f_body.z(), -tailplane_lift, kForceTol);
  EXPECT_NEAR(level.f_body.y(), fin_force, kForceTol);
  // AND the tailplane's lift pitches the nose down
  EXPECT_LT(level.tau_body.y(), 0.0);
  // AND at 40 deg angle of attack the tailplane's C_L is capped at 2
  const AirframeLoads steep = ComputeEmpennage(p, AtAlpha(40.0, Rad(40.0)));
  const double capped = q * p.horizontal.area_m2 * p.horizontal.max_lift_coefficient;
  EXPECT_NEAR(-steep.f_body.z(), capped * std::cos(Rad(40.0)), kForceTol);
}

TEST(EmpennageTest, PitchRateAddsTailplaneDamping) {
  // GIVEN forward flight with a nose-up pitch rate
  const EmpennageParams p;
  AirRelativeMotion air = AtAlpha(40.0, 0.0);
  const double steady = ComputeEmpennage(p, air).tau_body.y();
  air.omega_body = Eigen::Vector3d(0.0, 0.1, 0.0);
  // THEN the tail moves down, sees more angle of attack, and pitches the nose down harder
  EXPECT_LT(ComputeEmpennage(p, air).tau_body.y(), steady);
}

// ---- Main-rotor wash ----

constexpr double kHoverInflow = 0.0495;  // bo105.md: momentum-theory lambda_0 at 2200 kg
constexpr double kWashTol = 1e-9;        // the same closed form in another order [m/s]

AirRelativeMotion StillAir() {
  AirRelativeMotion air;
  air.air_density = kDensity;
  return air;
}

// A point at `depth` below the hub along the shaft and `in_plane` (shaft x, y) from its axis.
Eigen::Vector3d PointBelowDisc(const RotorWake& wake, double in_plane_x, double in_plane_y, double depth) {
  return wake.p_hub_in_body + wake.r_shaft_to_body * Eigen::Vector3d(in_plane_x, in_plane_y, depth);
}

// The largest change between neighbouring samples of f over [a, b] in n steps (NaN if any is not finite).
double LargestStep(const std::function<Eigen::VectorXd(double)>& f, double a, double b, int n) {
  double largest = 0.0;
  Eigen::VectorXd last = f(a);
  for (int i = 1; i <= n; ++i) {
    const Eigen::VectorXd next = f(a + (b - a) * i / n);
    if (!next.allFinite()) return std::nan("");
    largest = std::max(largest, (next - last).cwiseAbs().maxCoeff());
    last = next;
  }
  return largest;
}

Eigen::VectorXd Stack(const AirframeLoads& l) {
  Eigen::VectorXd v(6);
  v << l.f_body, l.tau_body;
  return v;
}

TEST(RotorWakeTest, HoverFuselageDownloadIsTheWashDynamicPressureOnTheImmersedArea) {
  // GIVEN the BO 105 in still air with hover inflow: the wake straight down the shaft
  PlantParams p;
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, StillAir(), kHoverInflow);
  EXPECT_EQ(wake.skew_rad, 0.0);
  const double v_i = kHoverInflow * p.main_rotor.omega * p.main_rotor.radius;
  EXPECT_NEAR(wake.induced_velocity_mps, v_i, kWashTol);
  // AND a fuselage with 70 % of its plan area sampled near the hub axis, 20 % far outside the disc
  p.fuselage.wash_stations = {{{0.5, 0.0, 0.0}, 0.3}, {{-1.0, 0.0, 0.0}, 0.4}, {{-12.0, 0.0, 0.0}, 0.2}};
  // WHEN the fuselage's loads are computed in it
  const AirframeLoads loads = ComputeFuselage(p.fuselage, StillAir(), wake);
  // THEN the immersed 70 % of the flat plate carries 1/2 rho (k v_i)^2 A_z, down (+z), along
  // the shaft (tilted forward by shaft_tilt_deg: cos of it on body z)
  constexpr double kImmersed = 0.7;
  EXPECT_NEAR(FuselageImmersedFraction(p.fuselage, wake), kImmersed, kWashTol);
  const double wash = p.fuselage.wash_factor * v_i;
  const double download =
      kImmersed * 0.5 * kDensity * wash * wash * p.fuselage.drag_area_m2.z() * std::cos(Rad(p.main_rotor.shaft_tilt_deg));
  EXPECT_NEAR(loads.f_body.z(), download, kForceTol);
  EXPECT_GT(loads.f_body.z(), 0.0);
  // AND the flat plate puts no moment about the CG
  EXPECT_EQ(loads.tau_body, Eigen::Vector3d::Zero());
}

TEST(RotorWakeTest, FuselagePolynomialsKeepTheFreeStreamTheFlatPlateTakesTheWash) {
  // GIVEN a wake straight down the shaft over the whole fuselage (its stations immersed)
  const PlantParams p;
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, StillAir(), kHoverInflow);
  constexpr double kEdgeShare = 0.05;  // the boom's rear station sits in the wake's edge
  ASSERT_NEAR(FuselageImmersedFraction(p.fuselage, wake), 1.0, kEdgeShare);  // the boom's rear station in the edge
  // WHEN the fuselage flies at 30 m/s, alpha 5 deg (polynomials only), and at 10 m/s (blend)
  const AirRelativeMotion fast = AtAlpha(30.0, Rad(5.0)), slow = AtAlpha(10.0, Rad(5.0));
  // THEN at 30 m/s the loads are the free stream's, bit for bit: no wash-induced alpha
  EXPECT_EQ(Stack(ComputeFuselage(p.fuselage, fast, wake)), Stack(ComputeFuselage(p.fuselage, fast)));
  // AND at 10 m/s the flat plate's share carries a download from the wash
  EXPECT_GT(ComputeFuselage(p.fuselage, slow, wake).f_body.z(), ComputeFuselage(p.fuselage, slow).f_body.z());
}

TEST(RotorWakeTest, NoWashOutsideTheWakeFullWashInsideIt) {
  // GIVEN a hover wake
  const PlantParams p;
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, StillAir(), kHoverInflow);
  const double factor = 1.5, depth = 2.0;
  const double half_edge = 0.5 * wake.edge_width_m;
  constexpr double kMargin = 1e-3;  // [m] past the edge's ends
  // WHEN the wash is evaluated just beyond R + edge/2 and just inside R - edge/2, at azimuths
  // THEN it is zero outside, factor v_i along the shaft inside
  for (double psi : {0.0, 1.0, 2.5, 4.0}) {
    const double out = wake.radius_m + half_edge + kMargin, in = wake.radius_m - half_edge - kMargin;
    const Eigen::Vector3d p_out = PointBelowDisc(wake, out * std::cos(psi), out * std::sin(psi), depth);
    const Eigen::Vector3d p_in = PointBelowDisc(wake, in * std::cos(psi), in * std::sin(psi), depth);
    EXPECT_EQ(WashVelocityBody(wake, p_out, factor), Eigen::Vector3d::Zero()) << psi;
    const Eigen::Vector3d shaft_down = wake.r_shaft_to_body.col(2);
    EXPECT_LT((WashVelocityBody(wake, p_in, factor) - factor * wake.induced_velocity_mps * shaft_down).norm(), kWashTol)
        << psi;
  }
  // AND above the disc there is none
  EXPECT_EQ(WashVelocityBody(wake, PointBelowDisc(wake, 0.0, 0.0, -0.5), factor), Eigen::Vector3d::Zero());
}

TEST(RotorWakeTest, SkewIsAtanMuOverLambdaAndTheEdgeMovesByDepthTimesTanSkew) {
  // GIVEN forward flight at 12 m/s with a small sideslip and climb, lambda_0 = 0.035
  const PlantParams p;
  const MainRotorParams& r = p.main_rotor;
  AirRelativeMotion air = StillAir();
  air.v_air_body = Eigen::Vector3d(12.0, 1.5, -0.5);
  const double lambda0 = 0.035;
  // WHEN the wake is built
  const RotorWake wake = BuildRotorWake(r, p.rotor_wake, air, lambda0);
  // THEN chi = atan(mu / (lambda0 - mu_z)) in shaft axes (nose-down by the shaft tilt), by hand
  const double tilt = Rad(r.shaft_tilt_deg), omega_r = r.omega * r.radius;
  const double u = air.v_air_body.x(), v = air.v_air_body.y(), w = air.v_air_body.z();
  const double mu_x = (u * std::cos(tilt) + w * std::sin(tilt)) / omega_r;  // shaft x: forward and down
  const double mu_y = v / omega_r;
  const double mu_z = (w * std::cos(tilt) - u * std::sin(tilt)) / omega_r;  // shaft z: down and aft
  constexpr double kAngleTol = 1e-12;  // [rad] round-off
  EXPECT_NEAR(wake.skew_rad, std::atan(std::hypot(mu_x, mu_y) / (lambda0 - mu_z)), kAngleTol);
  // AND the wake's edge, where the immersion is one half, lies R from the hub axis displaced
  // downstream (against the in-plane air velocity) by depth tan(chi), at every depth
  const Eigen::Vector2d downstream = -Eigen::Vector2d(mu_x, mu_y).normalized();
  constexpr double kImmersionTol = 1e-9;  // round-off in the distance, times the edge slope
  for (double depth : {0.5, 1.5, 3.0}) {
    const Eigen::Vector2d centre = depth * std::tan(wake.skew_rad) * downstream;
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector2d edge = centre + sign * wake.radius_m * downstream;
      EXPECT_NEAR(WakeImmersion(wake, PointBelowDisc(wake, edge.x(), edge.y(), depth)), 0.5, kImmersionTol) << depth;
      // the undisplaced edge is elsewhere: fully out downstream of the front, fully in ahead of the rear
      const Eigen::Vector2d hub_edge = sign * wake.radius_m * downstream;
      EXPECT_EQ(WakeImmersion(wake, PointBelowDisc(wake, hub_edge.x(), hub_edge.y(), depth)), sign > 0 ? 1.0 : 0.0)
          << depth;
    }
  }
}

TEST(RotorWakeTest, SwitchedOffOrAbsentWakeLeavesTheFreeAirLoads) {
  // GIVEN a low-speed flight condition and the wake switched off
  PlantParams p;
  const AirRelativeMotion air = AtAlpha(5.0, Rad(3.0));
  p.rotor_wake.enabled = false;
  const RotorWake off = BuildRotorWake(p.main_rotor, p.rotor_wake, air, kHoverInflow);
  // THEN the loads are those without a wake argument, bit for bit
  EXPECT_EQ(Stack(ComputeFuselage(p.fuselage, air, off)), Stack(ComputeFuselage(p.fuselage, air)));
  EXPECT_EQ(Stack(ComputeEmpennage(p.empennage, air, off)), Stack(ComputeEmpennage(p.empennage, air)));
  // AND a wake switched on changes them
  p.rotor_wake.enabled = true;
  const RotorWake on = BuildRotorWake(p.main_rotor, p.rotor_wake, air, kHoverInflow);
  EXPECT_NE(Stack(ComputeFuselage(p.fuselage, air, on)), Stack(ComputeFuselage(p.fuselage, air)));
  EXPECT_NE(Stack(ComputeEmpennage(p.empennage, air, on)), Stack(ComputeEmpennage(p.empennage, air)));
}

TEST(RotorWakeTest, TailplaneLiftsAtTheAngleOfItsVelocityRelativeToTheWash) {
  // GIVEN 20 m/s level flight with lambda_0 = 0.03: the tailplane in the wake, attached flow
  const PlantParams p;
  const LiftingSurfaceParams& s = p.empennage.horizontal;
  const AirRelativeMotion air = AtAlpha(20.0, Rad(2.0));
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, air, 0.03);
  ASSERT_EQ(WakeImmersion(wake, s.p_in_body), 1.0);
  // WHEN the empennage's loads are computed
  const AirframeLoads with_wash = ComputeEmpennage(p.empennage, air, wake);
  // THEN the tailplane's force is the lift at atan2(w - wash_z, u - wash_x) + incidence, with
  // the wash k v_i down the shaft (its body x part: -sin(tilt))
  const double tilt = Rad(p.main_rotor.shaft_tilt_deg);
  const double wash = p.empennage.tailplane_wash_factor * wake.induced_velocity_mps;
  const double u = air.v_air_body.x() + wash * std::sin(tilt), w = air.v_air_body.z() - wash * std::cos(tilt);
  const double angle = std::atan2(w, u) + Rad(s.incidence_deg);
  ASSERT_LT(std::abs(s.lift_slope * angle), s.max_lift_coefficient);  // below the cap: the linear lift
  const double speed = std::hypot(u, w);
  const double lift = 0.5 * kDensity * speed * speed * s.area_m2 * s.lift_slope * angle;
  // lift perpendicular to the local flow: body x part w/V, body z part -u/V
  const AirframeLoads fin_only = ComputeEmpennage(EmpennageParams{{0.0}, p.empennage.vertical}, air);
  EXPECT_NEAR(with_wash.f_body.x() - fin_only.f_body.x(), lift * w / speed, kForceTol);
  EXPECT_NEAR(with_wash.f_body.z() - fin_only.f_body.z(), -lift * u / speed, kForceTol);
  // AND the fin is out of the wake: its side force is unchanged
  EXPECT_NEAR(with_wash.f_body.y(), ComputeEmpennage(p.empennage, air).f_body.y(), kForceTol);
}

TEST(RotorWakeTest, TailplaneInTheLowSpeedWakeGetsADownloadThatPitchesTheNoseUp) {
  // GIVEN 8 m/s forward flight with near-hover inflow
  const PlantParams p;
  const AirRelativeMotion air = AtAlpha(8.0, 0.0);
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, air, 0.045);
  // WHEN the empennage is in the wash, and without it
  const AirframeLoads washed = ComputeEmpennage(p.empennage, air, wake);
  const AirframeLoads free_air = ComputeEmpennage(p.empennage, air);
  // THEN the tailplane is pushed down (+z) and the nose pitches up (+M), where in free air
  // its incidence lifts the tail and pitches the nose down
  EXPECT_GT(washed.f_body.z(), 0.0);
  EXPECT_GT(washed.tau_body.y(), 0.0);
  EXPECT_LT(free_air.tau_body.y(), 0.0);
}

TEST(EmpennageTest, FlowFromAboveGivesThePlateNormalForceNotLiftAlongTheBody) {
  // GIVEN the tailplane in air coming straight down at 15 m/s (the hover wash)
  EmpennageParams p;
  p.vertical.area_m2 = 0.0;  // the tailplane alone
  const LiftingSurfaceParams& s = p.horizontal;
  AirRelativeMotion air = StillAir();
  air.v_air_body = Eigen::Vector3d(0.0, 0.0, -15.0);  // the body moves up through the air
  // WHEN its loads are computed
  const AirframeLoads loads = ComputeEmpennage(p, air);
  // THEN the force is the flat plate's: 1/2 rho V V_n S C_N90 along the normal (-sin i, up cos i),
  // with V_n = -V cos i: down and slightly forward, no lift along the body x axis
  const double i = Rad(s.incidence_deg), speed = 15.0, v_normal = -speed * std::cos(i);
  const double normal_force = 0.5 * kDensity * speed * v_normal * s.area_m2 * s.normal_force_coefficient;
  EXPECT_NEAR(loads.f_body.x(), -normal_force * std::sin(i), kForceTol);
  EXPECT_NEAR(loads.f_body.z(), -normal_force * std::cos(i), kForceTol);
  EXPECT_GT(loads.f_body.z(), 0.0);
}

TEST(RotorWakeTest, LoadsAreContinuousAcrossTheWakeEdge) {
  // GIVEN the hover wake and the tailplane and fuselage sample points moved radially across its edge
  const PlantParams p;
  const AirRelativeMotion air = AtAlpha(3.0, 0.0);
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, air, kHoverInflow);
  const double from = wake.radius_m - wake.edge_width_m, to = wake.radius_m + wake.edge_width_m;
  const auto across_edge = [&](double x) {
    EmpennageParams e = p.empennage;
    FuselageParams f = p.fuselage;
    e.horizontal.p_in_body = PointBelowDisc(wake, -x, 0.0, 1.7);
    f.wash_stations = {{PointBelowDisc(wake, 0.0, x, 1.4), 1.0}};
    Eigen::VectorXd v(12);
    v << Stack(ComputeEmpennage(e, air, wake)), Stack(ComputeFuselage(f, air, wake));
    return v;
  };
  // WHEN sampled in 1000 and in 10000 steps
  const double coarse = LargestStep(across_edge, from, to, 1000), fine = LargestStep(across_edge, from, to, 10000);
  // THEN the largest step shrinks with the step (a jump would not), and every value is finite
  constexpr double kContinuousRatio = 0.2;  // continuous: ~0.1 (steps scale with the step size)
  ASSERT_FALSE(std::isnan(fine));
  EXPECT_GT(coarse, 0.0);  // the edge does change the loads
  EXPECT_LT(fine, kContinuousRatio * coarse);
}

TEST(RotorWakeTest, LoadsAreContinuousFromHoverIntoForwardFlight) {
  // GIVEN the full airframe loads at hover collective, level attitude, 0..40 m/s forward speed:
  // the fuselage and then the tailplane leave the skewed wake on the way
  const PlantParams p;
  BladePitch pitch;
  pitch.theta0 = Rad(14.0);
  pitch.theta0_tail = Rad(9.0);
  const auto at_speed = [&](double u) {
    AirRelativeMotion air = StillAir();
    air.v_air_body = Eigen::Vector3d(u, 0.0, 0.0);
    const Loads loads = ComputeLoads(p, pitch, air);
    Eigen::VectorXd v(6);
    v << loads.f_body, loads.tau_body;
    return v;
  };
  // WHEN sampled in 1000 and in 10000 steps
  const double coarse = LargestStep(at_speed, 0.0, 40.0, 1000), fine = LargestStep(at_speed, 0.0, 40.0, 10000);
  // THEN the largest step shrinks with the step, and every value is finite
  constexpr double kContinuousRatio = 0.2;  // continuous: ~0.1 (steps scale with the step size)
  ASSERT_FALSE(std::isnan(fine));
  EXPECT_LT(fine, kContinuousRatio * coarse);
  // AND the wash is there in hover and gone at 40 m/s (both surfaces out of the wake)
  AirRelativeMotion fast = StillAir();
  fast.v_air_body = Eigen::Vector3d(40.0, 0.0, 0.0);
  const Loads loads = ComputeLoads(p, pitch, fast);
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, fast, loads.main_rotor.inflow);
  EXPECT_EQ(FuselageImmersedFraction(p.fuselage, wake), 0.0);
  EXPECT_EQ(WakeImmersion(wake, p.empennage.horizontal.p_in_body), 0.0);
}

TEST(RotorWakeTest, TheWashFadesOutOverItsAdvanceRatiosAsASmoothstep) {
  // GIVEN the wake at advance ratios below, inside and above the fade (0.10..0.13), level flight
  const PlantParams p;
  const MainRotorParams& r = p.main_rotor;
  const double omega_r = r.omega * r.radius, lambda0 = 0.03;
  const auto induced = [&](double mu) {
    AirRelativeMotion air = StillAir();
    // Along the shaft's x axis: the in-plane advance ratio is mu, nothing through the disc.
    const double tilt = Rad(r.shaft_tilt_deg);
    air.v_air_body = mu * omega_r * Eigen::Vector3d(std::cos(tilt), 0.0, std::sin(tilt));
    return BuildRotorWake(r, p.rotor_wake, air, lambda0).induced_velocity_mps;
  };
  // THEN below it the wake carries lambda0 Omega R, above it nothing, half way through half
  // (smoothstep 3 x^2 - 2 x^3 at x = 0.5), and at a quarter 0.15625 of it faded
  const double full = lambda0 * omega_r;
  constexpr double kTol = 1e-9;  // [m/s] round-off
  EXPECT_NEAR(induced(0.09), full, kTol);
  EXPECT_NEAR(induced(0.115), 0.5 * full, kTol);
  EXPECT_NEAR(induced(0.1075), (1.0 - 0.15625) * full, kTol);
  EXPECT_NEAR(induced(0.14), 0.0, kTol);
}

TEST(RotorWakeTest, ValidateNamesTheBadKeys) {
  // GIVEN wash parameters out of range
  PlantParams p;
  p.fuselage.wash_factor = 2.5;
  p.fuselage.wash_stations = {{{0.0, 0.0, 0.0}, -0.1}, {{1.0, 0.0, 0.0}, 0.7}, {{2.0, 0.0, 0.0}, 0.7}};
  p.empennage.tailplane_wash_factor = -1.0;
  p.rotor_wake.edge_width_ratio = 0.0;
  p.rotor_wake.fade_end_advance_ratio = 0.05;  // below the fade's start
  p.empennage.horizontal.post_stall_end_deg = 30.0;
  // THEN each is reported with its key
  const std::vector<std::string> problems = p.Validate();
  const auto names = [&](const std::string& key) {
    return std::any_of(problems.begin(), problems.end(), [&](const std::string& m) { return m.find(key) != std::string::npos; });
  };
  EXPECT_TRUE(names("fuselage.wash_factor"));
  EXPECT_TRUE(names("fuselage.wash_stations.0.area_fraction"));
  EXPECT_TRUE(names("fuselage.wash_stations: area fractions must sum"));
  EXPECT_TRUE(names("empennage.tailplane_wash_factor"));
  EXPECT_TRUE(names("rotor_wake.edge_width_ratio"));
  EXPECT_TRUE(names("rotor_wake.fade_end_advance_ratio"));
  EXPECT_TRUE(names("empennage.horizontal.post_stall_end_deg"));
  EXPECT_TRUE(PlantParams{}.Validate().empty());
}

}  // namespace
}  // namespace heli::sim

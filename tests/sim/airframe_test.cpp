#include "sim/airframe.h"

#include <gtest/gtest.h>

#include <cmath>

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
  // GIVEN the BO 105 fuselage at the reference speed, alpha = 5 deg, no sideslip
  const FuselageParams p;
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

}  // namespace
}  // namespace heli::sim

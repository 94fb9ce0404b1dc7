// The numerical blade-element rotor against closed forms: momentum theory, the hover harmonic
// balance of the centre-spring blade and the classical forward-flight flapping of a rotor with
// flap frequency ratio 1.
#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "sim/loads.h"

namespace heli::sim {
namespace {

constexpr double kSeaLevelDensity = 1.225;
// The azimuth and span quadratures are exact for the linear-lift integrands of thrust and
// flapping (trigonometric degree 4 < 8 points, polynomial degree 4 < 8): only round-off
// remains, ~1e-15 of quantities of order 0.1.
constexpr double kQuadratureTol = 1e-12;

// A rotor whose shaft axes are the body axes at the CG: no tilt, no lever arm, so the hub's
// motion is the body's (the closed forms are written in shaft axes).
MainRotorParams ShaftAtCg() {
  MainRotorParams p;
  p.shaft_tilt_deg = 0.0;
  p.p_hub_in_body = Eigen::Vector3d::Zero();
  return p;
}

double ThrustCoefficient(const MainRotorParams& p, double thrust, double density) {
  const double omega_r = p.omega * p.radius;
  return thrust / (density * kPi * p.radius * p.radius * omega_r * omega_r);
}

TEST(MainRotorTest, HoverThrustAndInflowMatchMomentumTheory) {
  // GIVEN the BO 105 rotor in still air at 14 deg collective, no cyclic
  const MainRotorParams p = ShaftAtCg();
  BladePitch pitch;
  pitch.theta0 = Rad(14.0);
  AirRelativeMotion air;
  // WHEN its loads are computed
  const MainRotorLoads loads = ComputeMainRotor(p, pitch, air);
  // THEN lambda0 = sqrt(C_T / 2) (momentum theory), C_T is the blade-element closed form
  // sigma a0 / 2 (theta0 / 3 + theta_tw / 4 - lambda0 / 2), the thrust is along the shaft
  const double ct = ThrustCoefficient(p, loads.thrust, kSeaLevelDensity);
  EXPECT_NEAR(loads.inflow, std::sqrt(ct / 2.0), kQuadratureTol);
  const double ct_blade_element =
      0.5 * p.Solidity() * p.lift_slope * (pitch.theta0 / 3.0 + p.twist_rad / 4.0 - loads.inflow / 2.0);
  EXPECT_NEAR(ct, ct_blade_element, kQuadratureTol);
  EXPECT_NEAR(-loads.f_body.z(), loads.thrust, kQuadratureTol * loads.thrust);
  EXPECT_NEAR(loads.f_body.x(), 0.0, kQuadratureTol * loads.thrust);
  EXPECT_NEAR(loads.f_body.y(), 0.0, kQuadratureTol * loads.thrust);
  // AND the torque is induced (kappa lambda0 C_T) plus profile (sigma delta / 8)
  const double delta = p.delta0 + p.delta2 * ct * ct;
  const double cq = p.induced_power_factor * loads.inflow * ct + p.Solidity() * delta / 8.0;
  const double omega_r = p.omega * p.radius;
  const double torque_scale = kSeaLevelDensity * kPi * p.radius * p.radius * omega_r * omega_r * p.radius;
  EXPECT_NEAR(loads.torque / torque_scale, cq, kQuadratureTol);
  // AND the coning is gamma/8 (theta0 + 4/5 theta_tw - 4/3 lambda0) / lambda_beta^2
  const double gamma = p.LockNumber(kSeaLevelDensity);
  EXPECT_NEAR(loads.beta0,
              gamma / 8.0 * (pitch.theta0 + 0.8 * p.twist_rad - 4.0 / 3.0 * loads.inflow) / p.FlapFrequencyRatioSquared(),
              kQuadratureTol);
}

// The hover harmonic balance of the centre-spring blade, s = lambda_beta^2 - 1, g = gamma/8:
//   s b1c + g b1s = g (theta1c + q) + 2 p,   -g b1c + s b1s = g (theta1s + p) - 2 q.
Eigen::Vector2d HoverFlapping(const MainRotorParams& p, const BladePitch& pitch, double pb, double qb) {
  const double s = p.FlapFrequencyRatioSquared() - 1.0;
  const double g = p.LockNumber(kSeaLevelDensity) / 8.0;
  Eigen::Matrix2d a;
  a << s, g, -g, s;
  return a.partialPivLu().solve(
      Eigen::Vector2d(g * (pitch.theta1c + qb) + 2.0 * pb, g * (pitch.theta1s + pb) - 2.0 * qb));
}

TEST(MainRotorTest, HoverFlappingMatchesHarmonicBalanceForCyclicAndRates) {
  // GIVEN the centre-spring BO 105 rotor in hover at trim collective
  const MainRotorParams p = ShaftAtCg();
  struct Case {
    double theta1s, theta1c, p_rad_s, q_rad_s;
  };
  const Case cases[] = {{Rad(2.0), 0, 0, 0}, {0, Rad(1.5), 0, 0}, {0, 0, 0.3, 0}, {0, 0, 0, -0.2},
                        {Rad(-1.0), Rad(0.5), -0.1, 0.15}};
  for (const Case& c : cases) {
    BladePitch pitch;
    pitch.theta0 = Rad(14.0);
    pitch.theta1s = c.theta1s;
    pitch.theta1c = c.theta1c;
    AirRelativeMotion air;
    air.omega_body = Eigen::Vector3d(c.p_rad_s, c.q_rad_s, 0.0);
    // WHEN the numerical model flaps
    const MainRotorLoads loads = ComputeMainRotor(p, pitch, air);
    // THEN it matches the closed form
    const Eigen::Vector2d expected = HoverFlapping(p, pitch, c.p_rad_s / p.omega, c.q_rad_s / p.omega);
    EXPECT_NEAR(loads.beta1c, expected[0], kQuadratureTol) << c.theta1s << " " << c.theta1c << " " << c.p_rad_s;
    EXPECT_NEAR(loads.beta1s, expected[1], kQuadratureTol) << c.theta1s << " " << c.theta1c << " " << c.q_rad_s;
  }
}

TEST(MainRotorTest, ArticulatedHoverFlappingHasTheTextbookSigns) {
  // GIVEN no hub spring (lambda_beta = 1)
  MainRotorParams p = ShaftAtCg();
  p.hub_stiffness = 0.0;
  BladePitch pitch;
  pitch.theta0 = Rad(12.0);
  pitch.theta1s = Rad(1.0);
  pitch.theta1c = Rad(-0.5);
  AirRelativeMotion air;
  air.omega_body = Eigen::Vector3d(0.2, -0.1, 0.0);
  // WHEN flapped in hover
  const MainRotorLoads loads = ComputeMainRotor(p, pitch, air);
  // THEN beta1c = -theta1s + 16/gamma q - p, beta1s = theta1c + 16/gamma p + q (rates / Omega):
  // the disc follows the cyclic 90 deg later and lags the shaft's rotation
  const double gamma = p.LockNumber(kSeaLevelDensity);
  const double pb = air.omega_body.x() / p.omega, qb = air.omega_body.y() / p.omega;
  EXPECT_NEAR(loads.beta1c, -pitch.theta1s + 16.0 / gamma * qb - pb, kQuadratureTol);
  EXPECT_NEAR(loads.beta1s, pitch.theta1c + 16.0 / gamma * pb + qb, kQuadratureTol);
}

TEST(MainRotorTest, ForwardFlightFlappingMatchesClassicalFirstHarmonics) {
  // GIVEN no hub spring (lambda_beta = 1), the shaft at the CG, mu = 0.2 with some climb
  MainRotorParams p = ShaftAtCg();
  p.hub_stiffness = 0.0;
  const double omega_r = p.omega * p.radius;
  constexpr double kMu = 0.2;
  AirRelativeMotion air;
  air.v_air_body = Eigen::Vector3d(kMu * omega_r, 0.0, -0.01 * omega_r);
  const double mu_z = air.v_air_body.z() / omega_r;
  for (const double theta1s : {0.0, Rad(-4.0)}) {
    for (const double theta1c : {0.0, Rad(1.0)}) {
      BladePitch pitch;
      pitch.theta0 = Rad(10.0);
      pitch.theta1s = theta1s;
      pitch.theta1c = theta1c;
      // WHEN flapped
      const MainRotorLoads loads = ComputeMainRotor(p, pitch, air);
      // THEN the classical uniform-inflow, zero-offset results hold (Johnson, Helicopter
      // Theory (1980) sec. 5.5; Bramwell; rederived symbolically in these conventions:
      // psi from the tail, anticlockwise, beta1c > 0 forward, beta1s > 0 left), lambda = lambda0 - mu_z:
      //   beta0  = gamma/8 [theta0 (1 + mu^2) + theta_tw (4/5 + 2/3 mu^2) + 4/3 mu theta1s - 4/3 lambda]
      //   beta1c = -[8/3 mu (theta0 + 3/4 theta_tw - 3/4 lambda) + (1 + 3/2 mu^2) theta1s] / (1 - mu^2/2)
      //   beta1s = theta1c - 4/3 mu beta0 / (1 + mu^2/2)
      const double lambda = loads.inflow - mu_z;
      const double gamma = p.LockNumber(kSeaLevelDensity);
      const double tw = p.twist_rad, mu2 = kMu * kMu;
      const double beta0 = gamma / 8.0 *
                           (pitch.theta0 * (1 + mu2) + tw * (0.8 + 2.0 / 3.0 * mu2) + 4.0 / 3.0 * kMu * theta1s -
                            4.0 / 3.0 * lambda);
      const double beta1c =
          -(8.0 / 3.0 * kMu * (pitch.theta0 + 0.75 * tw - 0.75 * lambda) + (1 + 1.5 * mu2) * theta1s) / (1 - 0.5 * mu2);
      const double beta1s = theta1c - 4.0 / 3.0 * kMu * beta0 / (1 + 0.5 * mu2);
      EXPECT_NEAR(loads.beta0, beta0, kQuadratureTol);
      EXPECT_NEAR(loads.beta1c, beta1c, kQuadratureTol);
      EXPECT_NEAR(loads.beta1s, beta1s, kQuadratureTol);
      // AND without cyclic the disc blows back: -(8/3) mu (theta0 + 3/4 theta_tw - ...) ~ -1.8 deg here
      if (theta1s == 0.0) EXPECT_LT(loads.beta1c, -Rad(1.0));
    }
  }
}

TEST(MainRotorTest, ForwardFlightInflowSatisfiesGlauertAndThrustTiltsWithTheDisc) {
  // GIVEN the BO 105 rotor (spring hub) at mu = 0.25 with forward cyclic
  const MainRotorParams p = ShaftAtCg();
  const double omega_r = p.omega * p.radius;
  BladePitch pitch;
  pitch.theta0 = Rad(12.0);
  pitch.theta1s = Rad(-5.0);
  AirRelativeMotion air;
  air.v_air_body = Eigen::Vector3d(0.25 * omega_r, 0.0, 0.02 * omega_r);
  // WHEN its loads are computed
  const MainRotorLoads loads = ComputeMainRotor(p, pitch, air);
  // THEN lambda0 = C_T / (2 sqrt(mu^2 + (lambda0 - mu_z)^2))
  const double ct = ThrustCoefficient(p, loads.thrust, kSeaLevelDensity);
  const double mu = 0.25, mu_z = 0.02;
  constexpr double kInflowTol = 1e-12;  // Newton converged to 1e-14
  EXPECT_NEAR(loads.inflow, ct / (2.0 * std::hypot(mu, loads.inflow - mu_z)), kInflowTol);
  // AND the hub force leans the way the disc does: forward cyclic, forward tilt, forward force;
  // H and thrust agree with the tilt to within the in-plane (inflow and drag) force, a few
  // per cent of the thrust
  EXPECT_GT(loads.beta1c, 0.0);
  EXPECT_GT(loads.f_body.x(), 0.0);
  constexpr double kInPlaneFraction = 0.03;  // H_tpp / T ~ (inflow angle, profile drag) ~ 1e-2
  EXPECT_NEAR(loads.f_body.x() / loads.thrust, loads.beta1c, kInPlaneFraction);
}

TEST(MainRotorTest, ShaftPowerBalancesInducedPropulsiveAndProfilePower) {
  // GIVEN the rotor at mu = 0.15 with a side velocity, climb and cyclic
  MainRotorParams p = ShaftAtCg();
  p.induced_power_factor = 1.0;  // the torque from the integral alone
  const double omega_r = p.omega * p.radius;
  BladePitch pitch;
  pitch.theta0 = Rad(11.0);
  pitch.theta1s = Rad(-3.0);
  pitch.theta1c = Rad(1.0);
  AirRelativeMotion air;
  const Eigen::Vector3d mu(0.15, 0.03, -0.01);
  air.v_air_body = mu * omega_r;
  // WHEN its loads are computed
  const MainRotorLoads loads = ComputeMainRotor(p, pitch, air);
  // THEN the torque is the energy balance of the blade element (an identity of the integrand;
  // flapping does no work over a period): C_Q = lambda C_T + mu_x C_X + mu_y C_Y + C_Q0 with
  // lambda = lambda0 - mu_z, C_X, C_Y the hub forces, C_Q0 = sigma delta / 8 (1 + 3 mu^2)
  const double scale = kSeaLevelDensity * kPi * p.radius * p.radius * omega_r * omega_r;
  const double ct = loads.thrust / scale;
  const double mu2 = mu.head<2>().squaredNorm();
  const double delta = p.delta0 + p.delta2 * ct * ct;
  const double expected = (loads.inflow - mu.z()) * ct + mu.x() * loads.f_body.x() / scale +
                          mu.y() * loads.f_body.y() / scale + p.Solidity() * delta / 8.0 * (1.0 + 3.0 * mu2);
  // The profile drag in the reverse-flow circle (r < mu) is U_T |U_T|, not U_T^2: it changes
  // C_Q0 by ~ sigma delta mu^4 3/64 ~ 1e-8 against C_Q ~ 2e-4
  constexpr double kReverseFlowTol = 5e-8;
  EXPECT_NEAR(loads.torque / (scale * p.radius), expected, kReverseFlowTol);
}

TEST(MainRotorTest, IsDeterministicAndSmoothInSpeed) {
  // GIVEN the same inputs twice, and speeds a micro-step apart
  const MainRotorParams p;
  BladePitch pitch;
  pitch.theta0 = Rad(12.0);
  AirRelativeMotion air;
  air.v_air_body = Eigen::Vector3d(40.0, 1.0, 2.0);
  // THEN the outputs are bit-equal, and the thrust changes by a small amount
  const MainRotorLoads a = ComputeMainRotor(p, pitch, air);
  const MainRotorLoads b = ComputeMainRotor(p, pitch, air);
  EXPECT_EQ(a.thrust, b.thrust);
  EXPECT_EQ(a.f_body, b.f_body);
  air.v_air_body.x() += 1e-6;
  const MainRotorLoads c = ComputeMainRotor(p, pitch, air);
  constexpr double kSmoothTol = 1e-3;  // dT/du ~ 100 N/(m/s): 1e-4 N per micro-step, plus round-off
  EXPECT_NEAR(c.thrust, a.thrust, kSmoothTol);
  EXPECT_NE(c.thrust, a.thrust);
}

}  // namespace
}  // namespace heli::sim

// The numerical blade-element rotor against closed forms: momentum theory, the hover harmonic
// balance of the centre-spring blade and the classical forward-flight flapping of a rotor with
// flap frequency ratio 1.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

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
// motion is the body's (the closed forms are written in shaft axes), with uniform inflow (the
// classical closed forms'; Pitt-Peters's harmonics have their own tests below).
MainRotorParams ShaftAtCg() {
  MainRotorParams p;
  p.inflow = "uniform";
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
      if (theta1s == 0.0) { EXPECT_LT(loads.beta1c, -Rad(1.0)); }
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

// ---- Rotor dynamics and Pitt-Peters inflow ----

TEST(RotorDynamicsTest, EquilibriumHasZeroRatesAndTheSameLoadsAsTheQuasiSteadyRotor) {
  // GIVEN the BO 105 rotor (spring hub, shaft tilt, hub offset, Pitt-Peters) in a general motion
  // near the ground: forward and side speed, climb, rates
  const MainRotorParams p;
  BladePitch pitch;
  pitch.theta0 = Rad(12.0);
  pitch.theta1s = Rad(-3.0);
  pitch.theta1c = Rad(0.8);
  AirRelativeMotion air;
  air.v_air_body = Eigen::Vector3d(25.0, 3.0, -1.0);
  air.omega_body = Eigen::Vector3d(0.1, -0.05, 0.2);
  air.hub_height_m = 6.0;
  // WHEN the equilibrium (affine flapping, Newton on the inflow) is evaluated by the one-pass
  // dynamic model
  const MainRotorState x = QuasiSteadyMainRotor(p, pitch, air, p.omega);
  MainRotorRates rates;
  const MainRotorLoads loads = EvaluateMainRotor(p, pitch, air, x, p.omega, &rates);
  // THEN every state rate vanishes: the two computations agree
  constexpr double kAccelTol = 1e-8;  // [rad/s^2] against flap accelerations ~ Omega^2 beta ~ 100
  constexpr double kInflowRateTol = 1e-10;  // [1/s] against ~ Omega lambda ~ 2
  EXPECT_LT(rates.beta.norm(), 1e-15);
  EXPECT_LT(rates.beta_rate.cwiseAbs().maxCoeff(), kAccelTol);
  EXPECT_LT(rates.inflow.cwiseAbs().maxCoeff(), kInflowRateTol);
  // AND the quasi-steady loads are the equilibrium's
  const MainRotorLoads qs = ComputeMainRotor(p, pitch, air);
  EXPECT_EQ(qs.thrust, loads.thrust);
  EXPECT_EQ(qs.tau_body, loads.tau_body);
  EXPECT_GT(x.inflow.tail<2>().norm(), 1e-3);  // the harmonics are there
}

// Finite-difference Jacobian of the rotor's rates in (beta, beta_rate) [6] or inflow [3],
// everything else held.
Eigen::MatrixXd RotorJacobian(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                              const MainRotorState& x0, bool inflow) {
  const int n = inflow ? 3 : 6;
  Eigen::MatrixXd j(n, n);
  const auto rates_at = [&](const MainRotorState& x) {
    MainRotorRates r;
    EvaluateMainRotor(p, pitch, air, x, p.omega, &r);
    Eigen::VectorXd out(n);
    if (inflow) out = r.inflow;
    else out << r.beta, r.beta_rate;
    return out;
  };
  constexpr double kStep = 1e-6;
  for (int k = 0; k < n; ++k) {
    MainRotorState plus = x0, minus = x0;
    if (inflow) {
      plus.inflow[k] += kStep;
      minus.inflow[k] -= kStep;
    } else if (k < 3) {
      plus.beta[k] += kStep;
      minus.beta[k] -= kStep;
    } else {
      plus.beta_rate[k - 3] += kStep;
      minus.beta_rate[k - 3] -= kStep;
    }
    j.col(k) = (rates_at(plus) - rates_at(minus)) / (2.0 * kStep);
  }
  return j;
}

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(m);
  std::vector<std::complex<double>> e(solver.eigenvalues().data(), solver.eigenvalues().data() + m.rows());
  std::sort(e.begin(), e.end(), [](const auto& a, const auto& b) { return a.imag() < b.imag(); });
  return e;
}

TEST(RotorDynamicsTest, HoverFlapModesMatchTheClosedForm) {
  // GIVEN the centre-spring rotor in hover, inflow held
  const MainRotorParams p = ShaftAtCg();
  BladePitch pitch;
  pitch.theta0 = Rad(14.0);
  const AirRelativeMotion air;
  const MainRotorState x0 = QuasiSteadyMainRotor(p, pitch, air, p.omega);
  // WHEN the flapping equations are linearized
  const auto eigenvalues = SortedEigenvalues(RotorJacobian(p, pitch, air, x0, false));
  // THEN coning and the two cyclic modes are Padfield's (sec. 3.2.1): damping gamma/16 Omega,
  // frequencies omega_b, 1 + omega_b and omega_b - 1 (per rev) with
  // omega_b = sqrt(lambda_beta^2 - (gamma/16)^2), as complex pairs in the non-rotating frame
  const double g16 = p.LockNumber(kSeaLevelDensity) / 16.0;
  const double wb = std::sqrt(p.FlapFrequencyRatioSquared() - g16 * g16);
  const double expected_imag[6] = {-(1 + wb), -wb, -(wb - 1), wb - 1, wb, 1 + wb};
  constexpr double kModeTol = 1e-6;  // [rad/s] finite differences of an exactly linear system
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(eigenvalues[i].real(), -g16 * p.omega, kModeTol) << i;
    EXPECT_NEAR(eigenvalues[i].imag(), expected_imag[i] * p.omega, kModeTol) << i;
  }
}

// The rotor in hover at 14 deg of collective with its flapping held, `inflow` its model: its
// equilibrium and its inflow equations linearized there.
struct HoverInflow {
  MainRotorParams p;
  MainRotorState x0;
  Eigen::MatrixXd j;
};

HoverInflow LinearizedHoverInflow(const std::string& inflow) {
  HoverInflow h{ShaftAtCg(), {}, {}};
  h.p.inflow = inflow;
  BladePitch pitch;
  pitch.theta0 = Rad(14.0);
  const AirRelativeMotion air;
  h.x0 = QuasiSteadyMainRotor(h.p, pitch, air, h.p.omega);
  h.j = RotorJacobian(h.p, pitch, air, h.x0, true);
  return h;
}

TEST(RotorDynamicsTest, HoverInflowTimeConstantsMatchPittPeters) {
  // GIVEN the rotor in hover with its flapping held
  // WHEN the inflow equations are linearized
  const HoverInflow h = LinearizedHoverInflow("pitt_peters");
  const MainRotorParams& p = h.p;
  const MainRotorState& x0 = h.x0;
  const Eigen::MatrixXd& j = h.j;
  // THEN uniform: -Omega (sigma a / 4 + 4 nu0) / (8 / 3 pi) (the blade element's thrust falls by
  // sigma a / 4 per unit inflow, momentum's 2 nu0^2 rises by 4 nu0); harmonics: -Omega (sigma a / 16
  // + nu0) / (16 / 45 pi), decoupled in hover
  const double nu0 = x0.inflow[0];
  const double half_sigma_a = 0.5 * p.Solidity() * p.lift_slope;
  constexpr double kRateTol = 1e-5;  // [1/s] of ~10-30 1/s: finite-difference curvature
  EXPECT_NEAR(j(0, 0), -p.omega * (half_sigma_a / 2.0 + 4.0 * nu0) / (8.0 / (3.0 * kPi)), kRateTol);
  for (int k = 1; k < 3; ++k) {
    EXPECT_NEAR(j(k, k), -p.omega * (half_sigma_a / 8.0 + nu0) / (16.0 / (45.0 * kPi)), kRateTol) << k;
  }
  EXPECT_NEAR(j(1, 2), 0.0, kRateTol);
  EXPECT_NEAR(j(0, 1), 0.0, kRateTol);
}

TEST(RotorDynamicsTest, HoverHarmonicInflowFollowsTheDiscMoment) {
  // GIVEN the spring rotor in hover with cyclic and rates, Pitt-Peters inflow
  MainRotorParams p = ShaftAtCg();
  p.inflow = "pitt_peters";
  BladePitch pitch;
  pitch.theta0 = Rad(14.0);
  pitch.theta1s = Rad(1.5);
  pitch.theta1c = Rad(-0.7);
  AirRelativeMotion air;
  air.omega_body = Eigen::Vector3d(0.2, -0.1, 0.0);
  // WHEN at equilibrium
  const MainRotorState x = QuasiSteadyMainRotor(p, pitch, air, p.omega);
  // THEN the hover harmonic balance holds with the inflow gradient acting as an aerodynamic
  // rate (U_P gains r (nu1c cos + nu1s sin), as -r (q cos + p sin)): with g = gamma/8,
  // s = lambda_beta^2 - 1, q_a = q - nu1c, p_a = p - nu1s:
  //   s b1c + g b1s = g (theta1c + q_a) + 2 p,   -g b1c + s b1s = g (theta1s + p_a) - 2 q
  // and Pitt-Peters in hover gives nu1c = C_Mc / nu0, nu1s = C_Ms / nu0 with the disc moments
  // C_Mc = sigma a / 16 (theta1c + q_a - b1s), C_Ms = sigma a / 16 (theta1s + p_a + b1c)
  const double s = p.FlapFrequencyRatioSquared() - 1.0;
  const double g = p.LockNumber(kSeaLevelDensity) / 8.0;
  const double k = 0.5 * p.Solidity() * p.lift_slope / 8.0 / x.inflow[0];
  const double pb = air.omega_body.x() / p.omega, qb = air.omega_body.y() / p.omega;
  // Unknowns (b1c, b1s, nu1c, nu1s).
  Eigen::Matrix4d a;
  Eigen::Vector4d rhs;
  a << s, g, g, 0, -g, s, 0, g, 0, k, 1 + k, 0, -k, 0, 0, 1 + k;
  rhs << g * (pitch.theta1c + qb) + 2 * pb, g * (pitch.theta1s + pb) - 2 * qb, k * (pitch.theta1c + qb),
      k * (pitch.theta1s + pb);
  const Eigen::Vector4d expected = a.partialPivLu().solve(rhs);
  EXPECT_NEAR(x.beta[1], expected[0], kQuadratureTol);
  EXPECT_NEAR(x.beta[2], expected[1], kQuadratureTol);
  EXPECT_NEAR(x.inflow[1], expected[2], kQuadratureTol);
  EXPECT_NEAR(x.inflow[2], expected[3], kQuadratureTol);
  // AND the gradient follows the loading: the disc's forward tilt command loads the tail side
  EXPECT_NE(x.inflow[1], 0.0);
}

TEST(RotorDynamicsTest, ForwardFlightInflowHasPittPetersLongitudinalGradient) {
  // GIVEN an articulated rotor (no spring: no steady disc moment) at mu = 0.15 with sideslip
  MainRotorParams p = ShaftAtCg();
  p.inflow = "pitt_peters";
  p.hub_stiffness = 0.0;
  const double omega_r = p.omega * p.radius;
  BladePitch pitch;
  pitch.theta0 = Rad(10.0);
  pitch.theta1s = Rad(-3.0);
  AirRelativeMotion air;
  const Eigen::Vector3d mu(0.12, -0.09, 0.005);
  air.v_air_body = mu * omega_r;
  // WHEN at equilibrium
  const MainRotorState x = QuasiSteadyMainRotor(p, pitch, air, p.omega);
  const MainRotorLoads loads = EvaluateMainRotor(p, pitch, air, x, p.omega);
  // THEN the uniform part satisfies Glauert, and the gradient lies along the wind with
  // magnitude 15 pi / 32 tan(chi / 2) nu0 (Pitt and Peters; Coleman's kappa), larger downstream:
  // (nu1c, nu1s) = kappa nu0 (mu_x, -mu_y) / mu (downstream is psi with (-cos, sin) along -mu)
  const double ct = ThrustCoefficient(p, loads.thrust, kSeaLevelDensity);
  const double mu_xy = mu.head<2>().norm();
  const double through = x.inflow[0] - mu.z();
  constexpr double kInflowTol = 1e-12;
  EXPECT_NEAR(x.inflow[0], ct / (2.0 * std::hypot(mu_xy, through)), kInflowTol);
  const double tan_half_chi = mu_xy / (std::hypot(mu_xy, through) + through);
  const double kappa = 15.0 * kPi / 32.0 * tan_half_chi;
  // The model smooths |through-flow| by 1e-3 in the skew angle: 1e-3 relative here.
  constexpr double kSkewTol = 1e-3;
  EXPECT_NEAR(x.inflow[1], kappa * x.inflow[0] * mu.x() / mu_xy, kSkewTol * std::abs(x.inflow[1]));
  EXPECT_NEAR(x.inflow[2], -kappa * x.inflow[0] * mu.y() / mu_xy, kSkewTol * std::abs(x.inflow[2]));
}

TEST(RotorDynamicsTest, WakeSkewInflowIsColemansGradientWhateverTheDiscMoment) {
  // GIVEN the spring rotor (a steady disc moment) at mu = 0.15 with sideslip, Coleman's wake-skew
  // inflow, and the same rotor with cyclic that moves the disc's moment
  MainRotorParams p = ShaftAtCg();
  p.inflow = "wake_skew";
  const double omega_r = p.omega * p.radius;
  BladePitch pitch;
  pitch.theta0 = Rad(10.0);
  pitch.theta1s = Rad(-3.0);
  AirRelativeMotion air;
  const Eigen::Vector3d mu(0.12, -0.09, 0.005);
  air.v_air_body = mu * omega_r;
  BladePitch cyclic = pitch;
  cyclic.theta1c = Rad(2.0);
  // WHEN at equilibrium
  for (const BladePitch& b : {pitch, cyclic}) {
    const MainRotorState x = QuasiSteadyMainRotor(p, b, air, p.omega);
    const MainRotorLoads loads = EvaluateMainRotor(p, b, air, x, p.omega);
    // THEN the uniform part satisfies Glauert and the gradient is tan(chi / 2) nu0 along the
    // wind (Coleman, Stempin and Maas), larger downstream, with no share of the disc's moment
    const double ct = ThrustCoefficient(p, loads.thrust, kSeaLevelDensity);
    const double mu_xy = mu.head<2>().norm();
    const double through = x.inflow[0] - mu.z();
    EXPECT_NEAR(x.inflow[0], ct / (2.0 * std::hypot(mu_xy, through)), 1e-12);
    const double kappa = mu_xy / (std::hypot(mu_xy, through) + through);
    constexpr double kSkewTol = 1e-3;  // the skew angle's 1e-3 smoothing of |through-flow|
    EXPECT_NEAR(x.inflow[1], kappa * x.inflow[0] * mu.x() / mu_xy, kSkewTol * std::abs(x.inflow[1]));
    EXPECT_NEAR(x.inflow[2], -kappa * x.inflow[0] * mu.y() / mu_xy, kSkewTol * std::abs(x.inflow[2]));
  }
}

TEST(RotorDynamicsTest, WakeSkewHarmonicsRelaxAsPittPetersAlongWindHarmonicInHover) {
  // GIVEN the rotor in hover with its flapping held, wake-skew and uniform inflow
  for (const char* model : {"wake_skew", "uniform"}) {
    // WHEN the inflow equations are linearized
    const HoverInflow h = LinearizedHoverInflow(model);
    const MainRotorParams& p = h.p;
    const MainRotorState& x0 = h.x0;
    const Eigen::MatrixXd& j = h.j;
    // THEN the harmonics decay at Omega V_m / (L_22 M_1) = Omega 2 nu0 / (2 x 16 / (45 pi)), the
    // disc's moments left out (Pitt-Peters's hover rate without its sigma a / 16), decoupled, and
    // their target in hover is zero
    const double nu0 = x0.inflow[0];
    constexpr double kRateTol = 1e-5;
    for (int k = 1; k < 3; ++k) {
      EXPECT_NEAR(j(k, k), -p.omega * nu0 / (16.0 / (45.0 * kPi)), kRateTol) << model << k;
      EXPECT_NEAR(x0.inflow[k], 0.0, 1e-12) << model;
    }
    EXPECT_NEAR(j(1, 2), 0.0, kRateTol) << model;
  }
}

TEST(RotorDynamicsTest, AYawRateReachesTheTiltedDiscAsARollRateOnlyWithShaftAxisRates) {
  // GIVEN the rotor in hover with its shaft tilted 3 deg forward, hub at the CG
  MainRotorParams p = ShaftAtCg();
  p.shaft_tilt_deg = 3.0;
  BladePitch pitch;
  pitch.theta0 = Rad(14.0);
  AirRelativeMotion yawing;
  yawing.omega_body = Eigen::Vector3d(0.0, 0.0, 0.3);
  // WHEN it yaws at 0.3 rad/s, with the rates in shaft axes and as the body's
  MainRotorParams shaft = p;
  shaft.shaft_axis_rates = true;
  const MainRotorState hover = QuasiSteadyMainRotor(p, pitch, AirRelativeMotion{}, p.omega);
  const MainRotorState body_rates = QuasiSteadyMainRotor(p, pitch, yawing, p.omega);
  const MainRotorState shaft_rates = QuasiSteadyMainRotor(shaft, pitch, yawing, p.omega);
  // THEN with the body's rates the yaw leaves the flapping alone; in shaft axes it flaps the disc
  // as a roll rate r sin(tilt) does about the shaft's x axis (x_shaft = (cos, 0, sin) in body)
  EXPECT_NEAR((body_rates.beta - hover.beta).norm(), 0.0, kQuadratureTol);
  AirRelativeMotion rolling;
  const double tilt = Rad(3.0), roll = 0.3 * std::sin(tilt);
  rolling.omega_body = roll * Eigen::Vector3d(std::cos(tilt), 0.0, std::sin(tilt));
  const MainRotorState shaft_roll = QuasiSteadyMainRotor(shaft, pitch, rolling, p.omega);
  EXPECT_GT((shaft_rates.beta - hover.beta).norm(), 1e-4);
  EXPECT_NEAR((shaft_rates.beta - shaft_roll.beta).norm(), 0.0, kQuadratureTol);
}

}  // namespace
}  // namespace heli::sim

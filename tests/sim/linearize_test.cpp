#include "sim/linearize.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"
#include "sim/atmosphere.h"
#include "sim/plant.h"

namespace heli::sim {
namespace {

constexpr double kSeaLevelDensity = 1.225;

// Padfield indices.
enum { kU = 0, kW, kQ, kTheta, kV, kP, kPhi, kR };

LinearModel HoverModel(const PlantParams& params) {
  return LinearizeHover(params, TrimHover(params, kSeaLevelDensity), kSeaLevelDensity);
}

TEST(LinearizeTest, HeaveDerivativesMatchHelisim) {
  // GIVEN the hover linearization
  const PlantParams params;
  const LinearModel model = HoverModel(params);
  // THEN Zw and Z_theta0 are within 10 % of Helisim's (bo105.md: -0.322 1/s, -93.0 m/s^2/rad)
  constexpr double kRelativeTol = 0.10;  // the acceptance band
  EXPECT_NEAR(model.a(kW, kW) / -0.322, 1.0, kRelativeTol);
  EXPECT_NEAR(model.b(kW, 0) / -93.0, 1.0, kRelativeTol);
}

TEST(LinearizeTest, CentralDifferencesHaveConverged) {
  // GIVEN the model and central differences with half its steps
  const PlantParams params;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  const LinearModel model = LinearizeHover(params, trim, kSeaLevelDensity);
  const BladePitch u0 = MixControls(params.mixing, trim.servo);
  RigidBodyState x0;
  x0.theta = trim.theta;
  x0.phi = trim.phi;
  // THEN a few entries agree to 1e-4 relative: the steps are in the flat part of the error curve
  constexpr double kRelativeTol = 1e-4;
  // Evaluated into matrices: an `auto` would hold an Eigen expression of the dead temporaries.
  auto derivative_wrt_w = [&](double h) -> Eigen::Matrix<double, 8, 1> {
    RigidBodyState plus = x0, minus = x0;
    plus.v_body.z() += h;
    minus.v_body.z() -= h;
    return (RigidBodyDerivative(params, plus, u0, kSeaLevelDensity) - RigidBodyDerivative(params, minus, u0, kSeaLevelDensity)) / (2 * h);
  };
  const Eigen::Matrix<double, 8, 1> d_dw = derivative_wrt_w(0.005);
  EXPECT_NEAR(d_dw[2] / model.a(kW, kW), 1.0, kRelativeTol);  // Zw
  EXPECT_NEAR(d_dw[4] / model.a(kQ, kW), 1.0, kRelativeTol);  // Mw
  BladePitch plus = u0, minus = u0;
  plus.theta1s += 1e-4;
  minus.theta1s -= 1e-4;
  const Eigen::Matrix<double, 8, 1> d_dtheta1s = (RigidBodyDerivative(params, x0, plus, kSeaLevelDensity) -
                           RigidBodyDerivative(params, x0, minus, kSeaLevelDensity)) / 2e-4;
  EXPECT_NEAR(d_dtheta1s[4] / model.b(kQ, 1), 1.0, kRelativeTol);  // M_theta1s
}

TEST(LinearizeTest, DampingAndControlSignsArePhysical) {
  const LinearModel model = HoverModel(PlantParams{});
  EXPECT_LT(model.a(kQ, kQ), 0.0);  // pitch damping Mq
  EXPECT_LT(model.a(kP, kP), 0.0);  // roll damping Lp
  EXPECT_LT(model.a(kR, kR), 0.0);  // yaw damping Nr (tail rotor)
  EXPECT_GT(model.b(kQ, 1), 0.0);   // theta_1s tilts the disc aft: nose up
  EXPECT_LT(model.b(kP, 2), 0.0);   // theta_1c tilts the disc left: roll left
  EXPECT_LT(model.b(kR, 3), 0.0);   // more tail-rotor pitch: nose left
  EXPECT_DOUBLE_EQ(model.a(kTheta, kQ), std::cos(TrimHover(PlantParams{}, kSeaLevelDensity).phi));
}

TEST(LinearizeTest, ForwardFlightRotorHeaveDampingFollowsPadfieldsApproximation) {
  // GIVEN the rotor's own heave damping (no tailplane, no fuselage lift slope) in level flight
  PlantParams params;
  params.empennage.horizontal.area_m2 = 0.0;
  params.empennage.vertical.area_m2 = 0.0;
  params.fuselage.z_coefficients = {params.fuselage.z_coefficients[0], 0.0, 0.0, 0.0};
  const MainRotorParams& r = params.main_rotor;
  const double omega_r = r.omega * r.radius;
  const double a0s = r.lift_slope * r.Solidity();
  const double scale = kSeaLevelDensity * a0s * kPi * r.radius * r.radius * omega_r / (2.0 * params.mass.mass);
  for (const double kt : {40.0, 80.0, 120.0}) {
    const double speed = kt * 1852.0 / 3600.0;
    // WHEN linearized about the trim
    const LinearModel model = LinearizeTrim(params, TrimFlight(params, kSeaLevelDensity, speed), kSeaLevelDensity);
    // THEN Zw is Padfield's forward-flight estimate -rho a0 s A Omega R / (2 M) 4 mu / (8 mu + a0 s)
    // (Helicopter Flight Dynamics, sec. 4.3.2), which neglects the flapping and inflow-angle terms
    const double mu = speed / omega_r;
    const double zw = -scale * 4.0 * mu / (8.0 * mu + a0s);
    constexpr double kApproximationTol = 0.05;  // the estimate neglects flapping, inflow-angle terms: a few per cent
    EXPECT_NEAR(model.a(kW, kW) / zw, 1.0, kApproximationTol) << kt << " kt";
  }
}

// Padfield state of the plant's truth: body velocity, rates, pitch and roll.
Eigen::Matrix<double, 8, 1> PadfieldState(const TruthState& t) {
  const Eigen::Vector3d v = t.q_body_to_ned.conjugate() * t.v_ned;
  const Euler321 e = Euler321FromQuat(t.q_body_to_ned);
  const Eigen::Vector3d& w = t.omega_body;
  Eigen::Matrix<double, 8, 1> x;
  x << v.x(), v.z(), w.y(), e.theta, v.y(), w.x(), e.phi, w.z();
  return x;
}

Eigen::Vector4d PitchVector(const BladePitch& b) { return {b.theta0, b.theta1s, b.theta1c, b.theta0_tail}; }

// Drives the nonlinear plant (ODE body; servos, rotor, inflow and engines in CVODE) with a 1 s
// doublet on one servo channel, and the full linear model x' = A x + B u with the commanded
// blade-pitch deviation; returns the largest error of `state` relative to the largest
// nonlinear excursion over 2 s.
double DoubletError(int channel, double amplitude, int state) {
  constexpr TimeUs kDtUs = 1000;
  constexpr double kDt = 1e-3;
  const PlantParams params;
  const InitialCondition initial;
  Plant plant(params, initial, kDtUs);
  const double rho = IsaDensity(initial.altitude_m);
  const FullLinearModel model = LinearizeTrimFull(params, plant.trim(), rho);
  const Eigen::Vector4d pitch0 = PitchVector(MixControls(params.mixing, plant.trim().servo));
  const Eigen::Matrix<double, 8, 1> x_trim = PadfieldState(plant.truth());
  Eigen::VectorXd x_lin = Eigen::VectorXd::Zero(model.a.rows());
  double max_excursion = 0, max_error = 0;
  for (int k = 0; k < 2000; ++k) {
    Command c = plant.TrimCommand();
    const double pulse = k < 500 ? amplitude : (k < 1000 ? -amplitude : 0.0);
    double* channels[4] = {&c.collective, &c.lon_cyclic, &c.lat_cyclic, &c.pedal};
    *channels[channel] += pulse;
    const Eigen::Vector4d du =
        PitchVector(MixControls(params.mixing, Eigen::Vector4d(c.collective, c.lon_cyclic, c.lat_cyclic, c.pedal))) - pitch0;
    // Midpoint (RK2) step with the command held over the tick, as the plant holds it.
    const Eigen::VectorXd mid = x_lin + 0.5 * kDt * (model.a * x_lin + model.b * du);
    x_lin += kDt * (model.a * mid + model.b * du);
    plant.Step(c);
    const double nonlinear = PadfieldState(plant.truth())[state] - x_trim[state];
    max_excursion = std::max(max_excursion, std::abs(nonlinear));
    max_error = std::max(max_error, std::abs(nonlinear - x_lin[state]));
  }
  EXPECT_GT(max_excursion, 0.0);
  return max_error / max_excursion;
}

TEST(LinearizeTest, FullModelPredictsNonlinearDoubletResponses) {
  // GIVEN small doublets (2 % of the servo travel) on each control in turn
  // THEN over 2 s the full linear model follows the nonlinear plant's primary response within 10 %
  constexpr double kRelativeTol = 0.10;  // the acceptance band
  constexpr double kAmplitude = 0.02;
  EXPECT_LT(DoubletError(0, kAmplitude, kW), kRelativeTol) << "collective -> w";
  EXPECT_LT(DoubletError(1, kAmplitude, kQ), kRelativeTol) << "longitudinal cyclic -> q";
  EXPECT_LT(DoubletError(2, kAmplitude, kP), kRelativeTol) << "lateral cyclic -> p";
  EXPECT_LT(DoubletError(3, kAmplitude, kR), kRelativeTol) << "pedal -> r";
}

TEST(LinearizeTest, FullModelReducesToTheQuasiSteadyModelAtLowFrequency) {
  // GIVEN the hover trim, the rotor speed held (the 8-state model has no engine)
  PlantParams params;
  params.engine.hold_rotor_speed = true;
  const TrimResult trim = TrimHover(params, kSeaLevelDensity);
  // WHEN both models are linearized
  const LinearModel quasi_steady = LinearizeTrim(params, trim, kSeaLevelDensity);
  const FullLinearModel full = LinearizeTrimFull(params, trim, kSeaLevelDensity);
  ASSERT_EQ(full.a.rows(), 25);
  // THEN the slow rigid-body modes (below 1 rad/s: heave, yaw, the hover oscillations) of the
  // 8-state model are in the full model: the rotor's (10..100 rad/s) are fast enough to be
  // residualized there. The faster roll and pitch subsidences couple with the regressing flap
  // mode and are not compared.
  constexpr double kSlowMode = 1.0;   // [rad/s]
  constexpr double kResidualizationTol = 0.05;  // relative: the rotor's lag, ~ |lambda| / 10 rad/s
  int compared = 0;
  for (const auto& e : quasi_steady.eigenvalues) {
    if (std::abs(e) > kSlowMode) continue;
    double nearest = 1e9;
    for (const auto& f : full.eigenvalues) nearest = std::min(nearest, std::abs(f - e));
    EXPECT_LT(nearest / std::abs(e), kResidualizationTol) << e;
    ++compared;
  }
  EXPECT_EQ(compared, 6);
}

}  // namespace
}  // namespace heli::sim

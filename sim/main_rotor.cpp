// Main rotor: rigid centre-spring blades, blade element integrated numerically over the disc,
// first-harmonic flapping by harmonic balance, uniform Glauert inflow. Valid from hover to
// about mu = 0.3 (120 kt); no stall, compressibility or tip loss.
//
// Shaft axes: x forward, y right, z down along the shaft. Azimuth psi from the tail,
// anticlockwise seen from above; the blade's radial unit vector is (-cos psi, sin psi, 0), its
// direction of motion (sin psi, cos psi, 0). Velocities in units of Omega R, rates of Omega,
// radius r of R, psi as time. With the hub velocity (mu_x, mu_y, mu_z) and rates p, q:
//   U_T = r + mu_x sin psi + mu_y cos psi
//   U_P = lambda0 - mu_z + r beta' - r (p sin psi + q cos psi) + beta (mu_x cos psi - mu_y sin psi)
// (U_P: air through the blade downward; the last term is the hub's in-plane velocity along the
// flapped blade's normal). Lift per span 1/2 rho (Omega R)^2 c a0 (theta U_T^2 - U_P U_T) along
// the flapped blade's normal (-beta e_r - e_z), tilted back by the inflow angle U_P/U_T; profile
// drag 1/2 rho (Omega R)^2 c delta U_T |U_T| against the motion. Flap equation (moments about
// the hub of aerodynamic lift, centrifugal stiffness, spring and the gyroscopic terms of p, q):
//   beta'' + lambda_beta^2 beta = gamma/2 Int_0^1 (theta U_T^2 - U_P U_T) r dr
//                                 + 2 (p cos psi - q sin psi).
// Sign check in hover with lambda_beta = 1: beta1c = -theta1s + 16/gamma q - p,
// beta1s = theta1c + 16/gamma p + q (the disc lags a pitch rate: forward tilt for nose up).
//
// U_P is linear in (1, lambda0, beta0, beta1c, beta1s), so the harmonic balance of the flap
// equation and the thrust are linear in them for a given disc: one pass over the quadrature
// points gathers the coefficients, a 3x3 solve gives the flapping as an affine function of
// lambda0, and the thrust becomes C_T(lambda0) = ct_a + ct_b lambda0 exactly. The inflow then is
// one scalar Newton iteration on Glauert's equation; a second pass gives hub forces and torque.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/rotation.h"
#include "sim/loads.h"

namespace heli::sim {
namespace {

// Azimuth points: a uniform N-point rule is exact for trigonometric polynomials of degree < N.
// The linear-lift integrands reach degree 5 (in-plane force: U_P^2 sin psi with U_P carrying
// beta mu cos psi); 8 points make the azimuth average exact with one degree to spare, at the
// lowest cost per tick (the plant runs at 1 kHz).
constexpr int kAzimuthPoints = 8;
// Gauss-Legendre points along the span: exact for polynomials in r of degree < 2n. The
// integrands reach degree 4 (torque r theta U_T U_P); 4 points are exact to degree 7. Only the
// reverse-flow drag term U_T |U_T| (a kink at r = -mu sin psi, inside r < mu) is not a
// polynomial: its error is below 1e-3 of a profile torque that is itself a small part there.
constexpr int kSpanPoints = 4;
constexpr std::array<double, kSpanPoints> kGaussNodes = {-0.8611363115940526, -0.3399810435848563,
                                                         0.3399810435848563, 0.8611363115940526};
constexpr std::array<double, kSpanPoints> kGaussWeights = {0.3478548451374538, 0.6521451548625461,
                                                           0.6521451548625461, 0.3478548451374538};
// Newton on Glauert's equation: the step below which lambda0 counts as converged (round-off
// is ~1e-17; 1e-14 keeps trim and central-difference linearization free of iteration noise).
constexpr double kInflowTol = 1e-14;
constexpr int kInflowMaxIterations = 50;
// Keeps the momentum root's derivative finite at zero velocity through the disc (root >= 1e-8);
// shifts hover inflow (lambda ~ 0.05) by eps / (2 lambda^2) ~ 2e-14 relative.
constexpr double kInflowRegularization = 1e-16;

struct SpanPoint {
  double r;       ///< radius / R
  double weight;  ///< Gauss weight on [0, 1]
};

constexpr std::array<SpanPoint, kSpanPoints> MakeSpanPoints() {
  std::array<SpanPoint, kSpanPoints> s{};
  for (int i = 0; i < kSpanPoints; ++i) s[i] = {0.5 * (kGaussNodes[i] + 1.0), 0.5 * kGaussWeights[i]};
  return s;
}
constexpr std::array<SpanPoint, kSpanPoints> kSpan = MakeSpanPoints();

struct AzimuthPoint {
  double c;  ///< cos psi
  double s;  ///< sin psi
};

// The azimuth points' cosines and sines, computed once (immutable after initialization).
const std::array<AzimuthPoint, kAzimuthPoints>& Azimuths() {
  static const std::array<AzimuthPoint, kAzimuthPoints> table = [] {
    std::array<AzimuthPoint, kAzimuthPoints> t{};
    for (int i = 0; i < kAzimuthPoints; ++i) {
      const double psi = 2.0 * kPi * i / kAzimuthPoints;
      t[i] = {std::cos(psi), std::sin(psi)};
    }
    return t;
  }();
  return table;
}

// Glauert: 2 lambda0 sqrt(mu^2 + (lambda0 - mu_z)^2) = ct_a + ct_b lambda0, Newton from the
// hover momentum value.
double SolveGlauert(double ct_a, double ct_b, double mu, double mu_z) {
  double l0 = std::copysign(std::sqrt(std::max(std::abs(ct_a), 1e-8) / 2.0), ct_a);
  for (int i = 0; i < kInflowMaxIterations; ++i) {
    const double lam = l0 - mu_z;
    const double root = std::sqrt(mu * mu + lam * lam + kInflowRegularization);
    const double f = 2.0 * l0 * root - (ct_a + ct_b * l0);
    const double df = 2.0 * root + 2.0 * l0 * lam / root - ct_b;
    const double step = f / df;
    l0 -= step;
    if (std::abs(step) < kInflowTol) break;
  }
  return l0;
}

// Cheeseman and Bennett's image-rotor ground effect: the induced velocity at a given thrust is
// k times its value out of ground effect, k = 1 - (R / 4 z)^2 / (1 + (mu / lambda)^2).
double GroundEffectFactor(const MainRotorParams& p, double hub_height_m, double mu, double through_flow) {
  if (!p.ground_effect || !std::isfinite(hub_height_m)) return 1.0;
  const double z_over_r = std::max(hub_height_m / p.radius, p.ground_effect_min_height_ratio);
  const double image = 1.0 / (16.0 * z_over_r * z_over_r);  // (R / 4 z)^2
  const double speed_ratio = mu / std::max(std::abs(through_flow), 1e-6);
  return 1.0 - image / (1.0 + speed_ratio * speed_ratio);
}

}  // namespace

double SolveInflow(double thrust_slope_term, double half_lift_solidity, double mu, double mu_z,
                   double* ct_out) {
  // C_T = k (T - (lambda0 - mu_z) / 2): affine in lambda0.
  const double k = half_lift_solidity;
  const double l0 = SolveGlauert(k * (thrust_slope_term + 0.5 * mu_z), -0.5 * k, mu, mu_z);
  if (ct_out) *ct_out = k * (thrust_slope_term - 0.5 * (l0 - mu_z));
  return l0;
}

MainRotorLoads ComputeMainRotor(const MainRotorParams& p, const BladePitch& pitch,
                                const AirRelativeMotion& air) {
  const double omega_r = p.omega * p.radius;
  const double area = kPi * p.radius * p.radius;
  const double dyn = air.air_density * area * omega_r * omega_r;  // rho A (Omega R)^2
  const double half_sigma_a = 0.5 * p.Solidity() * p.lift_slope;
  const double gamma = p.LockNumber(air.air_density);
  const double lambda_beta2 = p.FlapFrequencyRatioSquared();

  // Shaft axes: body axes pitched nose-down by the forward shaft tilt.
  const Eigen::Matrix3d r_shaft_to_body =
      Eigen::AngleAxisd(-Rad(p.shaft_tilt_deg), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d v_hub_body = air.v_air_body + air.omega_body.cross(p.p_hub_in_body);
  const Eigen::Vector3d mu_shaft = r_shaft_to_body.transpose() * v_hub_body / omega_r;
  const Eigen::Vector3d w_shaft = r_shaft_to_body.transpose() * air.omega_body / p.omega;
  const double mu_x = mu_shaft.x(), mu_y = mu_shaft.y(), mu_z = mu_shaft.z();
  const double pb = w_shaft.x(), qb = w_shaft.y();

  // Pass 1: harmonic balance coefficients. U_P = sum_k g_k x_k with x = (1, lambda0, beta0,
  // beta1c, beta1s). Flap rows j (weights 1, 2 cos, 2 sin): gamma/2 avg[w_j Int theta U_T^2 r]
  // = flap_f[j], avg[w_j Int g_k U_T r] = flap_m(j, k); thrust: avg[Int theta U_T^2] and
  // avg[Int g_k U_T].
  Eigen::Vector3d flap_f = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 3, 5> flap_m = Eigen::Matrix<double, 3, 5>::Zero();
  double thrust_f = 0;
  Eigen::Matrix<double, 1, 5> thrust_m = Eigen::Matrix<double, 1, 5>::Zero();
  for (const AzimuthPoint& az : Azimuths()) {
    const double c = az.c, s = az.s;
    const double w_in_plane = mu_x * c - mu_y * s;  // hub velocity along -e_r
    const double theta_c = pitch.theta0 + pitch.theta1c * c + pitch.theta1s * s;
    const Eigen::Vector3d weights(1.0, 2.0 * c, 2.0 * s);
    for (const SpanPoint& sp : kSpan) {
      const double r = sp.r;
      const double ut = r + mu_x * s + mu_y * c;
      const double theta = theta_c + r * p.twist_rad;
      Eigen::Matrix<double, 1, 5> g;
      g << -mu_z - r * (pb * s + qb * c), 1.0, w_in_plane, -r * s + c * w_in_plane, r * c + s * w_in_plane;
      const double wt = sp.weight / kAzimuthPoints;
      const double lift_pitch = theta * ut * ut;
      flap_f += weights * (wt * lift_pitch * r);
      flap_m += weights * (wt * ut * r) * g;
      thrust_f += wt * lift_pitch;
      thrust_m += (wt * ut) * g;
    }
  }
  // [S + gamma/2 M_beta] beta = gamma/2 (F - M_1 - M_lambda lambda0) + G, S the structural
  // diagonal (lambda_beta^2, lambda_beta^2 - 1, lambda_beta^2 - 1), G the gyroscopic harmonics
  // of 2 (p cos psi - q sin psi): (0, 2 p, -2 q).
  Eigen::Matrix3d k_flap = 0.5 * gamma * flap_m.rightCols<3>();
  k_flap.diagonal() += Eigen::Vector3d(lambda_beta2, lambda_beta2 - 1.0, lambda_beta2 - 1.0);
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(k_flap);
  const Eigen::Vector3d beta_a = lu.solve(0.5 * gamma * (flap_f - flap_m.col(0)) + Eigen::Vector3d(0, 2 * pb, -2 * qb));
  const Eigen::Vector3d beta_b = lu.solve(-0.5 * gamma * flap_m.col(1));
  const double ct_a = half_sigma_a * (thrust_f - thrust_m[0] - thrust_m.tail<3>().dot(beta_a));
  const double ct_b = half_sigma_a * (-thrust_m[1] - thrust_m.tail<3>().dot(beta_b));
  const double mu_in_plane = std::hypot(mu_x, mu_y);
  // The ground-effect factor's speed correction uses the hover-momentum estimate of the
  // through-flow: smooth in the inputs, and one Newton solve per call.
  const double through_flow_estimate = std::sqrt(std::max(std::abs(ct_a), 1e-8) / 2.0) - mu_z;
  const double k_ground = GroundEffectFactor(p, air.hub_height_m, mu_in_plane, through_flow_estimate);
  // Cheeseman-Bennett scale the induced velocity: lambda0 = k lambda_Glauert(C_T), i.e. y =
  // lambda0 / k solves Glauert's equation with C_T = ct_a + ct_b k y.
  const double lambda0 = k_ground * SolveGlauert(ct_a, k_ground * ct_b, mu_in_plane, mu_z);
  const Eigen::Vector3d beta = beta_a + lambda0 * beta_b;
  const double ct = ct_a + ct_b * lambda0;

  // Pass 2: hub forces and torque from the solved disc. Per span, in units of
  // 1/2 rho (Omega R)^2 c a0: lift l = theta U_T^2 - U_P U_T along (-beta e_r - e_z); in-plane
  // force along the motion f_t = -(l U_P / U_T + delta/a0 U_T |U_T|).
  const double drag_ratio = (p.delta0 + p.delta2 * ct * ct) / p.lift_slope;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double torque_coefficient = 0;
  for (const AzimuthPoint& az : Azimuths()) {
    const double c = az.c, s = az.s;
    const double b = beta[0] + beta[1] * c + beta[2] * s;
    const double b_dot = -beta[1] * s + beta[2] * c;
    const double theta_c = pitch.theta0 + pitch.theta1c * c + pitch.theta1s * s;
    for (const SpanPoint& sp : kSpan) {
      const double r = sp.r;
      const double ut = r + mu_x * s + mu_y * c;
      const double up = lambda0 - mu_z + r * b_dot - r * (pb * s + qb * c) + b * (mu_x * c - mu_y * s);
      const double theta = theta_c + r * p.twist_rad;
      const double lift = theta * ut * ut - up * ut;
      const double f_t = -(theta * ut * up - up * up + drag_ratio * ut * std::abs(ut));
      const double wt = sp.weight / kAzimuthPoints;
      force += wt * Eigen::Vector3d(lift * b * c + f_t * s, -lift * b * s + f_t * c, -lift);
      torque_coefficient -= wt * f_t * r;
    }
  }
  const Eigen::Vector3d f_shaft = half_sigma_a * dyn * force;

  MainRotorLoads out;
  out.beta0 = beta[0];
  out.beta1c = beta[1];
  out.beta1s = beta[2];
  out.inflow = lambda0;
  out.thrust = ct * dyn;
  // Induced torque is lambda0 C_T in the integral; kappa - 1 more of it stands for non-uniform
  // inflow and tip loss.
  const double cq = half_sigma_a * torque_coefficient + (p.induced_power_factor - 1.0) * lambda0 * ct;
  out.torque = cq * dyn * p.radius;

  // Spring moments of the flapped blades on the hub; the shaft torque's reaction on the
  // fuselage (anticlockwise rotor: nose right, +z); the hub forces about the CG.
  const double spring = 0.5 * p.blades * p.hub_stiffness;
  const Eigen::Vector3d tau_shaft(-spring * out.beta1s, -spring * out.beta1c, out.torque);
  out.f_body = r_shaft_to_body * f_shaft;
  out.tau_body = r_shaft_to_body * tau_shaft + p.p_hub_in_body.cross(out.f_body);
  return out;
}

}  // namespace heli::sim

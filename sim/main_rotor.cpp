// Main rotor: rigid centre-spring blades, blade element integrated numerically over the disc,
// multi-blade flapping dynamics, Pitt-Peters dynamic inflow. Valid from hover to about mu = 0.3
// (120 kt); no stall, compressibility or tip loss; blade weight and the hub's angular
// acceleration are left out of the flap equation (both below 1e-3 of its aerodynamic terms).
//
// Shaft axes: x forward, y right, z down along the shaft. Azimuth psi from the tail,
// anticlockwise seen from above (advancing side right); the blade's radial unit vector is
// (-cos psi, sin psi, 0), its direction of motion (sin psi, cos psi, 0). Velocities in units of
// Omega R, rates of Omega, radius r of R, psi as time (' = d/dpsi). With the hub velocity
// (mu_x, mu_y, mu_z), rates p, q and the blade's flapping beta(psi):
//   U_T = r + mu_x sin psi + mu_y cos psi
//   U_P = lambda(r, psi) - mu_z + r beta' - r (p sin psi + q cos psi) + beta (mu_x cos psi - mu_y sin psi)
// (U_P: air through the blade downward; the last term is the hub's in-plane velocity along the
// flapped blade's normal). Lift per span 1/2 rho (Omega R)^2 c a0 (theta U_T^2 - U_P U_T) along
// the flapped blade's normal (-beta e_r - e_z), tilted back by the inflow angle U_P/U_T; profile
// drag 1/2 rho (Omega R)^2 c delta U_T |U_T| against the motion. One blade's flap equation
// (aerodynamic lift, centrifugal stiffness, spring and the gyroscopic terms of p, q):
//   beta'' + lambda_beta^2 beta = gamma/2 Int_0^1 (theta U_T^2 - U_P U_T) r dr + 2 (p cos psi - q sin psi).
// With beta = beta0 + beta1c cos psi + beta1s sin psi, its averages with weights 1, 2 cos psi,
// 2 sin psi give the multi-blade equations
//   beta0''  + lambda_beta^2 beta0                       = M0
//   beta1c'' + 2 beta1s' + (lambda_beta^2 - 1) beta1c    = M1c + 2 p
//   beta1s'' - 2 beta1c' + (lambda_beta^2 - 1) beta1s    = M1s - 2 q
// with M the weighted averages of the aerodynamic term. Sign check in hover with
// lambda_beta = 1: beta1c = -theta1s + 16/gamma q - p, beta1s = theta1c + 16/gamma p + q.
//
// Inflow: lambda(r, psi) = k nu0 + r (nu1c cos psi + nu1s sin psi), Pitt and Peters's model
// M nu' + L^-1 nu = (C_T, C_Mc, C_Ms), with C_Mc, C_Ms the first moments of the thrust loading
// on cos psi and sin psi (positive: more lift toward the tail, toward the advancing side) and
// k Cheeseman and Bennett's ground effect on the uniform part. Steady and uniform, it is
// Glauert's momentum equation.
//
// U_P is linear in the coordinates z = (1, lambda0, nu1c, nu1s, beta, beta'), so the blade-element
// integrals are affine in them: the equilibrium solves the flapping as an affine function of
// the inflow (a 3x3 solve), and then a Newton iteration on the three inflow equations.
#include "sim/main_rotor.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

#include "core/rotation.h"

namespace heli::sim {
namespace {

// Azimuth points: a uniform N-point rule is exact for trigonometric polynomials of degree < N.
// The linear-lift integrands reach degree 5 (in-plane force: U_P^2 sin psi with U_P carrying
// beta mu cos psi); 8 points make the azimuth average exact with one degree to spare, at the
// lowest cost per evaluation (CVODE evaluates the rotor several times per 1 ms tick).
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
// Newton on the inflow equations: the step below which the inflow counts as converged
// (round-off is ~1e-17; 1e-14 keeps trim and central-difference linearization free of
// iteration noise), and the finite-difference step of its Jacobian (error ~ step^2).
constexpr double kInflowTol = 1e-14;
constexpr int kInflowMaxIterations = 50;
constexpr double kInflowJacobianStep = 1e-7;
// Keeps the momentum root's derivative finite at zero velocity through the disc (root >= 1e-8);
// shifts hover inflow (lambda ~ 0.05) by eps / (2 lambda^2) ~ 2e-14 relative.
constexpr double kInflowRegularization = 1e-16;
// Pitt-Peters's mass-flow parameter is held above this (it turns negative only deep in the
// vortex ring state, where momentum theory has no answer anyway).
constexpr double kMinMassFlow = 1e-3;
// Through-flow floor of the ground effect's speed correction (~1 m/s; hover inflow is 0.05).
constexpr double kGroundEffectMinThroughFlow = 0.005;
// Smoothing of |through-flow| in the wake skew angle (0.2 m/s; hover inflow is 0.05 = 11 m/s).
constexpr double kSkewThroughFlowFloor = 1e-3;
// Pitt-Peters's apparent masses of the uniform and first-harmonic inflow (Peters and HaQuang).
constexpr double kApparentMass0 = 8.0 / (3.0 * kPi);
constexpr double kApparentMass1 = 16.0 / (45.0 * kPi);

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

// The disc's motion in shaft axes, nondimensional, and the rotor's scales at this speed.
struct Disc {
  double mu_x{0}, mu_y{0}, mu_z{0};  ///< hub air velocity / Omega R
  double pb{0}, qb{0};               ///< shaft roll and pitch rate / Omega
  double mu{0};                      ///< in-plane advance ratio
  double omega{0};                   ///< rotor speed [rad/s]
  double dyn{0};                     ///< rho A (Omega R)^2 [N]
  double half_sigma_a{0};            ///< sigma a0 / 2
  double gamma{0};                   ///< Lock number
  double lambda_beta2{0};            ///< flap frequency ratio squared at this speed
  double k_ground{1};                ///< ground effect on the uniform inflow (set per inflow)
  Eigen::Matrix3d r_shaft_to_body{Eigen::Matrix3d::Identity()};
};

Disc MakeDisc(const MainRotorParams& p, const AirRelativeMotion& air, double rotor_speed) {
  Disc d;
  d.omega = rotor_speed;
  const double omega_r = rotor_speed * p.radius;
  d.dyn = air.air_density * kPi * p.radius * p.radius * omega_r * omega_r;
  d.half_sigma_a = 0.5 * p.Solidity() * p.lift_slope;
  d.gamma = p.LockNumber(air.air_density);
  d.lambda_beta2 = 1.0 + p.hub_stiffness / (p.flap_inertia * rotor_speed * rotor_speed);
  // Shaft axes: body axes pitched nose-down by the forward shaft tilt.
  d.r_shaft_to_body = Eigen::AngleAxisd(-Rad(p.shaft_tilt_deg), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d v_hub_body = air.v_air_body + air.omega_body.cross(p.p_hub_in_body);
  const Eigen::Vector3d mu_shaft = d.r_shaft_to_body.transpose() * v_hub_body / omega_r;
  const Eigen::Vector3d w_shaft =
      (p.shaft_axis_rates ? Eigen::Vector3d(d.r_shaft_to_body.transpose() * air.omega_body) : air.omega_body) /
      rotor_speed;
  d.mu_x = mu_shaft.x();
  d.mu_y = mu_shaft.y();
  d.mu_z = mu_shaft.z();
  d.pb = w_shaft.x();
  d.qb = w_shaft.y();
  d.mu = std::hypot(d.mu_x, d.mu_y);
  return d;
}

// Cheeseman and Bennett's image-rotor ground effect: the induced velocity at a given thrust is
// k times its value out of ground effect, k = 1 - (R / 4 z)^2 / (1 + (mu / lambda)^2).
double GroundEffectFactor(const MainRotorParams& p, double hub_height_m, double mu, double through_flow) {
  if (!p.ground_effect || !std::isfinite(hub_height_m)) return 1.0;
  const double z_over_r = std::max(hub_height_m / p.radius, p.ground_effect_min_height_ratio);
  const double image = 1.0 / (16.0 * z_over_r * z_over_r);  // (R / 4 z)^2
  // (mu / lambda)^2 with lambda^2 held above kGroundEffectMinThroughFlow^2: near zero thrust the
  // wake's skew has no meaning, and an unbounded ratio would make the inflow equation stiff.
  const double speed_ratio2 = mu * mu / (through_flow * through_flow + kGroundEffectMinThroughFlow * kGroundEffectMinThroughFlow);
  return 1.0 - image / (1.0 + speed_ratio2);
}

// The coordinates U_P is linear in; rates per psi.
enum Coordinate : int { kOne, kLambda0, kNu1c, kNu1s, kBeta0, kBeta1c, kBeta1s, kBeta0Rate, kBeta1cRate, kBeta1sRate };
constexpr int kCoordinates = 10;
using Coordinates = Eigen::Matrix<double, kCoordinates, 1>;

Coordinates MakeCoordinates(const Eigen::Vector3d& lambda, const Eigen::Vector3d& beta, const Eigen::Vector3d& beta_rate_psi) {
  Coordinates z;
  z << 1.0, lambda, beta, beta_rate_psi;
  return z;
}

// The blade-element lift integrals as affine functions of the coordinates: rows flap moment
// (weights r, 2 r cos psi, 2 r sin psi) and thrust (weight 1); Int w (theta U_T^2 - U_T U_P) =
// forcing - coupling z.
struct LiftIntegrals {
  Eigen::Vector4d forcing{Eigen::Vector4d::Zero()};
  Eigen::Matrix<double, 4, kCoordinates> coupling{Eigen::Matrix<double, 4, kCoordinates>::Zero()};
};

LiftIntegrals GatherLift(const MainRotorParams& p, const BladePitch& pitch, const Disc& d) {
  LiftIntegrals out;
  for (const AzimuthPoint& az : Azimuths()) {
    const double c = az.c, s = az.s;
    const double w_in_plane = d.mu_x * c - d.mu_y * s;  // hub velocity along -e_r
    const double theta_c = pitch.theta0 + pitch.theta1c * c + pitch.theta1s * s;
    for (const SpanPoint& sp : kSpan) {
      const double r = sp.r;
      const double ut = r + d.mu_x * s + d.mu_y * c;
      const double theta = theta_c + r * p.twist_rad;
      Eigen::Matrix<double, 1, kCoordinates> g;
      g << -d.mu_z - r * (d.pb * s + d.qb * c), 1.0, r * c, r * s, w_in_plane, -r * s + c * w_in_plane,
          r * c + s * w_in_plane, r, r * c, r * s;
      const double wt = sp.weight / kAzimuthPoints;
      const Eigen::Vector4d weights(r, 2.0 * c * r, 2.0 * s * r, 1.0);
      out.forcing += weights * (wt * theta * ut * ut);
      out.coupling += weights * (wt * ut) * g;
    }
  }
  return out;
}

// (C_T, C_Mc, C_Ms) from the lift integrals' rows: C_T = sigma a / 2 avg Int l, the moments
// sigma a / 2 avg Int l r (cos, sin) psi (half the flap rows' weights).
Eigen::Vector3d DiscLoading(const Disc& d, const Eigen::Vector4d& lift_rows) {
  return d.half_sigma_a * Eigen::Vector3d(lift_rows[3], 0.5 * lift_rows[1], 0.5 * lift_rows[2]);
}

// The inflow equations' right-hand side R = loading - L^-1 nu (Pitt-Peters, shaft axes). With
// the wake's skew only, the harmonics' target is Coleman's fore-aft gradient kappa nu0
// downstream, kappa = tan(chi / 2) (Pitt-Peters's quasi-steady solution without the disc's
// moments has 15 pi / 32 tan(chi / 2)); with uniform inflow their target is zero. Either way they
// relax to it as Pitt-Peters's along-wind harmonic does, R = V_m / L_22 (target - nu), with the
// uniform part Glauert's momentum balance, loading_T - 2 V_T nu0. Zero at equilibrium; the
// inflow's rate per psi is M^-1 R.
Eigen::Vector3d InflowBalance(const MainRotorParams& p, const Disc& d, const Eigen::Vector3d& loading,
                              const Eigen::Vector3d& nu) {
  const double through = nu[0] - d.mu_z;
  const double v_total = std::sqrt(d.mu * d.mu + through * through + kInflowRegularization);
  const double v_mass = std::max((d.mu * d.mu + through * (through + nu[0])) / v_total, kMinMassFlow);
  // Wake skew chi from the shaft, from a smoothed |through-flow| (no kink at zero through-flow,
  // where the wake's direction has no meaning anyway).
  const double through_abs = std::sqrt(through * through + kSkewThroughFlowFloor * kSkewThroughFlowFloor);
  const double skew_root = std::sqrt(d.mu * d.mu + through_abs * through_abs);
  const double cos_chi = through_abs / skew_root;
  const double tan_half_chi = d.mu / (skew_root + through_abs);  // sin chi / (1 + cos chi): 0 in hover
  const double l_22 = 4.0 / (1.0 + cos_chi);
  // Downstream is where the blade's position (-cos psi, sin psi) points along -(mu_x, mu_y):
  // wind axes to shaft axes turn the harmonics by (c, s).
  const double c = d.mu > 0.0 ? d.mu_x / d.mu : 1.0;
  const double s = d.mu > 0.0 ? -d.mu_y / d.mu : 0.0;
  if (!p.PittPeters()) {
    const double gradient = p.WakeSkew() ? tan_half_chi * nu[0] : 0.0;
    const double relax = v_mass / l_22;
    return {loading[0] - 2.0 * v_total * nu[0], relax * (c * gradient - nu[1]), relax * (s * gradient - nu[2])};
  }
  const double coupling = 15.0 * kPi / 64.0 * tan_half_chi;
  // L_hat in wind axes (azimuth from the downstream direction): the skewed wake couples the
  // uniform part with the gradient along the wind; the cross-wind gradient shrinks with skew.
  Eigen::Matrix3d l_hat;
  l_hat << 0.5, coupling, 0.0, coupling, l_22, 0.0, 0.0, 0.0, l_22 * cos_chi;
  Eigen::Matrix3d t = Eigen::Matrix3d::Identity();
  t.bottomRightCorner<2, 2>() << c, -s, s, c;
  l_hat = t * l_hat * t.transpose();
  // L = L_hat V^-1 with V = diag(V_T, V_m, V_m): L^-1 nu = V L_hat^-1 nu.
  const Eigen::Vector3d v(v_total, v_mass, v_mass);
  return loading - v.cwiseProduct(l_hat.partialPivLu().solve(nu));
}

// The flapping equations' structural, gyroscopic and Coriolis terms: beta'' = gamma/2 M + these.
Eigen::Vector3d FlapInertialTerms(const Disc& d, const Eigen::Vector3d& beta, const Eigen::Vector3d& beta_rate_psi) {
  return Eigen::Vector3d(-d.lambda_beta2 * beta[0],
                         -(d.lambda_beta2 - 1.0) * beta[1] - 2.0 * beta_rate_psi[2] + 2.0 * d.pb,
                         -(d.lambda_beta2 - 1.0) * beta[2] + 2.0 * beta_rate_psi[1] - 2.0 * d.qb);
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

void SetGroundEffect(const MainRotorParams& p, const AirRelativeMotion& air, double nu0, Disc& d) {
  d.k_ground = GroundEffectFactor(p, air.hub_height_m, d.mu, nu0 - d.mu_z);
}

}  // namespace

double HubHeight(const MainRotorParams& rotor, double cg_height_m, const Eigen::Quaterniond& q_body_to_ned) {
  return cg_height_m - (q_body_to_ned * rotor.p_hub_in_body).z();
}

double SolveInflow(double thrust_slope_term, double half_lift_solidity, double mu, double mu_z, double* ct_out) {
  // C_T = k (T - (lambda0 - mu_z) / 2): affine in lambda0.
  const double k = half_lift_solidity;
  const double l0 = SolveGlauert(k * (thrust_slope_term + 0.5 * mu_z), -0.5 * k, mu, mu_z);
  if (ct_out) *ct_out = k * (thrust_slope_term - 0.5 * (l0 - mu_z));
  return l0;
}

MainRotorLoads EvaluateMainRotor(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                                 const MainRotorState& state, double rotor_speed, MainRotorRates* rates) {
  Disc d = MakeDisc(p, air, rotor_speed);
  SetGroundEffect(p, air, state.inflow[0], d);
  const double lambda0 = d.k_ground * state.inflow[0];
  const double nu1c = state.inflow[1], nu1s = state.inflow[2];
  const Eigen::Vector3d& beta = state.beta;
  const Eigen::Vector3d beta_rate_psi = state.beta_rate / rotor_speed;

  // One pass over the disc. Per span, in units of 1/2 rho (Omega R)^2 c a0: lift
  // l = theta U_T^2 - U_P U_T along (-beta e_r - e_z); in-plane force along the motion
  // -(l U_P / U_T) - delta/a0 U_T |U_T|, the drag part gathered apart (delta needs C_T).
  Eigen::Vector4d lift_rows = Eigen::Vector4d::Zero();  // flap moments (r, 2 r cos, 2 r sin) and thrust
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d drag = Eigen::Vector3d::Zero();  // Int U_T |U_T| (sin, cos, r)
  double torque_lift = 0;
  for (const AzimuthPoint& az : Azimuths()) {
    const double c = az.c, s = az.s;
    const double b = beta[0] + beta[1] * c + beta[2] * s;
    const double b_dot = beta_rate_psi[0] + (beta_rate_psi[1] + beta[2]) * c + (beta_rate_psi[2] - beta[1]) * s;
    const double theta_c = pitch.theta0 + pitch.theta1c * c + pitch.theta1s * s;
    const double w_in_plane = d.mu_x * c - d.mu_y * s;
    for (const SpanPoint& sp : kSpan) {
      const double r = sp.r;
      const double ut = r + d.mu_x * s + d.mu_y * c;
      const double up = lambda0 + r * (nu1c * c + nu1s * s) - d.mu_z + r * b_dot - r * (d.pb * s + d.qb * c) +
                        b * w_in_plane;
      const double theta = theta_c + r * p.twist_rad;
      const double lift = theta * ut * ut - up * ut;
      const double f_t = -(theta * ut * up - up * up);
      const double wt = sp.weight / kAzimuthPoints;
      lift_rows += Eigen::Vector4d(r, 2.0 * c * r, 2.0 * s * r, 1.0) * (wt * lift);
      force += wt * Eigen::Vector3d(lift * b * c + f_t * s, -lift * b * s + f_t * c, -lift);
      torque_lift -= wt * f_t * r;
      drag += (wt * ut * std::abs(ut)) * Eigen::Vector3d(s, c, r);
    }
  }
  const Eigen::Vector3d loading = DiscLoading(d, lift_rows);
  const double ct = loading[0];
  const double drag_ratio = (p.delta0 + p.delta2 * ct * ct) / p.lift_slope;
  force.x() -= drag_ratio * drag[0];
  force.y() -= drag_ratio * drag[1];
  const Eigen::Vector3d f_shaft = d.half_sigma_a * d.dyn * force;

  MainRotorLoads out;
  out.beta0 = beta[0];
  out.beta1c = beta[1];
  out.beta1s = beta[2];
  out.inflow = lambda0;
  out.thrust = ct * d.dyn;
  // Induced torque is lambda0 C_T in the integral; kappa - 1 more of it stands for tip loss and
  // the inflow's radial shape beyond the first harmonic.
  const double cq = d.half_sigma_a * (torque_lift + drag_ratio * drag[2]) + (p.induced_power_factor - 1.0) * lambda0 * ct;
  out.torque = cq * d.dyn * p.radius;
  // Spring moments of the flapped blades on the hub; the shaft torque's reaction on the
  // fuselage (anticlockwise rotor: nose right, +z); the hub forces about the CG.
  const double spring = 0.5 * p.blades * p.hub_stiffness;
  const Eigen::Vector3d tau_shaft(-spring * out.beta1s, -spring * out.beta1c, out.torque);
  out.f_body = d.r_shaft_to_body * f_shaft;
  out.tau_body = d.r_shaft_to_body * tau_shaft + p.p_hub_in_body.cross(out.f_body);

  if (rates) {
    const double w = rotor_speed;
    const Eigen::Vector3d flap_accel_psi =
        0.5 * d.gamma * lift_rows.head<3>() + FlapInertialTerms(d, beta, beta_rate_psi);
    const Eigen::Vector3d balance = InflowBalance(p, d, loading, state.inflow);
    rates->beta = state.beta_rate;
    rates->beta_rate = w * w * flap_accel_psi;
    rates->inflow = w * Eigen::Vector3d(balance[0] / kApparentMass0, balance[1] / kApparentMass1,
                                        balance[2] / kApparentMass1);
  }
  return out;
}

MainRotorState QuasiSteadyMainRotor(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                                    double rotor_speed) {
  Disc d = MakeDisc(p, air, rotor_speed);
  const LiftIntegrals lift = GatherLift(p, pitch, d);
  // Steady flapping: (S + gamma/2 C_beta) beta = gamma/2 (F - C_1 - C_lambda lambda) + G, so
  // beta = beta_a + beta_b lambda with lambda = (lambda0, nu1c, nu1s).
  const auto flap = lift.coupling.topRows<3>();
  Eigen::Matrix3d k_flap = 0.5 * d.gamma * flap.middleCols<3>(kBeta0);
  k_flap.diagonal() += Eigen::Vector3d(d.lambda_beta2, d.lambda_beta2 - 1.0, d.lambda_beta2 - 1.0);
  const Eigen::PartialPivLU<Eigen::Matrix3d> lu(k_flap);
  const Eigen::Vector3d gyro(0.0, 2.0 * d.pb, -2.0 * d.qb);
  const Eigen::Vector3d beta_a = lu.solve(0.5 * d.gamma * (lift.forcing.head<3>() - flap.col(kOne)) + gyro);
  const Eigen::Matrix3d beta_b = lu.solve(-0.5 * d.gamma * flap.middleCols<3>(kLambda0));
  // The loading, affine in lambda through the flapping as well.
  const auto rows_at = [&](const Eigen::Vector3d& lambda) -> Eigen::Vector4d {
    const Coordinates z = MakeCoordinates(lambda, beta_a + beta_b * lambda, Eigen::Vector3d::Zero());
    return lift.forcing - lift.coupling * z;
  };
  const auto balance = [&](const Eigen::Vector3d& nu) -> Eigen::Vector3d {
    Disc dk = d;
    SetGroundEffect(p, air, nu[0], dk);
    return InflowBalance(p, dk, DiscLoading(dk, rows_at({dk.k_ground * nu[0], nu[1], nu[2]})), nu);
  };
  // Start from the uniform momentum value out of ground effect, then Newton.
  const Eigen::Vector4d rows_0 = rows_at(Eigen::Vector3d::Zero());
  const Eigen::Vector4d rows_1 = rows_at(Eigen::Vector3d::UnitX());
  Eigen::Vector3d nu(SolveGlauert(d.half_sigma_a * rows_0[3], d.half_sigma_a * (rows_1[3] - rows_0[3]), d.mu, d.mu_z),
                     0.0, 0.0);
  for (int i = 0; i < kInflowMaxIterations; ++i) {
    const Eigen::Vector3d r = balance(nu);
    Eigen::Matrix3d jacobian;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      step[j] = kInflowJacobianStep;
      jacobian.col(j) = (balance(nu + step) - balance(nu - step)) / (2.0 * kInflowJacobianStep);
    }
    const Eigen::Vector3d delta = jacobian.partialPivLu().solve(r);
    nu -= delta;
    if (delta.cwiseAbs().maxCoeff() < kInflowTol) break;
  }
  SetGroundEffect(p, air, nu[0], d);
  MainRotorState state;
  state.inflow = nu;
  state.beta = beta_a + beta_b * Eigen::Vector3d(d.k_ground * nu[0], nu[1], nu[2]);
  return state;
}

MainRotorLoads ComputeMainRotor(const MainRotorParams& p, const BladePitch& pitch, const AirRelativeMotion& air) {
  return EvaluateMainRotor(p, pitch, air, QuasiSteadyMainRotor(p, pitch, air, p.omega), p.omega);
}

}  // namespace heli::sim

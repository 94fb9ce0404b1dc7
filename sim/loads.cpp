#include "sim/loads.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/rotation.h"

namespace heli::sim {

BladePitch MixControls(const MixingParams& m, const Eigen::Vector4d& servo) {
  BladePitch b;
  b.theta0 = Rad(m.collective_centre_deg + m.collective_half_range_deg * servo[0]);
  // Forward stick tilts the disc forward: theta_1s is minus the forward tilt.
  b.theta1s = -Rad(m.lon_centre_deg + m.lon_half_range_deg * servo[1]);
  // Right stick tilts the disc right: theta_1c is minus the right tilt.
  b.theta1c = -Rad(m.lat_centre_deg + m.lat_half_range_deg * servo[2]);
  // Right pedal (nose right) lowers the tail-rotor thrust that pushes the tail right.
  b.theta0_tail = Rad(m.pedal_centre_deg - m.pedal_half_range_deg * servo[3]);
  return b;
}

double SolveInflow(double thrust_slope_term, double half_lift_solidity, double mu, double mu_z,
                   double* ct_out) {
  // C_T = k (T - (lambda0 - mu_z) / 2), lambda0 = C_T / (2 sqrt(mu^2 + (lambda0 - mu_z)^2)).
  // Newton on f(lambda0) = 2 lambda0 sqrt(...) - C_T(lambda0), from the hover solution.
  const double k = half_lift_solidity;
  auto ct_of = [&](double l0) { return k * (thrust_slope_term - 0.5 * (l0 - mu_z)); };
  double l0 = std::sqrt(std::max(std::abs(ct_of(0.0)), 1e-8) / 2.0);
  for (int i = 0; i < 50; ++i) {
    const double lam = l0 - mu_z;
    const double root = std::sqrt(mu * mu + lam * lam + 1e-12);
    const double f = 2.0 * l0 * root - ct_of(l0);
    const double df = 2.0 * root + 2.0 * l0 * lam / root + 0.5 * k;
    const double step = f / df;
    l0 -= step;
    if (std::abs(step) < 1e-12) break;
  }
  if (ct_out) *ct_out = ct_of(l0);
  return l0;
}

MainRotorLoads ComputeMainRotor(const MainRotorParams& p, const BladePitch& pitch,
                                const AirRelativeMotion& air) {
  const double omega_r = p.omega * p.radius;
  const double area = kPi * p.radius * p.radius;
  const double dyn = air.air_density * area * omega_r * omega_r;  // rho A (Omega R)^2
  const double solidity = p.Solidity();
  const double k = 0.5 * p.lift_slope * solidity;

  // Shaft axes: body axes pitched nose-down by the forward shaft tilt.
  const Eigen::Matrix3d r_shaft_to_body =
      Eigen::AngleAxisd(-Rad(p.shaft_tilt_deg), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d v_hub_body = air.v_air_body + air.omega_body.cross(p.p_hub_in_body);
  const Eigen::Vector3d v_hub_shaft = r_shaft_to_body.transpose() * v_hub_body;
  const Eigen::Vector3d omega_shaft = r_shaft_to_body.transpose() * air.omega_body;

  const double mu = std::hypot(v_hub_shaft.x(), v_hub_shaft.y()) / omega_r;
  const double mu_z = v_hub_shaft.z() / omega_r;  // down through the disc
  const double mu2 = mu * mu;
  const double thrust_term = pitch.theta0 * (1.0 / 3.0 + 0.5 * mu2) + p.twist_rad * 0.25 * (1.0 + mu2);
  double ct = 0;
  const double lambda0 = SolveInflow(thrust_term, k, mu, mu_z, &ct);
  const double lambda = lambda0 - mu_z;  // total through-flow, down positive

  // Flapping, harmonic balance of the centre-spring blade in hover form:
  //   s b1c + g b1s = g (theta1c + q) + 2 p,   -g b1c + s b1s = g (theta1s + p) - 2 q
  // with s = lambda_beta^2 - 1, g = gamma / 8, rates normalized by Omega.
  const double s = p.FlapFrequencyRatioSquared() - 1.0;
  const double g = p.LockNumber(air.air_density) / 8.0;
  const double pb = omega_shaft.x() / p.omega;
  const double qb = omega_shaft.y() / p.omega;
  Eigen::Matrix2d a;
  a << s, g, -g, s;
  const Eigen::Vector2d rhs(g * (pitch.theta1c + qb) + 2.0 * pb, g * (pitch.theta1s + pb) - 2.0 * qb);
  const Eigen::Vector2d beta = a.partialPivLu().solve(rhs);

  MainRotorLoads out;
  out.beta1c = beta[0];
  out.beta1s = beta[1];
  out.beta0 = g * (pitch.theta0 + 0.8 * p.twist_rad - 4.0 / 3.0 * lambda) / (s + 1.0);
  out.inflow = lambda0;
  out.thrust = ct * dyn;
  const double delta = p.delta0 + p.delta2 * ct * ct;
  const double cq = p.induced_power_factor * lambda * ct + solidity * delta / 8.0 * (1.0 + 4.65 * mu2);
  out.torque = cq * dyn * p.radius;

  // Thrust along the disc normal (up); spring moments of the flapped blades on the hub; the
  // shaft torque's reaction on the fuselage (anticlockwise rotor: nose right, +z).
  const Eigen::Vector3d normal_shaft = Eigen::Vector3d(out.beta1c, -out.beta1s, -1.0).normalized();
  const Eigen::Vector3d f_shaft = out.thrust * normal_shaft;
  const double spring = 0.5 * p.blades * p.hub_stiffness;
  const Eigen::Vector3d tau_shaft(-spring * out.beta1s, -spring * out.beta1c, out.torque);
  out.f_body = r_shaft_to_body * f_shaft;
  out.tau_body = r_shaft_to_body * tau_shaft + p.p_hub_in_body.cross(out.f_body);
  return out;
}

double ComputeTailThrust(const TailRotorParams& p, double theta0_tail, const AirRelativeMotion& air) {
  const double omega_r = p.omega * p.radius;
  const double area = kPi * p.radius * p.radius;
  const Eigen::Vector3d v_hub = air.v_air_body + air.omega_body.cross(p.p_hub_in_body);
  const double mu = std::hypot(v_hub.x(), v_hub.z()) / omega_r;
  // Moving along the thrust (+y) is the tail rotor's climb: mu_z is minus that.
  const double mu_z = -v_hub.y() / omega_r;
  const double thrust_term = theta0_tail * (1.0 / 3.0 + 0.5 * mu * mu);
  double ct = 0;
  SolveInflow(thrust_term, 0.5 * p.lift_slope * p.Solidity(), mu, mu_z, &ct);
  return ct * air.air_density * area * omega_r * omega_r;
}

Loads ComputeLoads(const PlantParams& p, const Eigen::Vector4d& servo, const AirRelativeMotion& air) {
  return ComputeLoads(p, MixControls(p.mixing, servo), air);
}

Loads ComputeLoads(const PlantParams& p, const BladePitch& pitch, const AirRelativeMotion& air) {
  Loads loads;
  loads.main_rotor = ComputeMainRotor(p.main_rotor, pitch, air);
  loads.tail_thrust = ComputeTailThrust(p.tail_rotor, pitch.theta0_tail, air);

  const Eigen::Vector3d f_tail(0.0, loads.tail_thrust, 0.0);
  const Eigen::Vector3d& v = air.v_air_body;
  const Eigen::Vector3d f_fuselage =
      -0.5 * air.air_density * v.norm() * p.fuselage.drag_area_m2.cwiseProduct(v);

  loads.f_body = loads.main_rotor.f_body + f_tail + f_fuselage;
  loads.tau_body = loads.main_rotor.tau_body + p.tail_rotor.p_hub_in_body.cross(f_tail);
  return loads;
}

}  // namespace heli::sim

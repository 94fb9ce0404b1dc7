#include "sim/airframe.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "sim/loads.h"

namespace heli::sim {
namespace {

// Below this airspeed the flow angles carry no information (and atan2 none either).
constexpr double kMinSpeedForAngles = 1e-6;  // [m/s]

double Cubic(const std::vector<double>& c, double x) { return c[0] + x * (c[1] + x * (c[2] + x * c[3])); }

// 0 at or below 0, 1 at or above 1, C1-smooth between: keeps trim and linearization smooth.
double Smoothstep(double x) {
  const double t = std::clamp(x, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Force of one surface. Attached: C_L = clamp(a (flow angle + incidence)), perpendicular to
// the local flow. Past stall: a flat plate's normal force C_N90 sin(angle of the plate), along
// the plate's normal. `along` is the velocity component along the body x axis, `across` the
// one along the lift's negative direction; returns (x, lift-direction) force.
Eigen::Vector2d SurfaceForce(const LiftingSurfaceParams& s, double density, double along, double across) {
  const double speed = std::hypot(along, across);
  if (speed < kMinSpeedForAngles) return Eigen::Vector2d::Zero();
  // Flow from behind (backward flight) sees the surface reversed: the angle stays in +-90 deg.
  const double incidence = Rad(s.incidence_deg);
  const double angle = std::atan2(across * (along < 0 ? -1.0 : 1.0), std::abs(along)) + incidence;
  const double cl = std::clamp(s.lift_slope * angle, -s.max_lift_coefficient, s.max_lift_coefficient);
  // 1/2 rho V^2 S C_L along the unit vector (across, along)/V perpendicular to the flow.
  const Eigen::Vector2d lift = 0.5 * density * speed * s.area_m2 * cl * Eigen::Vector2d(across, along);
  const double stalled = Smoothstep((std::abs(angle) - Rad(s.post_stall_start_deg)) /
                                    Rad(s.post_stall_end_deg - s.post_stall_start_deg));
  if (stalled == 0.0) return lift;
  // The plate's normal (x, lift) = (-sin i, cos i); the air's velocity relative to the surface
  // is (-along, across), its normal component along sin i + across cos i = V sin(angle of the plate).
  const Eigen::Vector2d normal(-std::sin(incidence), std::cos(incidence));
  const double v_normal = along * std::sin(incidence) + across * std::cos(incidence);
  const Eigen::Vector2d plate = 0.5 * density * speed * v_normal * s.area_m2 * s.normal_force_coefficient * normal;
  return (1.0 - stalled) * lift + stalled * plate;
}

// Equivalent flat-plate drag per body axis in the flow velocity v (body axes).
Eigen::Vector3d FlatPlateForce(const FuselageParams& p, const Eigen::Vector3d& v, double density) {
  return -0.5 * density * v.norm() * p.drag_area_m2.cwiseProduct(v);
}

}  // namespace

RotorWake BuildRotorWake(const MainRotorParams& rotor, const RotorWakeParams& params, const AirRelativeMotion& air,
                         double lambda0) {
  return BuildRotorWake(rotor, params, air, lambda0, rotor.omega);
}

RotorWake BuildRotorWake(const MainRotorParams& rotor, const RotorWakeParams& params, const AirRelativeMotion& air,
                         double lambda0, double rotor_speed) {
  RotorWake wake;
  wake.radius_m = rotor.radius;
  wake.edge_width_m = params.edge_width_ratio * rotor.radius;
  wake.p_hub_in_body = rotor.p_hub_in_body;
  // Shaft axes: body axes pitched nose-down by the forward shaft tilt (sim/main_rotor.cpp).
  wake.r_shaft_to_body = Eigen::AngleAxisd(-Rad(rotor.shaft_tilt_deg), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double omega_r = rotor_speed * rotor.radius;
  const Eigen::Vector3d v_hub_body = air.v_air_body + air.omega_body.cross(rotor.p_hub_in_body);
  const Eigen::Vector3d mu_shaft = wake.r_shaft_to_body.transpose() * v_hub_body / omega_r;
  // The wake leaves the disc with the air's velocity relative to the hub plus the induced
  // velocity: (-mu_x, -mu_y, lambda0 - mu_z) in shaft axes, units of Omega R.
  const double mu = mu_shaft.head<2>().norm();
  const double lambda_total = lambda0 - mu_shaft.z();
  wake.skew_rad = std::atan2(mu, lambda_total);
  if (mu > 0.0) wake.downstream_dir_shaft_xy = -mu_shaft.head<2>() / mu;
  // No wake below the disc when it is switched off, the rotor pushes no air down, or the air
  // goes up through the disc (steep descent: momentum theory does not hold there anyway).
  if (params.enabled && lambda0 > 0.0 && lambda_total > 0.0) {
    const double fade = Smoothstep((mu - params.fade_start_advance_ratio) /
                                   (params.fade_end_advance_ratio - params.fade_start_advance_ratio));
    wake.induced_velocity_mps = (1.0 - fade) * lambda0 * omega_r;
  }
  return wake;
}

double WakeImmersion(const RotorWake& wake, const Eigen::Vector3d& p_in_body) {
  const Eigen::Vector3d p_shaft = wake.r_shaft_to_body.transpose() * (p_in_body - wake.p_hub_in_body);
  const double depth = p_shaft.z();
  if (depth <= 0.0 || wake.skew_rad >= 0.5 * kPi) return 0.0;
  // The wake's axis at this depth: the hub axis displaced downstream by depth tan(chi).
  const Eigen::Vector2d centre = depth * std::tan(wake.skew_rad) * wake.downstream_dir_shaft_xy;
  const double distance = (p_shaft.head<2>() - centre).norm();
  const double inner = wake.radius_m - 0.5 * wake.edge_width_m;
  if (wake.edge_width_m <= 0.0) return distance < wake.radius_m ? 1.0 : 0.0;
  return 1.0 - Smoothstep((distance - inner) / wake.edge_width_m);
}

Eigen::Vector3d WashVelocityBody(const RotorWake& wake, const Eigen::Vector3d& p_in_body, double factor) {
  if (wake.induced_velocity_mps == 0.0 || factor == 0.0) return Eigen::Vector3d::Zero();
  const double wash = factor * wake.induced_velocity_mps * WakeImmersion(wake, p_in_body);
  return wake.r_shaft_to_body * Eigen::Vector3d(0.0, 0.0, wash);
}

double FuselagePolynomialWeight(const FuselageParams& p, double airspeed, double alpha, double beta) {
  const double w_speed = Smoothstep((airspeed - p.blend_start_mps) / (p.blend_end_mps - p.blend_start_mps));
  const double max_angle = Rad(p.max_angle_deg), fade = Rad(p.angle_fade_deg);
  const double w_alpha = 1.0 - Smoothstep((std::abs(alpha) - max_angle) / fade);
  const double w_beta = 1.0 - Smoothstep((std::abs(beta) - max_angle) / fade);
  return w_speed * w_alpha * w_beta;
}

double FuselageImmersedFraction(const FuselageParams& p, const RotorWake& wake) {
  double fraction = 0.0;
  for (const WashStation& station : p.wash_stations) fraction += station.area_fraction * WakeImmersion(wake, station.p_in_body);
  return fraction;
}

namespace {

// The fuselage's loads at its reference point: the force, and the polynomials' moments about it.
AirframeLoads FuselageLoadsAtReference(const FuselageParams& p, const AirRelativeMotion& air, const RotorWake& wake) {
  const Eigen::Vector3d& v = air.v_air_body;
  AirframeLoads flat;
  flat.f_body = FlatPlateForce(p, v, air.air_density);
  const double immersed = (wake.induced_velocity_mps == 0.0 || p.wash_factor == 0.0) ? 0.0 : FuselageImmersedFraction(p, wake);
  if (immersed > 0.0) {
    // The immersed part of the plan area moves through air that itself moves down the shaft at
    // the wash (the wake's full value: the stations' edges enter through the fraction).
    const Eigen::Vector3d v_wash_body =
        wake.r_shaft_to_body * Eigen::Vector3d(0.0, 0.0, p.wash_factor * wake.induced_velocity_mps);
    flat.f_body = immersed * FlatPlateForce(p, v - v_wash_body, air.air_density) + (1.0 - immersed) * flat.f_body;
  }
  // The polynomials are the isolated fuselage's in the free stream: the body's own airspeed and
  // flow angles, no wash (they take over above blend_end_mps, where the skewed wake has left
  // most of the cabin and the wash no longer sets a uniform incidence over the body).
  const double speed = v.norm();
  if (speed < kMinSpeedForAngles) return flat;
  const double alpha = std::atan2(v.z(), v.x());
  const double beta = std::asin(std::clamp(v.y() / speed, -1.0, 1.0));
  const double weight = FuselagePolynomialWeight(p, speed, alpha, beta);
  if (weight == 0.0) return flat;
  const double max_angle = Rad(p.max_angle_deg);
  const double a = std::clamp(alpha, -max_angle, max_angle);
  const double b = std::clamp(beta, -max_angle, max_angle);
  const double scale = (air.air_density * speed * speed) / (p.reference_density * p.reference_speed_mps * p.reference_speed_mps);
  AirframeLoads poly;
  poly.f_body = scale * Eigen::Vector3d(Cubic(p.x_coefficients, a), Cubic(p.y_coefficients, b), Cubic(p.z_coefficients, a));
  poly.tau_body = p.moment_factor * scale * Eigen::Vector3d(0.0, Cubic(p.m_coefficients, a), Cubic(p.n_coefficients, b));
  AirframeLoads out;
  out.f_body = (1.0 - weight) * flat.f_body + weight * poly.f_body;
  out.tau_body = weight * poly.tau_body;
  return out;
}

}  // namespace

AirframeLoads ComputeFuselage(const FuselageParams& p, const AirRelativeMotion& air, const RotorWake& wake) {
  AirframeLoads out = FuselageLoadsAtReference(p, air, wake);
  out.tau_body += p.p_reference_in_body.cross(out.f_body);  // moved to the CG
  return out;
}

AirframeLoads ComputeTailplane(const EmpennageParams& p, const AirRelativeMotion& air, const RotorWake& wake) {
  // Lift up (-z) for flow from below (w > 0); in (x, -z): (w, u) scaled. The wash moves the
  // local air down: the surface's velocity relative to it has w reduced.
  const LiftingSurfaceParams& s = p.horizontal;
  const Eigen::Vector3d v = air.v_air_body + air.omega_body.cross(s.p_in_body) -
                            WashVelocityBody(wake, s.p_in_body, p.tailplane_wash_factor);
  const Eigen::Vector2d f = SurfaceForce(s, air.air_density, v.x(), v.z());
  AirframeLoads out;
  out.f_body = Eigen::Vector3d(f[0], 0.0, -f[1]);
  out.tau_body = s.p_in_body.cross(out.f_body);
  return out;
}

AirframeLoads ComputeFin(const EmpennageParams& p, const AirRelativeMotion& air) {
  // Lift toward +y for flow from the left (v < 0); in (x, +y): (-v, u) scaled. Out of the wake
  // (above the boom, aft of the disc): no wash.
  const LiftingSurfaceParams& s = p.vertical;
  const Eigen::Vector3d v = air.v_air_body + air.omega_body.cross(s.p_in_body);
  const Eigen::Vector2d f = SurfaceForce(s, air.air_density, v.x(), -v.y());
  AirframeLoads out;
  out.f_body = Eigen::Vector3d(f[0], f[1], 0.0);
  out.tau_body = s.p_in_body.cross(out.f_body);
  return out;
}

AirframeLoads ComputeEmpennage(const EmpennageParams& p, const AirRelativeMotion& air, const RotorWake& wake) {
  const AirframeLoads tailplane = ComputeTailplane(p, air, wake);
  const AirframeLoads fin = ComputeFin(p, air);
  return {tailplane.f_body + fin.f_body, tailplane.tau_body + fin.tau_body};
}

}  // namespace heli::sim

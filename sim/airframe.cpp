#include "sim/airframe.h"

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

// Lift of one surface: C_L = clamp(a (flow angle + incidence)), force perpendicular to the
// local flow in the surface's plane. `along` is the velocity component along the chord (x),
// `across` the one along the lift's negative direction; returns (x, lift-direction) force.
Eigen::Vector2d SurfaceForce(const LiftingSurfaceParams& s, double density, double along, double across) {
  const double speed = std::hypot(along, across);
  if (speed < kMinSpeedForAngles) return Eigen::Vector2d::Zero();
  // Flow from behind (backward flight) sees the surface reversed: the angle stays in +-90 deg.
  const double angle = std::atan2(across * (along < 0 ? -1.0 : 1.0), std::abs(along)) + Rad(s.incidence_deg);
  const double cl = std::clamp(s.lift_slope * angle, -s.max_lift_coefficient, s.max_lift_coefficient);
  // 1/2 rho V^2 S C_L along the unit vector (across, along)/V perpendicular to the flow.
  return 0.5 * density * speed * s.area_m2 * cl * Eigen::Vector2d(across, along);
}

}  // namespace

double FuselagePolynomialWeight(const FuselageParams& p, double airspeed, double alpha, double beta) {
  const double w_speed = Smoothstep((airspeed - p.blend_start_mps) / (p.blend_end_mps - p.blend_start_mps));
  const double max_angle = Rad(p.max_angle_deg), fade = Rad(p.angle_fade_deg);
  const double w_alpha = 1.0 - Smoothstep((std::abs(alpha) - max_angle) / fade);
  const double w_beta = 1.0 - Smoothstep((std::abs(beta) - max_angle) / fade);
  return w_speed * w_alpha * w_beta;
}

AirframeLoads ComputeFuselage(const FuselageParams& p, const AirRelativeMotion& air) {
  const Eigen::Vector3d& v = air.v_air_body;
  const double speed = v.norm();
  AirframeLoads flat;
  flat.f_body = -0.5 * air.air_density * speed * p.drag_area_m2.cwiseProduct(v);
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
  poly.tau_body = scale * Eigen::Vector3d(0.0, Cubic(p.m_coefficients, a), Cubic(p.n_coefficients, b));
  AirframeLoads out;
  out.f_body = (1.0 - weight) * flat.f_body + weight * poly.f_body;
  out.tau_body = weight * poly.tau_body;
  return out;
}

AirframeLoads ComputeEmpennage(const EmpennageParams& p, const AirRelativeMotion& air) {
  AirframeLoads out;
  {
    // Tailplane: lift up (-z) for flow from below (w > 0); in (x, -z): (w, u) scaled.
    const LiftingSurfaceParams& s = p.horizontal;
    const Eigen::Vector3d v = air.v_air_body + air.omega_body.cross(s.p_in_body);
    const Eigen::Vector2d f = SurfaceForce(s, air.air_density, v.x(), v.z());
    const Eigen::Vector3d force(f[0], 0.0, -f[1]);
    out.f_body += force;
    out.tau_body += s.p_in_body.cross(force);
  }
  {
    // Fin: lift toward +y for flow from the left (v < 0); in (x, +y): (-v, u) scaled.
    const LiftingSurfaceParams& s = p.vertical;
    const Eigen::Vector3d v = air.v_air_body + air.omega_body.cross(s.p_in_body);
    const Eigen::Vector2d f = SurfaceForce(s, air.air_density, v.x(), -v.y());
    const Eigen::Vector3d force(f[0], f[1], 0.0);
    out.f_body += force;
    out.tau_body += s.p_in_body.cross(force);
  }
  return out;
}

}  // namespace heli::sim

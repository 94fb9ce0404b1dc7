#include "sim/loads.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/rotation.h"
#include "sim/airframe.h"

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

TailRotorLoads ComputeTailRotor(const TailRotorParams& p, double theta0_tail, const AirRelativeMotion& air,
                                double rotor_speed) {
  const double omega_r = rotor_speed * p.radius;
  const double area = kPi * p.radius * p.radius;
  const Eigen::Vector3d v_hub = air.v_air_body + air.omega_body.cross(p.p_hub_in_body);
  const double mu = std::hypot(v_hub.x(), v_hub.z()) / omega_r;
  // Moving along the thrust (+y) is the tail rotor's climb: mu_z is minus that.
  const double mu_z = -v_hub.y() / omega_r;
  const double thrust_term = theta0_tail * (1.0 / 3.0 + 0.5 * mu * mu);
  double ct = 0;
  const double lambda0 = SolveInflow(thrust_term, 0.5 * p.lift_slope * p.Solidity(), mu, mu_z, &ct);
  // Energy: induced and climb power (lambda0 - mu_z) C_T plus the profile power
  // sigma delta / 8 (1 + 3 mu^2) (the main rotor's closed forms, uniform inflow).
  const double delta = p.delta0 + p.delta2 * ct * ct;
  const double cq = (lambda0 - mu_z) * ct + p.Solidity() * delta / 8.0 * (1.0 + 3.0 * mu * mu);
  const double dyn = air.air_density * area * omega_r * omega_r;
  return {ct * dyn, cq * dyn * p.radius};
}

Loads ComputeLoads(const PlantParams& p, const Eigen::Vector4d& servo, const AirRelativeMotion& air) {
  return ComputeLoads(p, MixControls(p.mixing, servo), air);
}

Loads ComputeLoads(const PlantParams& p, const BladePitch& pitch, const AirRelativeMotion& air) {
  const double omega = p.main_rotor.omega;
  return ComputeLoads(p, pitch, air, QuasiSteadyMainRotor(p.main_rotor, pitch, air, omega), omega);
}

Loads ComputeLoads(const PlantParams& p, const BladePitch& pitch, const AirRelativeMotion& air,
                   const MainRotorState& rotor, double main_rotor_speed) {
  Loads loads;
  loads.main_rotor = EvaluateMainRotor(p.main_rotor, pitch, air, rotor, main_rotor_speed);
  loads.tail_rotor_speed = p.tail_rotor.omega * main_rotor_speed / p.main_rotor.omega;  // geared
  const TailRotorLoads tail = ComputeTailRotor(p.tail_rotor, pitch.theta0_tail, air, loads.tail_rotor_speed);
  loads.tail_thrust = tail.thrust;
  loads.tail_torque = tail.torque;

  const Eigen::Vector3d f_tail(0.0, loads.tail_thrust, 0.0);
  const RotorWake wake = BuildRotorWake(p.main_rotor, p.rotor_wake, air, loads.main_rotor.inflow, main_rotor_speed);
  auto& parts = loads.parts;
  parts[static_cast<int>(Part::kMainRotor)] = {loads.main_rotor.f_body, loads.main_rotor.tau_body};
  parts[static_cast<int>(Part::kTailRotor)] = {f_tail, p.tail_rotor.p_hub_in_body.cross(f_tail)};
  parts[static_cast<int>(Part::kFuselage)] = ComputeFuselage(p.fuselage, air, wake);
  parts[static_cast<int>(Part::kTailplane)] = ComputeTailplane(p.empennage, air, wake);
  parts[static_cast<int>(Part::kFin)] = ComputeFin(p.empennage, air);
  for (const AirframeLoads& part : parts) {
    loads.f_body += part.f_body;
    loads.tau_body += part.tau_body;
  }
  return loads;
}

}  // namespace heli::sim

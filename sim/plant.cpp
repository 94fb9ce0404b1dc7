#include "sim/plant.h"

#include <ode/ode.h>

#include <cmath>
#include <sstream>

#include "core/config.h"
#include "core/rotation.h"
#include "sim/atmosphere.h"
#include "sim/rigid_body.h"

namespace heli::sim {

std::vector<std::string> InitialCondition::Validate() const {
  config::Problems p;
  p.Require(on_ground || (altitude_m >= 2 && altitude_m <= 500), "altitude_m", "must be in 2..500 m (hover)");
  p.Require(std::abs(heading_deg) <= 360, "heading_deg", "must be within +-360 deg");
  p.Require(std::isfinite(north_m), "north_m", "must be finite");
  p.Require(std::isfinite(east_m), "east_m", "must be finite");
  return p.Take();
}

struct Plant::Body {
  std::unique_ptr<RigidBody> rigid;
  std::unique_ptr<SkidContact> skids;
  ~Body() { skids.reset(); }  // its space and joints before the world
};

Plant::Plant(const PlantParams& params, const InitialCondition& initial, TimeUs dt_us, std::uint64_t seed)
    : params_(ReferredToCg(params)), dt_us_(dt_us), body_(std::make_unique<Body>()),
      wind_(params.environment.wind_ned, params.environment.turbulence, params.environment.gusts, seed) {
  const double rho = IsaDensity(params_.environment.ground_elevation_m + initial.altitude_m);
  // In the steady wind over the ground, in the ground effect of that height.
  trim_ = TrimHoverInWind(params_, rho, params_.environment.wind_ned, Rad(initial.heading_deg), initial.altitude_m);
  on_ground_start_ = initial.on_ground;

  const double height = initial.on_ground ? params_.skids.StandingCgHeight() : initial.altitude_m;
  const Euler321 attitude = initial.on_ground ? Euler321{Rad(initial.heading_deg), 0.0, 0.0}
                                              : Euler321{Rad(initial.heading_deg), trim_.theta, trim_.phi};
  BodyKinematics start_state;
  start_state.q_body_to_ned = QuatFromEuler321(attitude);
  // The initial position is the airframe's reference point's (where the configuration's
  // positions are given from); the body is the CG, mass.cg_offset_m from it. Standing, the
  // height is the CG's already (the skids are referred to it).
  const Eigen::Vector3d cg_from_reference_ned = start_state.q_body_to_ned * params.mass.cg_offset_m;
  start_state.p_ned = Eigen::Vector3d(initial.north_m, initial.east_m, -height) +
                      Eigen::Vector3d(cg_from_reference_ned.x(), cg_from_reference_ned.y(),
                                      initial.on_ground ? 0.0 : cg_from_reference_ned.z());
  body_->rigid = std::make_unique<RigidBody>(params_.mass, params_.environment.gravity, start_state);
  body_->skids = std::make_unique<SkidContact>(params_.skids, body_->rigid->world(), body_->rigid->body(),
                                               params_.mass.mass);
  truth_.t_us = 0;
  ReadKinematics();
  const Command start = InitialCommand();
  air_ = AirMotion();
  rotor_ = std::make_unique<RotorSystem>(
      params_, SteadyRotorSystem(params_, start.Sticks(), air_));
  UpdateLoads(air_);
}

Plant::~Plant() = default;

Command Plant::TrimCommand() const {
  return Command{0, trim_.servo[0], trim_.servo[1], trim_.servo[2], trim_.servo[3]};
}

Command Plant::InitialCommand() const {
  Command c = TrimCommand();
  if (on_ground_start_) c.collective = -1.0;  // flat pitch: the collective fully down
  return c;
}

void Plant::Step(const Command& command) {
  body_->rigid->AddLoads(loads_.f_body, loads_.tau_body);
  const double dt = SecondsFromUs(dt_us_);
  const int contacts_before = contacts_;
  contacts_ = body_->skids->Collide(dt);
  // A contact's first step: the sink rate it meets the ground with, before the ground acts.
  if (contacts_before == 0 && contacts_ > 0) truth_.contact_sink_rate_mps = truth_.v_ned.z();
  body_->rigid->Step(dt);
  f_contact_ned_ = body_->skids->TotalForceNed();
  tau_contact_ned_ = body_->skids->TotalTorqueNed();
  body_->skids->Clear();
  const TimeUs t_next = truth_.t_us + dt_us_;
  wind_.Step(t_next, dt, -body_->rigid->State().p_ned.z());
  const TimeUs t_now = truth_.t_us;
  truth_.t_us = t_next;
  ReadKinematics();
  const AirRelativeMotion air = AirMotion();
  rotor_->Advance(t_now, t_next, command.Sticks(), air_, air);
  air_ = air;
  UpdateLoads(air);
  CheckEnvelope();
}

void Plant::ReadKinematics() {
  const BodyKinematics k = body_->rigid->State();
  truth_.p_ned = k.p_ned;
  truth_.v_ned = k.v_ned;
  truth_.q_body_to_ned = k.q_body_to_ned;
  truth_.omega_body = k.omega_body;
  truth_.wind_ned = wind_.wind_ned();
}

AirRelativeMotion Plant::AirMotion() const {
  AirRelativeMotion air;
  air.v_air_body = truth_.q_body_to_ned.conjugate() * (truth_.v_ned - truth_.wind_ned);
  air.omega_body = truth_.omega_body;
  air.air_density = IsaDensity(params_.environment.ground_elevation_m - truth_.p_ned.z());
  air.hub_height_m = HubHeight(params_.main_rotor, -truth_.p_ned.z(), truth_.q_body_to_ned);
  return air;
}

void Plant::UpdateLoads(const AirRelativeMotion& air) {
  const RotorSystemState& x = rotor_->state();
  loads_ = ComputeLoads(params_, x, air);
  // The IMU feels every non-gravity force: the aerodynamic loads and the ground's.
  truth_.f_specific_body = (loads_.f_body + truth_.q_body_to_ned.conjugate() * f_contact_ned_) / params_.mass.mass;
  truth_.a_ned = truth_.q_body_to_ned * truth_.f_specific_body +
                 Eigen::Vector3d(0, 0, params_.environment.gravity);
  // Euler's equation with the same loads (the ground's of the last step).
  const Eigen::Matrix3d inertia = params_.mass.InertiaTensor();
  const Eigen::Vector3d& w = truth_.omega_body;
  const Eigen::Vector3d tau_body = loads_.tau_body + truth_.q_body_to_ned.conjugate() * tau_contact_ned_;
  truth_.omega_dot_body = inertia.ldlt().solve(tau_body - w.cross(inertia * w));
  truth_.rotor_omega = x.engine.rotor_speed;
  truth_.rotor_power_w = loads_.RotorPower(x.engine.rotor_speed);
  truth_.thrust = loads_.main_rotor.thrust;
  truth_.inflow = loads_.main_rotor.inflow;
  truth_.beta_mbc = x.rotor.beta;
  truth_.servo = x.ServoPosition();
  truth_.skid_contacts = contacts_;
}

void Plant::CheckEnvelope() const {
  const bool finite = truth_.p_ned.allFinite() && truth_.v_ned.allFinite() &&
                      truth_.omega_body.allFinite() && truth_.q_body_to_ned.coeffs().allFinite() &&
                      std::isfinite(truth_.rotor_omega) && truth_.beta_mbc.allFinite() && std::isfinite(truth_.inflow);
  std::ostringstream why;
  if (!finite) {
    why << "state is not finite";
  } else {
    const Euler321 e = Euler321FromQuat(truth_.q_body_to_ned);
    const double max_angle = Rad(params_.max_angle_deg);
    if (truth_.v_ned.norm() > params_.max_speed_mps) {
      why << "speed " << truth_.v_ned.norm() << " m/s beyond max_speed_mps " << params_.max_speed_mps;
    } else if (std::abs(e.phi) > max_angle || std::abs(e.theta) > max_angle) {
      why << "attitude roll " << Deg(e.phi) << " deg, pitch " << Deg(e.theta)
          << " deg beyond max_angle_deg " << params_.max_angle_deg;
    } else if (-truth_.p_ned.z() < 0.5 * params_.skids.StandingCgHeight()) {
      why << "the helicopter crashed: CG " << -truth_.p_ned.z() << " m above the ground";
    }
  }
  if (!why.str().empty()) {
    std::ostringstream msg;
    msg << "simulation diverged at t = " << SecondsFromUs(truth_.t_us) << " s: " << why.str();
    throw DivergenceError(msg.str());
  }
}

TruthState AtReferencePoint(const TruthState& t, const Eigen::Vector3d& cg_offset_m) {
  if (cg_offset_m.isZero()) return t;
  const Eigen::Vector3d r = -cg_offset_m;  // the reference point from the CG, body axes
  const Eigen::Vector3d& w = t.omega_body;
  const Eigen::Vector3d a_rel_body = t.omega_dot_body.cross(r) + w.cross(w.cross(r));
  TruthState out = t;
  out.p_ned = t.p_ned + t.q_body_to_ned * r;
  out.v_ned = t.v_ned + t.q_body_to_ned * w.cross(r);
  out.a_ned = t.a_ned + t.q_body_to_ned * a_rel_body;
  out.f_specific_body = t.f_specific_body + a_rel_body;
  return out;
}

}  // namespace heli::sim

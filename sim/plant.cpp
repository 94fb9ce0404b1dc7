#include "sim/plant.h"

#include <ode/ode.h>

#include <cmath>
#include <mutex>
#include <sstream>

#include "core/config.h"
#include "core/rotation.h"
#include "sim/atmosphere.h"

namespace heli::sim {
namespace {

void InitOdeOnce() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
}

}  // namespace

std::vector<std::string> InitialCondition::Validate() const {
  config::Problems p;
  p.Require(on_ground || (altitude_m > 2 && altitude_m < 500), "altitude_m", "must be in 2..500 m (hover)");
  p.Require(std::abs(heading_deg) <= 360, "heading_deg", "must be within +-360 deg");
  return p.Take();
}

struct Plant::Body {
  dWorldID world{nullptr};
  dBodyID body{nullptr};
  std::unique_ptr<SkidContact> skids;
  ~Body() {
    skids.reset();  // its space and joints before the world
    if (world) dWorldDestroy(world);
  }
};

Plant::Plant(const PlantParams& params, const InitialCondition& initial, TimeUs dt_us, std::uint64_t seed)
    : params_(params), dt_us_(dt_us), body_(std::make_unique<Body>()),
      wind_(params.environment.wind_ned, params.environment.turbulence, params.environment.gusts, seed) {
  InitOdeOnce();
  const double rho = IsaDensity(params_.environment.ground_elevation_m + initial.altitude_m);
  trim_ = TrimHover(params_, rho);
  on_ground_start_ = initial.on_ground;
  const Command start = InitialCommand();
  servos_ = std::make_unique<ServoBank>(params_.actuators,
                                        Eigen::Vector4d(start.collective, start.lon_cyclic, start.lat_cyclic, start.pedal));

  dRandSetSeed(0);  // ODE's own RNG is unused by a single body, but fixed all the same
  body_->world = dWorldCreate();
  dWorldSetGravity(body_->world, 0, 0, params_.environment.gravity);
  dWorldSetAutoDisableFlag(body_->world, 0);
  body_->body = dBodyCreate(body_->world);
  dMass mass;
  const MassParams& m = params_.mass;
  // ODE takes the inertia tensor: its xz element is minus the product of inertia.
  dMassSetParameters(&mass, m.mass, 0, 0, 0, m.ixx, m.iyy, m.izz, 0, -m.ixz, 0);
  dBodySetMass(body_->body, &mass);
  body_->skids = std::make_unique<SkidContact>(params_.skids, body_->world, body_->body, m.mass);
  const double height = initial.on_ground ? params_.skids.StandingCgHeight() : initial.altitude_m;
  dBodySetPosition(body_->body, initial.north_m, initial.east_m, -height);
  const Euler321 attitude = initial.on_ground ? Euler321{Rad(initial.heading_deg), 0.0, 0.0}
                                              : Euler321{Rad(initial.heading_deg), trim_.theta, trim_.phi};
  const Eigen::Quaterniond q = QuatFromEuler321(attitude);
  const dQuaternion q_ode{q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body_->body, q_ode);
  dBodySetLinearVel(body_->body, 0, 0, 0);
  dBodySetAngularVel(body_->body, 0, 0, 0);
  truth_.t_us = 0;
  ReadTruth();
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
  dBodyAddRelForce(body_->body, loads_.f_body.x(), loads_.f_body.y(), loads_.f_body.z());
  dBodyAddRelTorque(body_->body, loads_.tau_body.x(), loads_.tau_body.y(), loads_.tau_body.z());
  const double dt = SecondsFromUs(dt_us_);
  contacts_ = body_->skids->Collide(dt);
  dWorldStep(body_->world, dt);
  f_contact_ned_ = body_->skids->TotalForceNed();
  body_->skids->Clear();
  const TimeUs t_next = truth_.t_us + dt_us_;
  servos_->Advance(truth_.t_us, t_next,
                   Eigen::Vector4d(command.collective, command.lon_cyclic, command.lat_cyclic, command.pedal));
  truth_.t_us = t_next;
  wind_.Step(t_next, SecondsFromUs(dt_us_), -dBodyGetPosition(body_->body)[2]);
  ReadTruth();
  CheckEnvelope();
}

void Plant::ReadTruth() {
  const dReal* p = dBodyGetPosition(body_->body);
  const dReal* v = dBodyGetLinearVel(body_->body);
  const dReal* q = dBodyGetQuaternion(body_->body);
  const dReal* w = dBodyGetAngularVel(body_->body);
  truth_.p_ned = Eigen::Vector3d(p[0], p[1], p[2]);
  truth_.v_ned = Eigen::Vector3d(v[0], v[1], v[2]);
  truth_.q_body_to_ned = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  truth_.omega_body = truth_.q_body_to_ned.conjugate() * Eigen::Vector3d(w[0], w[1], w[2]);

  AirRelativeMotion air;
  truth_.wind_ned = wind_.wind_ned();
  air.v_air_body = truth_.q_body_to_ned.conjugate() * (truth_.v_ned - truth_.wind_ned);
  air.omega_body = truth_.omega_body;
  air.air_density = IsaDensity(params_.environment.ground_elevation_m - truth_.p_ned.z());
  loads_ = ComputeLoads(params_, servos_->position(), air);

  // The IMU feels every non-gravity force: the aerodynamic loads and the ground's.
  truth_.f_specific_body = (loads_.f_body + truth_.q_body_to_ned.conjugate() * f_contact_ned_) / params_.mass.mass;
  truth_.a_ned = truth_.q_body_to_ned * truth_.f_specific_body +
                 Eigen::Vector3d(0, 0, params_.environment.gravity);
  truth_.rotor_omega = params_.main_rotor.omega;
  truth_.thrust = loads_.main_rotor.thrust;
  truth_.inflow = loads_.main_rotor.inflow;
  truth_.beta_mbc = Eigen::Vector3d(loads_.main_rotor.beta0, loads_.main_rotor.beta1c, loads_.main_rotor.beta1s);
  truth_.servo = servos_->position();
}

void Plant::CheckEnvelope() const {
  const bool finite = truth_.p_ned.allFinite() && truth_.v_ned.allFinite() &&
                      truth_.omega_body.allFinite() && truth_.q_body_to_ned.coeffs().allFinite();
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

}  // namespace heli::sim

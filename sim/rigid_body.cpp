#include "sim/rigid_body.h"

#include <ode/ode.h>

#include <mutex>

namespace heli::sim {
namespace {

void InitOdeOnce() {
  static std::once_flag flag;
  std::call_once(flag, [] { dInitODE2(0); });
}

}  // namespace

RigidBody::RigidBody(const MassParams& m, double gravity, const BodyKinematics& initial) {
  InitOdeOnce();
  dRandSetSeed(0);  // ODE's own RNG is unused by a single body, but fixed all the same
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, gravity);
  dWorldSetAutoDisableFlag(world_, 0);
  body_ = dBodyCreate(world_);
  dMass mass;
  // ODE takes the inertia tensor: its xz element is minus the product of inertia.
  dMassSetParameters(&mass, m.mass, 0, 0, 0, m.ixx, m.iyy, m.izz, 0, -m.ixz, 0);
  dBodySetMass(body_, &mass);
  dBodySetPosition(body_, initial.p_ned.x(), initial.p_ned.y(), initial.p_ned.z());
  const Eigen::Quaterniond& q = initial.q_body_to_ned;
  const dQuaternion q_ode{q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body_, q_ode);
  dBodySetLinearVel(body_, initial.v_ned.x(), initial.v_ned.y(), initial.v_ned.z());
  const Eigen::Vector3d w_ned = q * initial.omega_body;
  dBodySetAngularVel(body_, w_ned.x(), w_ned.y(), w_ned.z());
}

RigidBody::~RigidBody() {
  if (world_) dWorldDestroy(world_);
}

void RigidBody::AddLoads(const Eigen::Vector3d& f_body, const Eigen::Vector3d& tau_body) {
  dBodyAddRelForce(body_, f_body.x(), f_body.y(), f_body.z());
  dBodyAddRelTorque(body_, tau_body.x(), tau_body.y(), tau_body.z());
}

void RigidBody::Step(double dt_s) { dWorldStep(world_, dt_s); }

BodyKinematics RigidBody::State() const {
  const dReal* p = dBodyGetPosition(body_);
  const dReal* v = dBodyGetLinearVel(body_);
  const dReal* q = dBodyGetQuaternion(body_);
  const dReal* w = dBodyGetAngularVel(body_);
  BodyKinematics k;
  k.p_ned = Eigen::Vector3d(p[0], p[1], p[2]);
  k.v_ned = Eigen::Vector3d(v[0], v[1], v[2]);
  k.q_body_to_ned = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  k.omega_body = k.q_body_to_ned.conjugate() * Eigen::Vector3d(w[0], w[1], w[2]);
  return k;
}

}  // namespace heli::sim

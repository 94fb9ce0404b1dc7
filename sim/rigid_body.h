#pragma once
// The helicopter's rigid body in ODE: one body with the BO 105 mass and inertia in a world
// with gravity along NED down, stepped single-threaded with dWorldStep. Body axes are the
// body frame (x forward, y right, z down) about the CG.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ode/ode.h>

#include "sim/params.h"

namespace heli::sim {

/// Position, attitude and velocities of the body.
struct BodyKinematics {
  Eigen::Vector3d p_ned{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_ned{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_body_to_ned{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d omega_body{Eigen::Vector3d::Zero()};
};

/// ODE world and body. Gear contact (SkidContact) attaches to world() and body().
class RigidBody {
 public:
  RigidBody(const MassParams& mass, double gravity, const BodyKinematics& initial);
  ~RigidBody();
  RigidBody(const RigidBody&) = delete;
  RigidBody& operator=(const RigidBody&) = delete;

  /// Adds a force at the CG and a moment, both in body axes, for the next step.
  void AddLoads(const Eigen::Vector3d& f_body, const Eigen::Vector3d& tau_body);
  /// Advances by dt (loads and contact joints created before this call act over it).
  void Step(double dt_s);
  BodyKinematics State() const;

  dWorldID world() const { return world_; }
  dBodyID body() const { return body_; }

 private:
  dWorldID world_{nullptr};
  dBodyID body_{nullptr};
};

}  // namespace heli::sim

#pragma once
// Fuselage and empennage aerodynamics: pure functions of the parameters and the motion
// relative to the air (no rotor wash on either).
#include <Eigen/Core>

#include "sim/params.h"

namespace heli::sim {

struct AirRelativeMotion;

/// A force at the CG and a moment about it, body axes.
struct AirframeLoads {
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};    ///< [N]
  Eigen::Vector3d tau_body{Eigen::Vector3d::Zero()};  ///< [N m]
};

/// Weight of the reference polynomials against the flat-plate drag, 0..1, from airspeed and
/// the flow angles (FuselageParams states the blend).
double FuselagePolynomialWeight(const FuselageParams& p, double airspeed, double alpha, double beta);

/// Fuselage: reference polynomials in alpha and beta blended with flat-plate drag at low speed.
AirframeLoads ComputeFuselage(const FuselageParams& p, const AirRelativeMotion& air);

/// Horizontal tailplane and vertical fin in the local flow (CG motion plus rotation).
AirframeLoads ComputeEmpennage(const EmpennageParams& p, const AirRelativeMotion& air);

}  // namespace heli::sim

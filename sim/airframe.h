#pragma once
// Fuselage and empennage aerodynamics: pure functions of the parameters, the motion relative
// to the air and the main rotor's wake (the rotor wash on the fuselage and the tailplane).
#include <Eigen/Core>

#include "sim/params.h"

namespace heli::sim {

struct AirRelativeMotion;

/// A force at the CG and a moment about it, body axes.
struct AirframeLoads {
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};    ///< [N]
  Eigen::Vector3d tau_body{Eigen::Vector3d::Zero()};  ///< [N m]
};

/// The main rotor's wake, straight and uniform: below the disc the air moves along the shaft,
/// downward, at factor times induced_velocity_mps (the factor, per surface, grows from 1 at the
/// disc to 2 in the far wake), inside a cylinder of the disc's radius whose axis leaves the hub
/// skewed downstream by skew_rad from the shaft; the edge blends to the free air over
/// edge_width_m (C1). No contraction, no swirl, nothing above the disc. The default is no wake.
struct RotorWake {
  double induced_velocity_mps{0};  ///< v_i = lambda0 Omega R, along the shaft, downward
  double skew_rad{0};              ///< chi = atan(mu / (lambda0 - mu_z)), 0 in hover, 90 deg edgewise
  double radius_m{1};              ///< the wake cylinder's radius: the disc's [m]
  double edge_width_m{0};          ///< edge from radius - width/2 (all wash) to radius + width/2 (none) [m]
  Eigen::Vector3d p_hub_in_body{Eigen::Vector3d::Zero()};  ///< from the CG [m]
  Eigen::Matrix3d r_shaft_to_body{Eigen::Matrix3d::Identity()};
  Eigen::Vector2d downstream_dir_shaft_xy{-1.0, 0.0};  ///< unit, where the wake trails, shaft x-y
};

/// The wake of a main rotor with induced inflow ratio lambda0 (MainRotorLoads::inflow) in the
/// motion `air`; no induced velocity when the wake is switched off or goes up through the disc.
RotorWake BuildRotorWake(const MainRotorParams& rotor, const RotorWakeParams& wake, const AirRelativeMotion& air,
                         double lambda0, double rotor_speed);

/// The same at the nominal rotor speed.
RotorWake BuildRotorWake(const MainRotorParams& rotor, const RotorWakeParams& wake, const AirRelativeMotion& air,
                         double lambda0);

/// 0..1: how far a point is inside the wake (1 inside, 0 outside or above the disc).
double WakeImmersion(const RotorWake& wake, const Eigen::Vector3d& p_in_body);

/// The air's velocity at a point from the wake, body axes: factor v_i along the shaft (down),
/// times the immersion [m/s].
Eigen::Vector3d WashVelocityBody(const RotorWake& wake, const Eigen::Vector3d& p_in_body, double factor);

/// 0..1: the fuselage's plan area in the wake, its stations' area fractions times their immersion.
double FuselageImmersedFraction(const FuselageParams& p, const RotorWake& wake);

/// Weight of the reference polynomials against the flat-plate drag, 0..1, from airspeed and
/// the flow angles (FuselageParams states the blend).
double FuselagePolynomialWeight(const FuselageParams& p, double airspeed, double alpha, double beta);

/// Fuselage: reference polynomials in alpha and beta (free stream) blended with flat-plate drag
/// at low speed, whose immersed fraction sees the wash (none by default).
AirframeLoads ComputeFuselage(const FuselageParams& p, const AirRelativeMotion& air,
                              const RotorWake& wake = RotorWake{});

/// The horizontal tailplane in the local flow (CG motion plus rotation, the wash).
AirframeLoads ComputeTailplane(const EmpennageParams& p, const AirRelativeMotion& air,
                               const RotorWake& wake = RotorWake{});

/// The vertical fin in the local flow (CG motion plus rotation; out of the wake).
AirframeLoads ComputeFin(const EmpennageParams& p, const AirRelativeMotion& air);

/// Horizontal tailplane and vertical fin in the local flow (CG motion plus rotation; the wash
/// on the tailplane, none by default).
AirframeLoads ComputeEmpennage(const EmpennageParams& p, const AirRelativeMotion& air,
                               const RotorWake& wake = RotorWake{});

}  // namespace heli::sim

#pragma once
// The simulation's truth. Only the simulation half (sim, scenes) and the organizer (hil) may
// see it; the on-board targets (vision, control) are compiled with HELI_ONBOARD, and a build
// test proves that including this header there fails.
#ifdef HELI_ONBOARD
#error "core/truth.h is not visible on board: vision and control see only sensor signals"
#endif

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/time.h"

namespace heli {

/// Rigid-body truth and rotor states at one instant.
struct TruthState {
  TimeUs t_us{0};
  Eigen::Vector3d p_ned{Eigen::Vector3d::Zero()};           ///< CG position [m] (the loop's records: sim::AtReferencePoint)
  Eigen::Vector3d v_ned{Eigen::Vector3d::Zero()};           ///< CG velocity [m/s]
  Eigen::Vector3d a_ned{Eigen::Vector3d::Zero()};           ///< CG acceleration [m/s^2]
  Eigen::Quaterniond q_body_to_ned{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d omega_body{Eigen::Vector3d::Zero()};      ///< [rad/s]
  Eigen::Vector3d omega_dot_body{Eigen::Vector3d::Zero()};  ///< angular acceleration [rad/s^2]
  Eigen::Vector3d f_specific_body{Eigen::Vector3d::Zero()}; ///< non-gravity force / mass [m/s^2]
  Eigen::Vector3d wind_ned{Eigen::Vector3d::Zero()};        ///< the air's velocity at the body [m/s]
  double rotor_omega{0};       ///< main-rotor speed [rad/s]
  double rotor_power_w{0};     ///< shaft power of both rotors [W]
  double thrust{0};            ///< main-rotor thrust [N]
  double inflow{0};            ///< main-rotor uniform inflow ratio lambda_0 [-]
  Eigen::Vector3d beta_mbc{Eigen::Vector3d::Zero()};  ///< coning, beta_1c, beta_1s [rad]
  Eigen::Vector4d servo{Eigen::Vector4d::Zero()};     ///< actuator positions, Command order [-]
  int skid_contacts{0};        ///< skid points touching the ground (0: airborne)
  /// The sink rate (down positive) at the first step of the latest contact, before the ground
  /// acts: a touchdown's strike, which a sample taken later in the contact understates [m/s].
  double contact_sink_rate_mps{0};
};

}  // namespace heli

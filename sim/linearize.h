#pragma once
// Linearization about a trim point by central differences. The 8-state rigid-body model in
// Padfield's layout, states [u w q theta v p phi r], controls [theta0 theta1s theta1c theta0T]
// (SI, rad), with the rotor quasi-steady (its flapping and inflow at equilibrium for each
// perturbed motion, as Padfield's derivatives are); and the full model with the servo, rotor,
// inflow and engine states the plant integrates, its controls the commanded blade pitch.
#include <Eigen/Core>
#include <array>
#include <complex>
#include <string>
#include <vector>

#include "sim/loads.h"
#include "sim/params.h"
#include "sim/trim.h"

namespace heli::sim {

/// Body-axis rigid-body state: velocity, rates and Euler angles (heading irrelevant here).
struct RigidBodyState {
  Eigen::Vector3d v_body{Eigen::Vector3d::Zero()};      ///< u, v, w [m/s], relative to the air
  Eigen::Vector3d omega_body{Eigen::Vector3d::Zero()};  ///< p, q, r [rad/s]
  double phi{0}, theta{0};                              ///< [rad]
};

/// Time derivative of [u v w p q r phi theta] under the aerodynamic loads and gravity
/// (Newton-Euler in body axes with the full inertia tensor; Euler-angle kinematics).
Eigen::Matrix<double, 8, 1> RigidBodyDerivative(const PlantParams& params, const RigidBodyState& x,
                                                const BladePitch& pitch, double air_density,
                                                double cg_height_m = kOutOfGroundEffect);

/// The eigenvalues of a square matrix, sorted by real then imaginary part.
std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a);

/// A linear model x' = A x + B u.
struct LinearModel {
  Eigen::Matrix<double, 8, 8> a;  ///< Padfield order [u w q theta v p phi r]
  Eigen::Matrix<double, 8, 4> b;  ///< controls [theta0 theta1s theta1c theta0T] [rad]
  std::vector<std::complex<double>> eigenvalues;  ///< of A, sorted by real then imaginary part
};

/// Central-difference linearization about a trim, hover or level flight (the trim's body
/// velocity, attitude and controls).
LinearModel LinearizeTrim(const PlantParams& params, const TrimResult& trim, double air_density);

/// Each part's share of LinearizeTrim's A and B (Part order): the derivatives of its loads per
/// mass and per inertia (moment rows through the inertia tensor, so with the product of
/// inertia's coupling, as A's), zero in the kinematic rows. `a_rest` is A minus the parts:
/// gravity, the kinematics and the rigid body's own coupling (-omega x v, -omega x I omega).
struct PartShares {
  std::array<Eigen::Matrix<double, 8, 8>, kParts> a;
  std::array<Eigen::Matrix<double, 8, 4>, kParts> b;
  Eigen::Matrix<double, 8, 8> a_rest;
};

/// LinearizeTrim's derivatives part by part, with the same steps.
PartShares LinearizeParts(const PlantParams& params, const TrimResult& trim, double air_density);

/// The full linear model: the 8 rigid-body states (Padfield order) followed by the rotor
/// system's: servo pistons and rates in blade pitch [rad, rad/s], flapping (beta0 beta1c
/// beta1s) and its rates, inflow (nu0 nu1c nu1s), and unless the rotor speed is held, Omega,
/// engine torque and governor integral. Controls: the commanded blade pitch [rad].
struct FullLinearModel {
  std::vector<std::string> states;
  Eigen::MatrixXd a;
  Eigen::MatrixXd b;
  std::vector<std::complex<double>> eigenvalues;  ///< sorted as LinearModel's
};

/// Central-difference linearization of the full model about a trim.
FullLinearModel LinearizeTrimFull(const PlantParams& params, const TrimResult& trim, double air_density);

/// LinearizeTrim about a hover trim.
LinearModel LinearizeHover(const PlantParams& params, const TrimResult& trim, double air_density);

}  // namespace heli::sim

#include "sim/linearize.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/rotation.h"

namespace heli::sim {
namespace {

// Padfield's state order and its place in RigidBodyDerivative's [u v w p q r phi theta].
constexpr int kPadfieldToBody[8] = {0, 2, 4, 7, 1, 3, 6, 5};  // u w q theta v p phi r

// Central-difference steps, one per Padfield state and per control. Each is small enough
// that the truncation error (curvature x step^2) is below 1e-4 of the derivative and large
// enough that the inflow solution's 1e-12 round-off does not show (tests check that halving
// the steps changes A and B by less than 1e-4 relative).
constexpr double kStateStep[8] = {0.01, 0.01, 1e-3, 1e-3, 0.01, 1e-3, 1e-3, 1e-3};
constexpr double kControlStep = 2e-4;  // [rad]

RigidBodyState FromPadfield(const RigidBodyState& trim, const Eigen::Matrix<double, 8, 1>& dx) {
  RigidBodyState x = trim;
  x.v_body += Eigen::Vector3d(dx[0], dx[4], dx[1]);
  x.omega_body += Eigen::Vector3d(dx[5], dx[2], dx[7]);
  x.theta += dx[3];
  x.phi += dx[6];
  return x;
}

Eigen::Matrix<double, 8, 1> ToPadfield(const Eigen::Matrix<double, 8, 1>& body) {
  Eigen::Matrix<double, 8, 1> out;
  for (int i = 0; i < 8; ++i) out[i] = body[kPadfieldToBody[i]];
  return out;
}

BladePitch Perturbed(const BladePitch& p, int control, double delta) {
  BladePitch q = p;
  double* fields[4] = {&q.theta0, &q.theta1s, &q.theta1c, &q.theta0_tail};
  *fields[control] += delta;
  return q;
}

}  // namespace

Eigen::Matrix<double, 8, 1> RigidBodyDerivative(const PlantParams& params, const RigidBodyState& x,
                                                const BladePitch& pitch, double air_density,
                                                double cg_height_m) {
  AirRelativeMotion air{x.v_body, x.omega_body, air_density,
                        HubHeight(params.main_rotor, cg_height_m, QuatFromEuler321({0.0, x.theta, x.phi}))};
  const Loads loads = ComputeLoads(params, pitch, air);
  const MassParams& m = params.mass;
  Eigen::Matrix3d inertia;
  inertia << m.ixx, 0, -m.ixz, 0, m.iyy, 0, -m.ixz, 0, m.izz;
  const Eigen::Quaterniond q_body_to_ned = QuatFromEuler321({0.0, x.theta, x.phi});
  const Eigen::Vector3d g_body = q_body_to_ned.conjugate() * Eigen::Vector3d(0, 0, params.environment.gravity);
  const Eigen::Vector3d& v = x.v_body;
  const Eigen::Vector3d& w = x.omega_body;
  const Eigen::Vector3d v_dot = loads.f_body / m.mass + g_body - w.cross(v);
  const Eigen::Vector3d w_dot = inertia.ldlt().solve(loads.tau_body - w.cross(inertia * w));
  const double phi_dot = w.x() + (w.y() * std::sin(x.phi) + w.z() * std::cos(x.phi)) * std::tan(x.theta);
  const double theta_dot = w.y() * std::cos(x.phi) - w.z() * std::sin(x.phi);
  Eigen::Matrix<double, 8, 1> d;
  d << v_dot, w_dot, phi_dot, theta_dot;
  return d;
}

LinearModel LinearizeHover(const PlantParams& params, const TrimResult& trim, double air_density) {
  return LinearizeTrim(params, trim, air_density);
}

LinearModel LinearizeTrim(const PlantParams& params, const TrimResult& trim, double air_density) {
  RigidBodyState x0;
  x0.v_body = trim.v_body;
  x0.theta = trim.theta;
  x0.phi = trim.phi;
  const BladePitch u0 = MixControls(params.mixing, trim.servo);
  LinearModel model;
  for (int j = 0; j < 8; ++j) {
    Eigen::Matrix<double, 8, 1> dx = Eigen::Matrix<double, 8, 1>::Zero();
    dx[j] = kStateStep[j];
    const auto plus = RigidBodyDerivative(params, FromPadfield(x0, dx), u0, air_density, trim.cg_height_m);
    const auto minus = RigidBodyDerivative(params, FromPadfield(x0, -dx), u0, air_density, trim.cg_height_m);
    model.a.col(j) = ToPadfield(plus - minus) / (2.0 * kStateStep[j]);
  }
  for (int j = 0; j < 4; ++j) {
    const auto plus = RigidBodyDerivative(params, x0, Perturbed(u0, j, kControlStep), air_density, trim.cg_height_m);
    const auto minus = RigidBodyDerivative(params, x0, Perturbed(u0, j, -kControlStep), air_density, trim.cg_height_m);
    model.b.col(j) = ToPadfield(plus - minus) / (2.0 * kControlStep);
  }
  const Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> solver(model.a);
  for (int i = 0; i < 8; ++i) model.eigenvalues.push_back(solver.eigenvalues()[i]);
  std::sort(model.eigenvalues.begin(), model.eigenvalues.end(), [](const auto& a, const auto& b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return model;
}

}  // namespace heli::sim

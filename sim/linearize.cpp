#include "sim/linearize.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "sim/rotor_system.h"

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

AirRelativeMotion AirMotion(const PlantParams& params, const RigidBodyState& x, double air_density,
                            double cg_height_m) {
  return {x.v_body, x.omega_body, air_density,
          HubHeight(params.main_rotor, cg_height_m, QuatFromEuler321({0.0, x.theta, x.phi}))};
}

// d/dt [u v w p q r phi theta] under the loads and gravity.
Eigen::Matrix<double, 8, 1> RigidBodyDynamics(const PlantParams& params, const RigidBodyState& x, const Loads& loads) {
  const MassParams& m = params.mass;
  const Eigen::Matrix3d inertia = m.InertiaTensor();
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

}  // namespace

std::vector<std::complex<double>> SortedEigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
  std::vector<std::complex<double>> e(solver.eigenvalues().data(), solver.eigenvalues().data() + a.rows());
  std::sort(e.begin(), e.end(), [](const auto& x, const auto& y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return e;
}

Eigen::Matrix<double, 8, 1> RigidBodyDerivative(const PlantParams& params, const RigidBodyState& x,
                                                const BladePitch& pitch, double air_density,
                                                double cg_height_m) {
  return RigidBodyDynamics(params, x, ComputeLoads(params, pitch, AirMotion(params, x, air_density, cg_height_m)));
}

LinearModel LinearizeHover(const PlantParams& params, const TrimResult& trim, double air_density) {
  return LinearizeTrim(params, trim, air_density);
}

namespace {

// A flight condition about the trim: the rigid-body state and the blade pitch.
struct Perturbation {
  RigidBodyState x;
  BladePitch pitch;
};

// The trim with state j (Padfield order, 0..7) or control j (8..11) stepped by `sign` times its step.
Perturbation Perturb(const RigidBodyState& x0, const BladePitch& u0, int j, double sign) {
  if (j < 8) {
    Eigen::Matrix<double, 8, 1> dx = Eigen::Matrix<double, 8, 1>::Zero();
    dx[j] = sign * kStateStep[j];
    return {FromPadfield(x0, dx), u0};
  }
  return {x0, Perturbed(u0, j - 8, sign * kControlStep)};
}

double StepOf(int j) { return j < 8 ? kStateStep[j] : kControlStep; }

// Central differences of f(perturbation), a column of `Rows`, over the 8 states and 4
// controls: the columns of [A B].
template <int Rows, class F>
Eigen::Matrix<double, Rows, 12> CentralDifferences(const TrimResult& trim, const BladePitch& u0, const F& f) {
  RigidBodyState x0;
  x0.v_body = trim.v_body;
  x0.theta = trim.theta;
  x0.phi = trim.phi;
  Eigen::Matrix<double, Rows, 12> ab;
  for (int j = 0; j < 12; ++j) ab.col(j) = (f(Perturb(x0, u0, j, 1.0)) - f(Perturb(x0, u0, j, -1.0))) / (2.0 * StepOf(j));
  return ab;
}

// A part's loads as accelerations in Padfield's rows: force per mass, inertia^-1 moment, and
// nothing in the kinematic rows.
Eigen::Matrix<double, 8, 1> PartAcceleration(const PlantParams& params, const AirframeLoads& part) {
  Eigen::Matrix<double, 8, 1> body = Eigen::Matrix<double, 8, 1>::Zero();
  body.head<3>() = part.f_body / params.mass.mass;
  body.segment<3>(3) = params.mass.InertiaTensor().ldlt().solve(part.tau_body);
  return ToPadfield(body);
}

}  // namespace

LinearModel LinearizeTrim(const PlantParams& params, const TrimResult& trim, double air_density) {
  const BladePitch u0 = MixControls(params.mixing, trim.servo);
  const Eigen::Matrix<double, 8, 12> ab = CentralDifferences<8>(trim, u0, [&](const Perturbation& d) {
    return ToPadfield(RigidBodyDerivative(params, d.x, d.pitch, air_density, trim.cg_height_m));
  });
  LinearModel model;
  model.a = ab.leftCols<8>();
  model.b = ab.rightCols<4>();
  model.eigenvalues = SortedEigenvalues(model.a);
  return model;
}

PartShares LinearizeParts(const PlantParams& params, const TrimResult& trim, double air_density) {
  const BladePitch u0 = MixControls(params.mixing, trim.servo);
  // One pass: each perturbation's loads give every part's acceleration and, last, the whole
  // rigid body's derivative (LinearizeTrim's, the same bits).
  constexpr int kRows = 8 * (kParts + 1);
  const Eigen::Matrix<double, kRows, 12> ab = CentralDifferences<kRows>(trim, u0, [&](const Perturbation& d) {
    const Loads loads = ComputeLoads(params, d.pitch, AirMotion(params, d.x, air_density, trim.cg_height_m));
    Eigen::Matrix<double, kRows, 1> out;
    for (int k = 0; k < kParts; ++k) out.segment<8>(8 * k) = PartAcceleration(params, loads.parts[k]);
    out.tail<8>() = ToPadfield(RigidBodyDynamics(params, d.x, loads));
    return out;
  });
  PartShares shares;
  Eigen::Matrix<double, 8, 8> sum = Eigen::Matrix<double, 8, 8>::Zero();
  for (int k = 0; k < kParts; ++k) {
    shares.a[k] = ab.block<8, 8>(8 * k, 0);
    shares.b[k] = ab.block<8, 4>(8 * k, 8);
    sum += shares.a[k];
  }
  shares.a_rest = ab.block<8, 8>(8 * kParts, 0) - sum;
  return shares;
}

namespace {

// The full model's state: rigid body (Padfield order) and the rotor system with the servos in
// blade pitch. `servo_scale` is d(blade pitch)/d(normalized servo) per channel.
struct FullState {
  RigidBodyState body;
  RotorSystemState rotor;
};

// Central-difference steps of the rotor system's states (in the full model's units): ~1e-3 of
// each one's trim scale, where curvature and the 1e-14 inflow convergence both stay below
// 1e-6 of the derivatives.
constexpr double kServoStep = 1e-4;      // [rad], [rad/s]
constexpr double kFlapStep = 1e-4;       // [rad]
constexpr double kFlapRateStep = 1e-3;   // [rad/s]
constexpr double kInflowStep = 1e-5;
constexpr double kSpeedStep = 1e-3;      // [rad/s]
constexpr double kTorqueStep = 1.0;      // [N m]

class FullModel {
 public:
  FullModel(const PlantParams& params, const TrimResult& trim, double air_density)
      : params_(params), trim_(trim), rho_(air_density), engine_(!params.engine.hold_rotor_speed) {
    const BladePitch zero = MixControls(params.mixing, Eigen::Vector4d::Zero());
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector4d unit = Eigen::Vector4d::Zero();
      unit[i] = 1.0;
      scale_[i] = PitchVector(MixControls(params.mixing, unit))[i] - PitchVector(zero)[i];
    }
    x0_.body.v_body = trim.v_body;
    x0_.body.theta = trim.theta;
    x0_.body.phi = trim.phi;
    x0_.rotor = SteadyRotorSystem(params, trim.servo, AirMotion(params, x0_.body, rho_, trim.cg_height_m));
  }

  int size() const { return engine_ ? 8 + RotorSystemState::kSize : 8 + RotorSystemState::kSize - 3; }

  std::vector<std::string> Names() const {
    std::vector<std::string> n = {"u", "w", "q", "theta", "v", "p", "phi", "r",
                                  "servo_theta0", "servo_theta1s", "servo_theta1c", "servo_theta0T",
                                  "servo_rate_theta0", "servo_rate_theta1s", "servo_rate_theta1c", "servo_rate_theta0T",
                                  "beta0", "beta1c", "beta1s", "beta0_rate", "beta1c_rate", "beta1s_rate",
                                  "nu0", "nu1c", "nu1s"};
    if (engine_) n.insert(n.end(), {"rotor_speed", "engine_torque", "governor_integral"});
    return n;
  }

  double Step(int i) const {
    if (i < 8) return kStateStep[i];
    const int k = i - 8;
    if (k < 8) return kServoStep;
    if (k < 11) return kFlapStep;
    if (k < 14) return kFlapRateStep;
    if (k < 17) return kInflowStep;
    return k == 17 ? kSpeedStep : kTorqueStep;
  }

  // d/dt of the full state at trim + dx under commanded blade pitch trim + du [rad].
  Eigen::VectorXd Derivative(const Eigen::VectorXd& dx, const Eigen::Vector4d& du) const {
    FullState x = x0_;
    Eigen::Matrix<double, 8, 1> d_body = dx.head<8>();
    x.body = FromPadfield(x0_.body, d_body);
    RotorSystemState::Vector r = x0_.rotor.AsVector();
    r.segment<4>(0) += dx.segment<4>(8).cwiseQuotient(scale_);
    r.segment<4>(4) += dx.segment<4>(12).cwiseQuotient(scale_);
    r.segment(8, size() - 16) += dx.segment(16, size() - 16);
    x.rotor = RotorSystemState::FromVector(r);
    const AirRelativeMotion air = AirMotion(params_, x.body, rho_, trim_.cg_height_m);
    const Eigen::Vector4d command = trim_.servo + du.cwiseQuotient(scale_);
    const RotorSystemState::Vector rd = RotorSystemDerivative(params_, x.rotor, command, air);
    Eigen::VectorXd out(size());
    out.head<8>() = ToPadfield(RigidBodyDynamics(params_, x.body, ComputeLoads(params_, x.rotor, air)));
    out.segment<4>(8) = rd.segment<4>(0).cwiseProduct(scale_);
    out.segment<4>(12) = rd.segment<4>(4).cwiseProduct(scale_);
    out.segment(16, size() - 16) = rd.segment(8, size() - 16);
    return out;
  }

 private:
  static Eigen::Vector4d PitchVector(const BladePitch& b) { return {b.theta0, b.theta1s, b.theta1c, b.theta0_tail}; }

  const PlantParams& params_;
  const TrimResult& trim_;
  double rho_;
  bool engine_;
  Eigen::Vector4d scale_;
  FullState x0_;
};

}  // namespace

FullLinearModel LinearizeTrimFull(const PlantParams& params, const TrimResult& trim, double air_density) {
  const FullModel full(params, trim, air_density);
  const int n = full.size();
  FullLinearModel model;
  model.states = full.Names();
  model.a.resize(n, n);
  model.b.resize(n, 4);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(n);
    dx[j] = full.Step(j);
    model.a.col(j) = (full.Derivative(dx, Eigen::Vector4d::Zero()) - full.Derivative(-dx, Eigen::Vector4d::Zero())) /
                     (2.0 * full.Step(j));
  }
  for (int j = 0; j < 4; ++j) {
    Eigen::Vector4d du = Eigen::Vector4d::Zero();
    du[j] = kControlStep;
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    model.b.col(j) = (full.Derivative(zero, du) - full.Derivative(zero, -du)) / (2.0 * kControlStep);
  }
  model.eigenvalues = SortedEigenvalues(model.a);
  return model;
}

}  // namespace heli::sim

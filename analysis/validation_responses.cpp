#include "analysis/validation_responses.h"

#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "sim/atmosphere.h"
#include "sim/linearize.h"
#include "sim/plant.h"

namespace heli::analysis {
namespace {

constexpr TimeUs kDtUs = 1000;          // the plant's tick in a run
constexpr double kDt = 1e-3;            // [s]
constexpr double kDurationS = 4.0;
constexpr double kDoubletStartS = 0.5;  // then 1 s up, 1 s down
constexpr double kDoubletHalfS = 1.0;
// Out of ground effect (hub 21 radii up: Cheeseman-Bennett's factor 1 - 1.4e-4).
constexpr double kAltitudeM = 100.0;

struct Axis {
  const char* control;
  const char* output;
  int control_index;  ///< [theta0 theta1s theta1c theta0T]
  int state_index;    ///< Padfield order [u w q theta v p phi r]
  double doublet_deg;
};
// Each control with the response it drives most: collective heave, cyclics pitch and roll, the
// tail rotor's collective yaw. The doublets are small enough that the servos' rate limit (2 of
// travel per s), which the linear models lack, is not reached: a servo of 40 rad/s and damping
// 0.7 moves at up to ~24 x its step per s, so at most 0.08 of travel (0.4 deg of lateral
// cyclic at 4.94 deg per unit; a 0.5 deg doublet there lags the plant 13 ms behind them).
constexpr Axis kAxes[] = {{"theta0", "w", 0, 1, 0.5},
                          {"theta1s", "q", 1, 2, 0.25},
                          {"theta1c", "p", 2, 5, 0.25},
                          {"theta0T", "r", 3, 7, 0.5}};

double Doublet(double t_s, double amplitude) {
  if (t_s < kDoubletStartS) return 0.0;
  if (t_s < kDoubletStartS + kDoubletHalfS) return amplitude;
  if (t_s < kDoubletStartS + 2 * kDoubletHalfS) return -amplitude;
  return 0.0;
}

// x' = A x + B u, one classical Runge-Kutta step with u held.
Eigen::VectorXd Rk4(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::VectorXd& x,
                    const Eigen::Vector4d& u) {
  const Eigen::VectorXd bu = b * u;
  const Eigen::VectorXd k1 = a * x + bu;
  const Eigen::VectorXd k2 = a * (x + 0.5 * kDt * k1) + bu;
  const Eigen::VectorXd k3 = a * (x + 0.5 * kDt * k2) + bu;
  const Eigen::VectorXd k4 = a * (x + kDt * k3) + bu;
  return x + kDt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

// d(blade pitch [rad]) / d(normalized servo) per channel, Padfield's signs.
Eigen::Vector4d PitchPerServo(const sim::MixingParams& m) {
  const auto pitch = [&](const Eigen::Vector4d& servo) {
    const sim::BladePitch b = sim::MixControls(m, servo);
    return Eigen::Vector4d(b.theta0, b.theta1s, b.theta1c, b.theta0_tail);
  };
  Eigen::Vector4d scale;
  for (int i = 0; i < 4; ++i) scale[i] = pitch(Eigen::Vector4d::Unit(i))[i] - pitch(Eigen::Vector4d::Zero())[i];
  return scale;
}

// The state's value in the plant's truth, in Padfield's order (the air is still: body velocity
// is air velocity).
double Observe(const TruthState& truth, int state_index) {
  const Eigen::Vector3d v_body = truth.q_body_to_ned.conjugate() * truth.v_ned;
  switch (state_index) {
    case 1: return v_body.z();
    case 2: return truth.omega_body.y();
    case 5: return truth.omega_body.x();
    default: return truth.omega_body.z();
  }
}

AxisResponse Respond(const sim::PlantParams& loaded, const Axis& axis) {
  sim::InitialCondition initial;
  initial.altitude_m = kAltitudeM;
  sim::Plant plant(loaded, initial, kDtUs);
  const sim::PlantParams& params = plant.params();
  const double rho = sim::IsaDensity(params.environment.ground_elevation_m + kAltitudeM);
  const sim::FullLinearModel full = sim::LinearizeTrimFull(params, plant.trim(), rho);
  const sim::LinearModel rigid = sim::LinearizeTrim(params, plant.trim(), rho);
  const Eigen::Vector4d scale = PitchPerServo(params.mixing);
  const bool rate = axis.state_index != 1;
  const double to_unit = rate ? 180.0 / kPi : 1.0;

  AxisResponse r;
  r.control = axis.control;
  r.output = axis.output;
  r.unit = rate ? "deg/s" : "m/s";
  r.doublet_deg = axis.doublet_deg;
  Eigen::VectorXd x_full = Eigen::VectorXd::Zero(full.a.rows());
  Eigen::VectorXd x_rigid = Eigen::VectorXd::Zero(8);
  const double baseline = Observe(plant.truth(), axis.state_index);
  const Command trim = plant.TrimCommand();
  const int steps = static_cast<int>(std::lround(kDurationS / kDt));
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kDt;
    r.t_s.push_back(t);
    r.nonlinear.push_back(to_unit * (Observe(plant.truth(), axis.state_index) - baseline));
    r.full_linear.push_back(to_unit * x_full[axis.state_index]);
    r.rigid_linear.push_back(to_unit * x_rigid[axis.state_index]);
    if (k == steps) break;
    // The command of this tick, held over it (the plant's zero-order hold).
    const double du = Rad(Doublet(t, axis.doublet_deg));
    Eigen::Vector4d u = Eigen::Vector4d::Zero();
    u[axis.control_index] = du;
    Command c = trim;
    double* channels[4] = {&c.collective, &c.lon_cyclic, &c.lat_cyclic, &c.pedal};
    *channels[axis.control_index] += du / scale[axis.control_index];
    plant.Step(c);
    x_full = Rk4(full.a, full.b, x_full, u);
    x_rigid = Rk4(rigid.a, rigid.b, x_rigid, u);
  }
  return r;
}

}  // namespace

double AxisResponse::FullLinearError() const {
  double peak = 0, worst = 0;
  for (size_t i = 0; i < nonlinear.size(); ++i) {
    peak = std::max(peak, std::abs(nonlinear[i]));
    worst = std::max(worst, std::abs(full_linear[i] - nonlinear[i]));
  }
  return peak > 0 ? worst / peak : 0.0;
}

std::vector<AxisResponse> ControlResponses(const sim::PlantParams& params) {
  std::vector<AxisResponse> out;
  for (const Axis& axis : kAxes) out.push_back(Respond(params, axis));
  return out;
}

}  // namespace heli::analysis

#include "hil/design_point.h"

#include "sim/linearize.h"
#include "sim/loads.h"

namespace heli::hil {

Eigen::Matrix4d MixingJacobian(const sim::PlantParams& params, const Eigen::Vector4d& servo) {
  const auto pitch = [&](const Eigen::Vector4d& x) {
    const sim::BladePitch b = sim::MixControls(params.mixing, x);
    return Eigen::Vector4d(b.theta0, b.theta1s, b.theta1c, b.theta0_tail);
  };
  Eigen::Matrix4d mix;
  for (int j = 0; j < 4; ++j) {
    const Eigen::Vector4d step = 1e-4 * Eigen::Vector4d::Unit(j);
    mix.col(j) = (pitch(servo + step) - pitch(servo - step)) / 2e-4;
  }
  return mix;
}

control::DesignPoint DesignPointAt(const sim::PlantParams& params, const sim::TrimResult& trim, double air_density) {
  const sim::LinearModel model = sim::LinearizeTrim(params, trim, air_density);
  // Padfield order [u w q theta v p phi r]; the climb rate is -w (body z down, small tilt).
  constexpr int kW = 1, kQ = 2, kP = 5, kR = 7;
  const int rows[4] = {kP, kQ, kR, kW};
  const double row_sign[4] = {1, 1, 1, -1};
  const double col_sign[4] = {1, 1, 1, -1};
  const Eigen::Matrix<double, 8, 4> per_stick = model.b * MixingJacobian(params, trim.servo);
  control::DesignPoint d;
  d.trim = Command{0, trim.servo[0], trim.servo[1], trim.servo[2], trim.servo[3]};
  d.trim_theta = trim.theta;
  d.trim_phi = trim.phi;
  for (int i = 0; i < 4; ++i) {
    d.response.per_stick.row(i) = row_sign[i] * per_stick.row(rows[i]);
    for (int j = 0; j < 4; ++j) d.response.per_rate(i, j) = row_sign[i] * col_sign[j] * model.a(rows[i], rows[j]);
  }
  return d;
}

}  // namespace heli::hil

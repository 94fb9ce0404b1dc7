#include "sim/sensors.h"

#include <cmath>
#include <limits>

#include "core/rotation.h"

namespace heli::sim {
namespace {

double Quantize(double x, double step) { return step > 0 ? step * std::round(x / step) : x; }

Eigen::Vector3d Quantize(const Eigen::Vector3d& v, double step) {
  return {Quantize(v.x(), step), Quantize(v.y(), step), Quantize(v.z(), step)};
}

Eigen::Vector3d GaussianVector(Rng& rng, double sigma) {
  const double x = rng.Gaussian();
  const double y = rng.Gaussian();
  const double z = rng.Gaussian();
  return sigma * Eigen::Vector3d(x, y, z);
}

}  // namespace

ImuModel::ImuModel(const ImuParams& params, std::uint64_t seed, double rate_hz)
    : params_(params), rate_hz_(rate_hz),
      gyro_rng_(Rng::ForStream(seed, "sim.imu.gyro")),
      accel_rng_(Rng::ForStream(seed, "sim.imu.accel")) {
  Rng bias_rng = Rng::ForStream(seed, "sim.imu.turn_on_bias");
  gyro_bias_ = params_.gyro_bias_rad_s + GaussianVector(bias_rng, params_.gyro_turn_on_bias);
  accel_bias_ = params_.accel_bias_mps2 + GaussianVector(bias_rng, params_.accel_turn_on_bias);
  Rng scale_rng = Rng::ForStream(seed, "sim.imu.scale_factor");
  gyro_scale_ = Eigen::Vector3d::Ones() + GaussianVector(scale_rng, params_.gyro_scale_factor_ppm * 1e-6);
  accel_scale_ = Eigen::Vector3d::Ones() + GaussianVector(scale_rng, params_.accel_scale_factor_ppm * 1e-6);
}

ImuSample ImuModel::Sample(const TruthState& truth) {
  // Discrete white noise of a density N sampled at f: sigma = N sqrt(f); random walk of a
  // density K over one period: K / sqrt(f).
  const double sqrt_rate = std::sqrt(rate_hz_);
  gyro_bias_ += GaussianVector(gyro_rng_, params_.gyro_bias_random_walk / sqrt_rate);
  accel_bias_ += GaussianVector(accel_rng_, params_.accel_bias_random_walk / sqrt_rate);
  const Eigen::Vector3d& w = truth.omega_body;
  // Rigid-body lever arm: tangential (angular acceleration) and centripetal terms.
  const Eigen::Vector3d& r = params_.p_imu_in_body;
  const Eigen::Vector3d f_at_imu = truth.f_specific_body + truth.omega_dot_body.cross(r) + w.cross(w.cross(r));
  ImuSample s;
  s.t_us = truth.t_us;
  const Eigen::Vector3d gyro_noise = GaussianVector(gyro_rng_, params_.gyro_noise_density * sqrt_rate);
  const Eigen::Vector3d accel_noise = GaussianVector(accel_rng_, params_.accel_noise_density * sqrt_rate);
  s.omega_body = Quantize(gyro_scale_.cwiseProduct(w) + gyro_bias_ + gyro_noise, params_.gyro_quantization);
  s.f_body = Quantize(accel_scale_.cwiseProduct(f_at_imu) + accel_bias_ + accel_noise, params_.accel_quantization);
  s.valid = true;
  return s;
}

AhrsModel::AhrsModel(const AhrsParams& params, std::uint64_t seed, double rate_hz)
    : params_(params), rate_hz_(rate_hz), rng_(Rng::ForStream(seed, "sim.ahrs")) {
  Rng bias_rng = Rng::ForStream(seed, "sim.ahrs.turn_on_bias");
  const double roll = bias_rng.Gaussian();
  const double pitch = bias_rng.Gaussian();
  const double heading = bias_rng.Gaussian();
  bias_rad_ = Eigen::Vector3d(Rad(params_.roll_pitch_bias_deg) * roll,
                              Rad(params_.roll_pitch_bias_deg) * pitch,
                              Rad(params_.heading_bias_deg) * heading) +
              params_.bias_deg / kDegPerRad;
}

AhrsSample AhrsModel::Sample(const TruthState& truth) {
  const Euler321 e = Euler321FromQuat(truth.q_body_to_ned);
  const Eigen::Vector3d angles(e.phi, e.theta, e.psi);
  // First-order lag, discretized exactly over one sample period; the heading's difference is
  // wrapped so the filter turns the short way.
  if (!started_ || params_.lag_s <= 0) {
    filtered_rad_ = angles;
    started_ = true;
  } else {
    const double a = 1.0 - std::exp(-1.0 / (rate_hz_ * params_.lag_s));
    Eigen::Vector3d delta = angles - filtered_rad_;
    delta[2] = WrapPi(delta[2]);
    filtered_rad_ += a * delta;
    filtered_rad_[2] = WrapPi(filtered_rad_[2]);
  }
  AhrsSample s;
  s.t_us = truth.t_us;
  const double n_roll = rng_.Gaussian();
  const double n_pitch = rng_.Gaussian();
  const double n_heading = rng_.Gaussian();
  s.phi = filtered_rad_[0] + bias_rad_[0] + Rad(params_.roll_pitch_noise_deg) * n_roll;
  s.theta = filtered_rad_[1] + bias_rad_[1] + Rad(params_.roll_pitch_noise_deg) * n_pitch;
  s.psi = WrapPi(filtered_rad_[2] + bias_rad_[2] + Rad(params_.heading_noise_deg) * n_heading);
  s.valid = true;
  return s;
}

AltimeterModel::AltimeterModel(const AltimeterParams& params, std::uint64_t seed)
    : params_(params), rng_(Rng::ForStream(seed, "sim.altimeter")),
      dropout_rng_(Rng::ForStream(seed, "sim.altimeter.dropout")) {}

ServoPositionModel::ServoPositionModel(const ActuatorParams& params, std::uint64_t seed)
    : noise_(params.position_noise), rng_(Rng::ForStream(seed, "sim.servo_position")) {}

ServoSample ServoPositionModel::Sample(const TruthState& truth, const Command& acting, TimeUs since_us) {
  ServoSample s;
  s.t_us = truth.t_us;
  s.valid = true;
  s.command = acting.Sticks().cwiseMax(-1.0).cwiseMin(1.0);
  s.command_since_us = since_us;
  for (int i = 0; i < 4; ++i) s.position[i] = truth.servo[i] + noise_ * rng_.Gaussian();
  return s;
}

double SlantRangeToGround(const TruthState& truth) {
  const Eigen::Vector3d down_axis_ned = truth.q_body_to_ned * Eigen::Vector3d::UnitZ();
  const double height = -truth.p_ned.z();
  if (down_axis_ned.z() <= 1e-6 || height <= 0) return std::numeric_limits<double>::infinity();
  return height / down_axis_ned.z();
}

double SlantRangeToSurface(const TruthState& truth, const world::SeaSurface& sea) {
  const double flat = SlantRangeToGround(truth);
  if (sea.calm() || !std::isfinite(flat)) return flat;
  // Where the axis meets the surface: s = (height - elevation at the point s along) / cos(tilt),
  // by fixed-point iteration from the mean surface. It contracts by the slope times tan(tilt)
  // (a steep SS6 wave, 0.1, at 10 deg: 0.02): six steps leave ~1e-10 of the range.
  constexpr int kIterations = 6;
  const Eigen::Vector3d down_axis_ned = truth.q_body_to_ned * Eigen::Vector3d::UnitZ();
  const double t_s = SecondsFromUs(truth.t_us), height = -truth.p_ned.z();
  double range = flat;
  for (int i = 0; i < kIterations; ++i) {
    const Eigen::Vector3d p_ned = truth.p_ned + range * down_axis_ned;
    range = (height - sea.Elevation(p_ned.head<2>(), t_s)) / down_axis_ned.z();
  }
  return range > 0 ? range : std::numeric_limits<double>::infinity();
}

AltimeterSample AltimeterModel::Sample(const TruthState& truth, const world::SeaSurface& sea) {
  const double range = SlantRangeToSurface(truth, sea);
  const double noise = rng_.Gaussian();  // drawn every sample, so validity does not shift the stream
  const bool dropped = dropout_rng_.Uniform() < params_.dropout_probability;
  AltimeterSample s;
  s.t_us = truth.t_us;
  s.valid = range <= params_.max_range_m && !dropped;
  if (s.valid) {
    s.range = range + params_.bias_m + (params_.noise_floor_m + params_.noise_fraction * range) * noise;
  }
  return s;
}

}  // namespace heli::sim

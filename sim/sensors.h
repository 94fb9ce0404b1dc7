#pragma once
// Inertial sensors and the radar altimeter, each with its own seeded noise streams.
#include <cstdint>

#include "core/rng.h"
#include "core/signals.h"
#include "core/truth.h"
#include "sim/params.h"
#include "world/sea_surface.h"

namespace heli::sim {

/// Strapdown IMU: white noise, turn-on bias and bias random walk on each axis, at the lever arm.
class ImuModel {
 public:
  ImuModel(const ImuParams& params, std::uint64_t seed, double rate_hz);
  ImuSample Sample(const TruthState& truth);

 private:
  ImuParams params_;
  double rate_hz_;
  Rng gyro_rng_, accel_rng_;
  Eigen::Vector3d gyro_bias_, accel_bias_;
  Eigen::Vector3d gyro_scale_, accel_scale_;  ///< 1 + scale-factor error per axis
};

/// Attitude and heading reference: first-order lag, noise and a turn-on offset on roll, pitch and heading.
class AhrsModel {
 public:
  AhrsModel(const AhrsParams& params, std::uint64_t seed, double rate_hz);
  AhrsSample Sample(const TruthState& truth);

 private:
  AhrsParams params_;
  double rate_hz_;
  Rng rng_;
  Eigen::Vector3d bias_rad_;  ///< roll, pitch, heading
  Eigen::Vector3d filtered_rad_{Eigen::Vector3d::Zero()};
  bool started_{false};
};

/// Radar altimeter: the range along the body's down axis to the ground at down = 0, or to the
/// sea's surface where the scene has waves (world/sea_surface.h).
class AltimeterModel {
 public:
  AltimeterModel(const AltimeterParams& params, std::uint64_t seed);
  AltimeterSample Sample(const TruthState& truth, const world::SeaSurface& sea);

 private:
  AltimeterParams params_;
  Rng rng_, dropout_rng_;
};

/// The servos' electronics: the command acting on them, and each piston's position (its
/// transducer) with white noise.
class ServoPositionModel {
 public:
  ServoPositionModel(const ActuatorParams& params, std::uint64_t seed);
  /// `acting` has acted since `since_us`.
  ServoSample Sample(const TruthState& truth, const Command& acting, TimeUs since_us);

 private:
  double noise_;
  Rng rng_;
};

/// Slant range along the body's down axis from the CG to the plane down = 0 (infinite when
/// the axis does not point at the ground).
double SlantRangeToGround(const TruthState& truth);

/// The same to the sea's surface at the truth's time (the flat ground's where it is calm).
double SlantRangeToSurface(const TruthState& truth, const world::SeaSurface& sea);

}  // namespace heli::sim

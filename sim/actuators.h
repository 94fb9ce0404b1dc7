#pragma once
// Servo actuators: one second-order servo per channel with rate and position limits,
// integrated with SUNDIALS CVODE across each dynamics step.
#include <Eigen/Core>
#include <memory>

#include "core/time.h"
#include "sim/params.h"

namespace heli::sim {

/// Four servos in Command order (collective, longitudinal, lateral, pedal), normalized -1..1.
class ServoBank {
 public:
  ServoBank(const ActuatorParams& params, const Eigen::Vector4d& initial_position);
  ~ServoBank();
  ServoBank(const ServoBank&) = delete;
  ServoBank& operator=(const ServoBank&) = delete;

  /// Integrates from t_from to t_to with the command held (clamped to -1..1). A new command
  /// value is a discontinuity: the integrator is re-initialized at t_from.
  void Advance(TimeUs t_from_us, TimeUs t_to_us, const Eigen::Vector4d& command);
  const Eigen::Vector4d& position() const { return position_; }
  const Eigen::Vector4d& rate() const { return rate_; }  ///< internal rate state, before the rate limit [1/s]

  struct Solver;  ///< CVODE memory and the held command (defined in actuators.cpp)

 private:
  Eigen::Vector4d position_;
  Eigen::Vector4d rate_{Eigen::Vector4d::Zero()};
  std::unique_ptr<Solver> solver_;
};

}  // namespace heli::sim

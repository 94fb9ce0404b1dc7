#pragma once
// The states that CVODE integrates across each dynamics step, with the rigid body's motion
// linear over it: the four servos, the main rotor's flapping and inflow, rotor speed and engines.
#include <Eigen/Core>
#include <memory>

#include "core/time.h"
#include "sim/engine.h"
#include "sim/loads.h"
#include "sim/main_rotor.h"
#include "sim/actuators.h"
#include "sim/params.h"

namespace heli::sim {

/// Servo, rotor and engine states.
struct RotorSystemState {
  static constexpr int kSize = 20;  ///< servo position and rate (8), rotor (9), engine (3)
  using Vector = Eigen::Matrix<double, kSize, 1>;

  Eigen::Vector4d servo_piston{Eigen::Vector4d::Zero()};  ///< Command order, normalized (ServoOutput)
  Eigen::Vector4d servo_rate{Eigen::Vector4d::Zero()};    ///< internal rate, before the rate limit [1/s]
  MainRotorState rotor;
  EngineState engine;

  Eigen::Vector4d ServoPosition() const;  ///< the servos' outputs, held at the stops
  Vector AsVector() const;
  static RotorSystemState FromVector(const Vector& x);
};

/// Time derivative of the state under the servo command, with the body moving as `air` says.
RotorSystemState::Vector RotorSystemDerivative(const PlantParams& p, const RotorSystemState& x,
                                               const Eigen::Vector4d& servo_command, const AirRelativeMotion& air,
                                               const ServoHealths& servos = {});

/// The equilibrium for servos at rest at `servo` (within -1..1) and the body moving as `air` says: the
/// quasi-steady rotor at the nominal speed and the engines carrying its torque.
RotorSystemState SteadyRotorSystem(const PlantParams& p, const Eigen::Vector4d& servo, const AirRelativeMotion& air);

/// Loads of the airframe with the rotor in this state (blade pitch from the servo positions).
Loads ComputeLoads(const PlantParams& p, const RotorSystemState& x, const AirRelativeMotion& air);

/// CVODE (Adams, fixed-point iteration: the system is not stiff at a 1 ms step) over the state.
class RotorSystem {
 public:
  RotorSystem(const PlantParams& params, const RotorSystemState& initial);
  ~RotorSystem();
  RotorSystem(const RotorSystem&) = delete;
  RotorSystem& operator=(const RotorSystem&) = delete;

  /// Integrates from t_from to t_to with the command held and the body's motion going linearly
  /// from `air_from` (at t_from) to `air_to` (at t_to): both are known, the rigid body having
  /// stepped first. The body's motion is continuous, so it is not held: a held motion steps at
  /// every tick, and CVODE's multistep history then fails its error test at nearly every one
  /// (hover: 13.6 evaluations a tick, against 2.9). A new command is a true step (the digital
  /// controller's hold): CVODE starts afresh there. `params` must outlive this.
  void Advance(TimeUs t_from_us, TimeUs t_to_us, const Eigen::Vector4d& command, const AirRelativeMotion& air_from,
               const AirRelativeMotion& air_to);
  /// The same with the body's motion constant over the interval.
  void Advance(TimeUs t_from_us, TimeUs t_to_us, const Eigen::Vector4d& command, const AirRelativeMotion& air) {
    Advance(t_from_us, t_to_us, command, air, air);
  }
  /// The servos' faults from the next interval on (a true step, as a new command).
  void SetServoHealth(const ServoHealths& servos);
  /// CVODE's work so far: steps taken and right-hand sides evaluated (for benchmarks).
  long steps() const;
  long evaluations() const;
  const RotorSystemState& state() const { return state_; }

  struct Solver;  ///< CVODE memory and the held inputs (rotor_system.cpp)

 private:
  RotorSystemState state_;
  std::unique_ptr<Solver> solver_;
};

}  // namespace heli::sim

#pragma once
// The helicopter: an ODE rigid body driven by the rotor, tail-rotor and fuselage loads; servos,
// rotor flapping and inflow, rotor speed and engines integrated by CVODE across each step.
// Starts trimmed in hover (or standing on the ground).
#include <memory>
#include <stdexcept>

#include "core/signals.h"
#include "core/truth.h"
#include "sim/divergence.h"
#include "sim/loads.h"
#include "sim/params.h"
#include "sim/rotor_system.h"
#include "sim/trim.h"
#include "sim/wind.h"

namespace heli::sim {

/// Where the run starts: trimmed hover.
struct InitialCondition {
  double altitude_m{20};  ///< the airframe's reference point's height above ground (its position below too)
  double heading_deg{0};
  double north_m{0};
  double east_m{0};
  bool on_ground{false};  ///< standing on the skids with flat pitch instead (altitude_m unused)

  template <class V>
  void Visit(V& v) {
    v("altitude_m", altitude_m); v("heading_deg", heading_deg);
    v("north_m", north_m); v("east_m", east_m); v("on_ground", on_ground);
  }
  std::vector<std::string> Validate() const;
};

/// Rigid body + rotor system. One Step advances one dynamics tick: the body under the loads of
/// the tick's start, then the rotor system with the body's motion going from the tick's start
/// to its end (linear), then the loads.
class Plant {
 public:
  /// `seed` drives the wind's turbulence stream.
  Plant(const PlantParams& params, const InitialCondition& initial, TimeUs dt_us, std::uint64_t seed = 0);
  /// The parameters it flies: the given ones referred to their CG (ReferredToCg).
  const PlantParams& params() const { return params_; }
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  /// Advances one tick with the servo command held (the command of the previous controller
  /// cycle). Throws DivergenceError when the state leaves the envelope.
  void Step(const Command& command);

  /// The servos' faults from the next step on (the scenario's; the on-board side is not told).
  void SetServoHealth(const ServoHealths& servos) { rotor_->SetServoHealth(servos); }

  const TruthState& truth() const { return truth_; }
  /// Servo, rotor and engine states.
  const RotorSystemState& rotor_state() const { return rotor_->state(); }
  /// The rotor system's integrator (its work, for benchmarks).
  const RotorSystem& rotor_system() const { return *rotor_; }
  const TrimResult& trim() const { return trim_; }
  /// The servo positions the run starts with: the trim in hover, flat pitch on the ground.
  Command InitialCommand() const;
  /// Skid contact points this step (0 in the air).
  int contacts() const { return contacts_; }
  /// The trim servo positions as a Command (the controller's starting point).
  Command TrimCommand() const;

 private:
  void ReadKinematics();
  AirRelativeMotion AirMotion() const;
  void UpdateLoads(const AirRelativeMotion& air);
  void CheckEnvelope() const;

  struct Body;
  PlantParams params_;
  TimeUs dt_us_;
  TrimResult trim_;
  std::unique_ptr<Body> body_;
  std::unique_ptr<RotorSystem> rotor_;
  WindModel wind_;
  Loads loads_;  ///< at the current state, applied over the next step
  AirRelativeMotion air_;  ///< the body's motion at the current state (the next step's start)
  Eigen::Vector3d f_contact_ned_{Eigen::Vector3d::Zero()};  ///< ground force of the last step [N]
  Eigen::Vector3d tau_contact_ned_{Eigen::Vector3d::Zero()};  ///< ground moment of the last step [N m]
  int contacts_{0};
  bool on_ground_start_{false};
  TruthState truth_;
};

/// The truth at the airframe's reference point, the point the configuration's positions are
/// given from (and the on-board side navigates), for a CG at `cg_offset_m` from it (body axes):
/// position, velocity, acceleration and specific force moved along the rigid body; attitude
/// and rates as they are. `at_cg` itself, the same bits, where the offset is zero.
TruthState AtReferencePoint(const TruthState& at_cg, const Eigen::Vector3d& cg_offset_m);

}  // namespace heli::sim

#pragma once
// One time response per axis for the validation report: the nonlinear plant (rigid body,
// servos, flapping, inflow, engine, integrated as in a run) against its own linearizations about
// the same hover trim, the full one (the same states, linear) and the 8-state one (rigid body,
// rotor quasi-steady, no servos), for a doublet of commanded blade pitch on each control.
#include <string>
#include <vector>

#include "sim/params.h"

namespace heli::analysis {

struct AxisResponse {
  std::string control;  ///< theta0, theta1s, theta1c, theta0T
  std::string output;   ///< the response shown: w, q, p, r
  std::string unit;     ///< [m/s] or [deg/s]
  double doublet_deg{0};
  std::vector<double> t_s, nonlinear, full_linear, rigid_linear;
  /// Largest |full linear - nonlinear| over the response, relative to the nonlinear's peak.
  double FullLinearError() const;
};

/// The four responses in hover out of ground effect (parameters as loaded).
std::vector<AxisResponse> ControlResponses(const sim::PlantParams& params);

}  // namespace heli::analysis

#pragma once
// Stability margins of the closed loop about the hover trim (heli-hil tune margins): the full
// linear plant (rigid body, servos, flapping, inflow, engine) with the position, height and
// heading kinematics, the controller linearized by finite differences of its own step function,
// and the delays of the loop — the vision estimate's (latency, half a vision cycle, half the
// exposure) and the controller's (half a control cycle, one tick) — as exact e^(-s tau). Broken
// at each actuator input in turn with the other loops closed: gain and phase margins and the
// crossover frequency of the broken loop's return ratio.
#include <Eigen/Core>
#include <complex>
#include <functional>
#include <string>
#include <vector>

namespace heli::analysis {

/// The margins of one loop; a margin that the loop never reaches is +infinity.
struct LoopMargins {
  std::string loop;                  ///< collective, lon_cyclic, lat_cyclic, pedal
  /// How much the loop gain may rise before instability: at the phase crossovers where |L| < 1.
  double gain_margin_db{0};
  /// How much it may fall (integral action makes loops conditionally stable): at the phase
  /// crossovers where |L| > 1, as a positive number of dB.
  double gain_reduction_margin_db{0};
  double phase_margin_deg{0};        ///< at the gain crossover with the smallest margin
  double crossover_rad_s{0};         ///< that gain crossover (0: none)
  double phase_crossover_rad_s{0};   ///< the phase crossover of gain_margin_db (0: none)
};

/// Margins of a return ratio L(jw) (negative feedback: the loop closes through 1 + L) over a
/// logarithmic grid from w_min to w_max, crossings refined by bisection on the grid interval.
LoopMargins MarginsOf(const std::function<std::complex<double>(double)>& return_ratio, double w_min_rad_s,
                      double w_max_rad_s, int points = 2000);

/// The return ratio of loop i of a multi-loop system whose controller answers plant inputs u
/// with commands H(jw) u (all loops closed: u = H u): loop i broken, the others closed,
/// L_i = -(H_ii + H_io (I - H_oo)^-1 H_oi).
std::complex<double> BrokenLoopReturnRatio(const Eigen::MatrixXcd& h, int i);

/// Options of `heli-hil tune margins`.
struct MarginsOptions {
  double speed_kt{0};              ///< hover in a wind of this speed (the air's speed past it)
  double height_m{20};             ///< the gains as scheduled at this height over the ground
  bool schedule{false};            ///< at each of the schedule's points instead
  std::string format{"text"};      ///< text or json
  std::vector<std::string> sets;   ///< plant (path=value) and `control.` overrides
};

int MarginsCommand(const MarginsOptions& options);

}  // namespace heli::analysis

#pragma once
// The plant's engineering tools on the command line: trim and linearization.
#include <string>
#include <vector>

#include "core/units.h"
#include "sim/params.h"

namespace heli::analysis {

/// Options shared by `heli-hil trim` and `heli-hil linearize`.
struct PlantToolOptions {
  double speed_kt{0};
  double altitude_m{0};                 ///< above the ground elevation of sim/bo105.yaml
  double mass_kg{0};                    ///< 0: the parameter file's mass
  double height_agl_m{0};               ///< CG height above ground for the ground effect (0: out of it)
  double climb_mps{0};                  ///< vertical airspeed, up positive
  double sideslip_deg{0};               ///< body sideslip, positive: air from the right
  std::string format{"text"};           ///< "text" or "json"
  std::vector<std::string> sets;        ///< plant parameter overrides, path=value
  double to_kt{120};                    ///< trim-sweep: last speed
  double step_kt{10};                   ///< trim-sweep: speed step
  std::string csv;                      ///< trim-sweep: table file ("" none)
  std::string plot;                     ///< trim-sweep: PNG of the trim curves ("" none)
  bool full{false};                     ///< linearize: also the model with rotor, inflow, engine and servo states
  bool parts{false};                    ///< linearize: also each part's share of every derivative
};

/// sim/bo105.yaml with the overrides (path=value), as loaded (not yet referred to the CG);
/// throws config::ConfigError naming the file and key.
sim::PlantParams LoadPlantFile(const std::vector<std::string>& sets);

/// Prints the trim; returns the exit code (2 on bad input or where no trim exists).
int TrimCommand(const PlantToolOptions& options);

/// Trims from speed_kt to to_kt in step_kt steps; prints the table, optionally writes CSV and
/// a PNG of the trim curves.
int TrimSweepCommand(const PlantToolOptions& options);

/// Prints the 8-state linear model about the trim (and with `full` the full one); returns the exit code.
int LinearizeCommand(const PlantToolOptions& options);

}  // namespace heli::analysis

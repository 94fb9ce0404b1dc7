#pragma once
// heli-hil envelope: a scenario flown over a grid of hover heights, wind speeds and wind
// directions (a batch, campaign/batch.h: here or on Slurm, resumable), each judged by the
// ADS-33E hover task's boxes, and the chart of where it holds: height against wind speed, the
// worst direction's verdict in each cell (envelope.png, envelope.csv).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/batch.h"
#include "campaign/results.h"
#include "hil/run_config.h"

namespace heli::campaign {

struct EnvelopeOptions {
  std::string scenario;
  std::vector<double> altitudes_m;  ///< hover heights (initial.altitude_m)
  std::vector<double> winds_kt;     ///< steady wind speeds, each with Dryden turbulence of that W20
  int directions{8};                ///< wind directions, evenly from the nose round
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;    ///< overrides for every run, path=value (before the grid's)
  BatchOptions batch;               ///< out defaults to runs/<scenario>_envelope
};

/// One grid point's verdict (ADS-33E hover, the run's true position against its boxes), from
/// best to worst: a cell takes its worst direction's.
enum class Verdict { kDesired, kAdequate, kNotJudged, kBeyond, kDiverged, kRefused };

/// What a run's metrics say: desired, adequate, beyond adequate, diverged, or not judged (no
/// metrics, or a hover too short for a box to judge).
Verdict VerdictOf(const std::optional<nlohmann::json>& metrics);

/// A cell's directions judged together: the worst verdict, and among the runs with it the one
/// furthest out of the desired box (its largest deviation's share of the box).
struct CellVerdict {
  Verdict verdict{Verdict::kRefused};
  long worst{-1};  ///< index into the runs (-1: none)
};
CellVerdict JudgeDirections(const RunMetrics& runs, const hil::Ads33Box& desired);

/// The wind (NED, the air's velocity: towards where it blows) of `speed_kt` from `from_deg`
/// off the nose of a helicopter heading `heading_deg`.
std::vector<double> WindNed(double speed_kt, double from_deg, double heading_deg);

/// The command: the runs, then (once every run has its metrics) envelope.csv and envelope.png
/// in the batch folder. Heights the scenario loader refuses (above the camera's far limit, the
/// altimeter's range) are not flown: their row says so, with the reason. Returns 0 once the
/// chart is drawn, whatever the verdicts; on Slurm 0 once the runs are submitted (the same
/// command again, once they are done, draws it); 4 when a local run has no metrics; RunBatch's
/// code otherwise.
int EnvelopeCommand(const EnvelopeOptions& options, const std::string& self, ValidateFn validate);

}  // namespace heli::campaign

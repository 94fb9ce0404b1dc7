#pragma once
// `heli-hil sea-motion`: a boat's motion in each sea state of world/sea.yaml, beside the deck
// limits of helicopter operations (world/boats.yaml): what a hover above it, or a landing on
// it, has to live with.
#include <cstdint>
#include <string>
#include <vector>

namespace heli::analysis {

struct SeaMotionOptions {
  std::string boat{"lifeboat"};  ///< a boat of world/boats.yaml
  std::uint64_t seed{1};         ///< the seas' components
  double duration_s{1800};       ///< each record's length
  double sample_hz{10};
  std::string format{"text"};    ///< text or json
};

/// One sea state's record: the sea at the boat and the boat, beam on and head on to the waves.
struct SeaMotionRow {
  std::string state;
  double hs_m{0}, tp_s{0};                  ///< the state's
  double record_hs_m{0};                    ///< 4 sigma of the elevation at the boat
  double record_tz_s{0}, spectrum_tz_s{0};  ///< mean zero up-crossing period: the record's, 2 pi sqrt(m0 / m2)
  double roll_rms_beam_deg{0}, roll_rms_head_deg{0};
  double pitch_rms_beam_deg{0}, pitch_rms_head_deg{0};
  double heave_rate_rms_beam_mps{0}, heave_rate_rms_head_mps{0};
};

/// Every sea state's row (throws config::ConfigError for a bad table or an unknown boat).
std::vector<SeaMotionRow> SeaMotionTable(const SeaMotionOptions& options);

/// Prints the table beside the deck limits; returns the exit code.
int SeaMotionCommand(const SeaMotionOptions& options);

}  // namespace heli::analysis

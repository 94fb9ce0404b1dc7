#pragma once
// `heli-hil run`: one scenario flown end to end into its run folder (config, telemetry, metrics,
// timing, the report), its criteria judged; the exit code says how it ended.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace heli::app {

/// How each way a command can end is told by its exit code (README, `heli-hil run`).
inline constexpr int kExitCriteriaFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitDiverged = 3;
inline constexpr int kExitInternalError = 4;
inline constexpr int kExitLinkLost = 5;

struct RunOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
  bool timing{false};
  bool quiet{false};
  bool video{false};
  bool single_thread{false};
  bool realtime{false};
  std::string onboard;   ///< in_process, lockstep or realtime (overrides the scenario's)
  std::string render;    ///< windowed or full (overrides the scenario's)
  std::string listen;    ///< the link's address
  std::string onboard_program;  ///< started with --connect (default: heli-hil-onboard beside heli-hil)
  bool external{false};  ///< wait for a heli-hil-onboard started elsewhere
};


/// Flies `options.scenario`; `onboard_executable` is heli-hil-onboard's path (started for
/// --onboard lockstep|realtime unless --onboard-program or --external says otherwise). Returns
/// the exit code; config::ConfigError on bad input (nothing written).
int RunCommand(const RunOptions& options, const std::string& onboard_executable);

}  // namespace heli::app

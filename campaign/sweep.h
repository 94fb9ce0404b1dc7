#pragma once
// heli-hil sweep: variants of one scenario, each a `heli-hil run` in its own process (up to
// --jobs at once), and a CSV summary of every variant's metrics and verdict.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace heli::campaign {

struct SweepOptions {
  std::string scenario;
  std::string out;                  ///< sweep folder (default: runs/<scenario>_sweep)
  std::vector<std::string> sets;    ///< path=v1,v2,...: every combination is a variant
  int jobs{0};                      ///< processes at once (0: one per core)
  std::optional<std::uint64_t> seed;
};

/// One swept parameter and its values.
struct SweepAxis {
  std::string path;
  std::vector<std::string> values;
};

/// `path=v1,v2,...` per --set; ConfigError naming the option when malformed.
std::vector<SweepAxis> ParseSweepAxes(const std::vector<std::string>& sets);

/// Every combination of the axes' values, each as the `path=value` overrides of one run (the
/// first axis varies slowest).
std::vector<std::vector<std::string>> SweepVariants(const std::vector<SweepAxis>& axes);

/// The folder of variant `index` in a sweep folder: variant_000, variant_001, ...
std::string VariantFolderName(size_t index);

/// The command. `self` is this executable (the runs are its `run` subcommand); `validate`
/// loads a variant's configuration and throws ConfigError when it is bad, before anything runs.
/// Returns 0 when every variant ran to its metrics, whatever its verdict; 4 when one did not.
int SweepCommand(const SweepOptions& options, const std::string& self,
                 void (*validate)(const std::string& scenario, const std::vector<std::string>& sets));

}  // namespace heli::campaign

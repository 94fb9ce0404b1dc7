#pragma once
// heli-hil montecarlo: one scenario run with N seeds (a sweep over `seed`, so every run is a
// `heli-hil run` in its own process, bit-identical to running it alone), and per metric the
// mean, the 95th percentile and the worst over the runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hil/run_config.h"

namespace heli::campaign {

struct MonteCarloOptions {
  std::string scenario;
  int runs{10};
  int jobs{0};                    ///< processes at once (0: one per core)
  std::string out;                ///< default runs/<scenario>_montecarlo
  std::optional<std::uint64_t> seed;  ///< the first seed (default: the scenario's); runs use seed, seed + 1, ...
  std::vector<std::string> sets;  ///< overrides for every run, path=value
};

/// One metric over the runs. `p95` and `worst` are taken in the direction its criterion
/// bounds (the low side for a `min` bound, else the high side); `unmeasured` runs (1e9) are
/// counted apart and left out of the statistics.
struct MetricSpread {
  std::string metric;
  int runs{0}, unmeasured{0};
  double mean{0}, p95{0}, worst{0}, min{0}, max{0};
  bool lower_is_worse{false};
};

/// The spread of each metric in `values` (metric -> one value per run).
std::vector<MetricSpread> Spreads(const std::vector<std::pair<std::string, std::vector<double>>>& values,
                                  const std::vector<hil::Criterion>& criteria);

/// The command: DIR/summary.csv (one row per run: seed, exit code, verdict, every metric),
/// DIR/statistics.csv (one row per metric) and a table of the criteria's metrics. Returns 0
/// when every run passed its criteria, 1 when one failed, 4 when one has no metrics.
int MonteCarloCommand(const MonteCarloOptions& options, const std::string& self,
                      void (*validate)(const std::string& scenario, const std::vector<std::string>& sets));

}  // namespace heli::campaign

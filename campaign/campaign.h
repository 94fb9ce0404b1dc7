#pragma once
// heli-hil campaign: a scenario run many times with its uncertain parameters dispersed
// (campaign/dispersion.h), on this machine's cores, resumable, with a summary per run and
// statistics per metric a reviewer accepts (the pass rate's Clopper-Pearson interval).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/dispersion.h"

namespace heli::campaign {

/// A campaign file (campaigns/*.yaml), strict like every other file.
struct CampaignFile {
  std::string scenario;            ///< relative to the campaign file
  int runs{0};
  std::uint64_t seed{1};           ///< the campaign's: every run's draws and scenario seed come from it
  std::vector<std::string> sets;   ///< overrides for every run, path=value
  std::vector<Dispersion> dispersions;
  template <class V>
  void Visit(V& v) {
    v("scenario", scenario); v("runs", runs); v("seed", seed); v("sets", sets); v("dispersions", dispersions);
  }
  std::vector<std::string> Validate() const;
};

/// Reads and validates `path` (ConfigError naming it and each bad key); the scenario's path
/// made relative to where the program runs.
CampaignFile LoadCampaignFile(const std::string& path);

/// One run of a campaign: what is drawn for it and how it is started.
struct PlannedRun {
  long index{0};
  std::uint64_t seed{0};
  std::vector<DrawnValue> drawn;
  std::vector<std::string> sets;  ///< the file's and the command line's overrides, then the drawn values
};

/// Every run of `file`, `extra_sets` after the file's own.
std::vector<PlannedRun> PlanRuns(const CampaignFile& file, const std::vector<std::string>& extra_sets);

/// The folder of run `index` in a campaign folder: run_0000, run_0001, ...
std::string RunFolderName(long index);

struct CampaignOptions {
  std::string file;
  std::string out;                ///< campaign folder (default: runs/<campaign name>)
  std::optional<int> runs;        ///< instead of the file's
  std::vector<std::string> sets;  ///< overrides for every run, after the file's
  int jobs{0};                    ///< runs at once (0: one per core)
};

/// The command. Every run's configuration is loaded first (`validate`, as `run` would): bad
/// input stops the campaign before anything runs. In an existing folder of the same campaign
/// only the runs without metrics run again. Writes DIR/summary.csv and DIR/statistics.csv.
/// Returns 0 when every run passed, 1 when one failed a criterion, 4 when one has no metrics.
int CampaignCommand(const CampaignOptions& options, const std::string& self,
                    void (*validate)(const std::string& scenario, const std::vector<std::string>& sets));

}  // namespace heli::campaign

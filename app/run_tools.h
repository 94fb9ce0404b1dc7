#pragma once
// Tools on finished run folders: re-judging the criteria, redrawing the report, comparing two
// runs' metrics side by side.
#include <string>
#include <vector>

#include "hil/metrics.h"

namespace heli::app {

struct CheckOptions {
  std::string run_dir;
  std::string criteria_from;      ///< a scenario file whose criteria replace the run's ("": the run's own)
  std::vector<std::string> sets;  ///< overrides of the criteria, e.g. criteria.0.max=0.2
  bool quiet{false};
};

/// Prints each verdict (PASS/FAIL, the value, the bound); only the failed ones when quiet.
void PrintVerdicts(const std::vector<hil::Verdict>& verdicts, bool quiet);

/// `heli-hil check RUN_DIR`: the criteria (the run's config.yaml's, or another scenario's)
/// judged again on the run's metrics.json. Returns 0 when all pass, 1 when one fails; the run
/// folder is not changed. ConfigError for a folder that is not a run folder or bad criteria.
int CheckCommand(const CheckOptions& options);

/// `heli-hil report RUN_DIR`: redraws the plots and index.html from the folder's files.
int ReportCommand(const std::string& run_dir);

struct CompareOptions {
  std::string run_a, run_b;
  std::string format{"text"};  ///< text or csv
};

/// `heli-hil compare RUN_A RUN_B`: every metric of both runs side by side with the difference,
/// each criterion's verdict in both, and the real-time factor. Returns 0.
int CompareCommand(const CompareOptions& options);

}  // namespace heli::app

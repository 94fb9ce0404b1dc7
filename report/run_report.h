#pragma once
// A run folder's report: the plots (figure5.png in the layout of the paper's Figure 5,
// estimate_errors.png) and index.html with the metrics and the criteria's verdicts, drawn from
// the folder's own files (telemetry.csv, metrics.json, timing.json), so that
// `heli-hil report RUN_DIR` redraws them at any time.
#include <filesystem>
#include <string>

namespace heli::report {

/// Writes figure5.png, estimate_errors.png and index.html into `run_dir`. Throws
/// std::runtime_error naming the file when one cannot be read or written.
void WriteReport(const std::filesystem::path& run_dir);

/// `text` safe inside HTML: <, > and & escaped.
std::string Escaped(const std::string& text);

}  // namespace heli::report

#pragma once
// The Stanford diagram (Tsai, Stanford University, 1999): each estimate's horizontal protection
// level against its true horizontal error, the standard picture of a navigation sensor's
// integrity. Above the diagonal the HPL covered the error; below it the estimate was
// misleading, and beyond the alert limit hazardously so, unless the sensor had called it
// unusable. A run's, from its folder; a campaign's, from all of its runs' folders.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "report/plot.h"

namespace heli::report {

/// One estimate: its true horizontal error, its HPL, and whether it was offered as usable
/// (usable or degraded).
struct IntegrityPoint {
  double t_s{0};  ///< its image's time
  double error_m{0};
  double hpl_m{0};
  bool available{false};
};

/// The estimates of a run folder (telemetry.csv, from capture on) and its alert limit
/// (config.yaml, vision.integrity.alert_limit_m). std::runtime_error naming the file when one
/// cannot be read.
struct RunIntegrity {
  std::vector<IntegrityPoint> points;
  double alert_limit_m{0};
};
RunIntegrity ReadRunIntegrity(const std::filesystem::path& run_dir);
/// The same from telemetry already read (`columns`, from `path`), and the alert limit alone.
std::vector<IntegrityPoint> IntegrityPointsOf(const std::map<std::string, std::vector<double>>& columns,
                                              const std::filesystem::path& path);
double AlertLimitOf(const std::filesystem::path& run_dir);

/// The points counted by region (normal, misleading, hazardously misleading, unavailable).
struct StanfordCounts {
  long normal{0}, misleading{0}, hazardous{0}, unavailable{0};
};
StanfordCounts CountRegions(const std::vector<IntegrityPoint>& points, double alert_limit_m);

/// The diagram as a chart: errors and HPLs beyond 2.5 times the alert limit are drawn at the
/// edge; each region's count in its legend (covered, MI: misleading, HMI: hazardously
/// misleading, unusable), with the diagonal and the alert limit (AL).
Chart StanfordDiagram(const std::vector<IntegrityPoint>& points, double alert_limit_m, const std::string& title);

}  // namespace heli::report

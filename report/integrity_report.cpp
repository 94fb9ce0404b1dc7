#include "report/integrity_report.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/config.h"
#include "core/signals.h"
#include "hil/telemetry.h"
#include "vision/integrity.h"

namespace heli::report {

using hil::ReadCsvColumns;
using hil::EstimateRowsOf;
namespace {

namespace fs = std::filesystem;

const std::vector<double>& Column(const std::map<std::string, std::vector<double>>& columns, const std::string& name,
                                  const fs::path& path) {
  const auto it = columns.find(name);
  if (it == columns.end()) throw std::runtime_error(path.string() + ": no column " + name);
  return it->second;
}

}  // namespace

double AlertLimitOf(const fs::path& run_dir) {
  const fs::path config_path = run_dir / "config.yaml";
  vision::IntegrityParams integrity;
  try {
    config::Reader(config::Document::Load(config_path.string()), "vision.integrity").ReadRoot(integrity);
  } catch (const config::ConfigError& e) {
    throw std::runtime_error(config_path.string() + ": vision.integrity cannot be read (" + e.problems().front() + ")");
  }
  return integrity.alert_limit_m;
}

RunIntegrity ReadRunIntegrity(const fs::path& run_dir) {
  const fs::path path = run_dir / "telemetry.csv";
  return {IntegrityPointsOf(ReadCsvColumns(path.string()), path), AlertLimitOf(run_dir)};
}

std::vector<IntegrityPoint> IntegrityPointsOf(const std::map<std::string, std::vector<double>>& columns,
                                              const fs::path& path) {
  const auto& image_t = Column(columns, "est_image_t_s", path);
  const auto& x_est = Column(columns, "x_est_m", path);
  const auto& y_est = Column(columns, "y_est_m", path);
  const auto& x_true = Column(columns, "x_true_at_image_m", path);
  const auto& y_true = Column(columns, "y_true_at_image_m", path);
  const auto& hpl = Column(columns, "hpl_m", path);
  const auto& integrity = Column(columns, "integrity", path);
  std::vector<IntegrityPoint> points;
  for (const size_t i : EstimateRowsOf(image_t, Column(columns, "features_used", path))) {
    points.push_back({image_t[i], std::hypot(x_est[i] - x_true[i], y_est[i] - y_true[i]), hpl[i],
                      integrity[i] != static_cast<double>(Integrity::kUnusable)});
  }
  return points;
}

StanfordCounts CountRegions(const std::vector<IntegrityPoint>& points, double alert_limit_m) {
  StanfordCounts c;
  for (const IntegrityPoint& p : points) {
    if (!p.available) ++c.unavailable;
    else if (p.error_m > alert_limit_m) ++c.hazardous;
    else if (p.error_m > p.hpl_m) ++c.misleading;
    else ++c.normal;
  }
  return c;
}

Chart StanfordDiagram(const std::vector<IntegrityPoint>& points, double alert_limit_m, const std::string& title) {
  const double edge = 2.5 * alert_limit_m;
  const StanfordCounts counts = CountRegions(points, alert_limit_m);
  // Short labels: the legend shares the panel's top with its title.
  Series normal{"covered " + std::to_string(counts.normal), {}, {}, true};
  Series misleading{"MI " + std::to_string(counts.misleading), {}, {}, true};
  Series hazardous{"HMI " + std::to_string(counts.hazardous), {}, {}, true};
  Series unavailable{"unusable " + std::to_string(counts.unavailable), {}, {}, true};
  for (const IntegrityPoint& p : points) {
    Series& s = !p.available                ? unavailable
                : p.error_m > alert_limit_m ? hazardous
                : p.error_m > p.hpl_m       ? misleading
                                            : normal;
    s.x.push_back(std::min(p.error_m, edge));
    s.y.push_back(std::min(p.hpl_m, edge));  // an infinite HPL at the top
  }
  Chart chart{title, "true horizontal error [m]", "horizontal protection level [m]", {}};
  chart.series.push_back({"HPL=error", {0, edge}, {0, edge}, false});
  chart.series.push_back({"AL", {alert_limit_m, alert_limit_m, edge}, {edge, alert_limit_m, alert_limit_m}, false});
  for (Series* s : {&normal, &misleading, &hazardous, &unavailable}) chart.series.push_back(std::move(*s));
  return chart;
}

}  // namespace heli::report

#pragma once
// What a batch of runs reads back from its runs' folders and writes in its tables.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace heli::campaign {

/// A CSV field: quoted (quotes doubled) where it holds a comma, a quote or a line break.
std::string CsvField(std::string s);

/// A run folder's metrics.json where it holds a verdict and its metrics; none where it is
/// missing, unreadable or stopped by a signal (the run's cells are left empty, not the batch lost).
std::optional<nlohmann::json> ReadRunMetrics(const std::filesystem::path& run_dir);

/// A run's metrics read back, one per planned run (none where a run has none).
using RunMetrics = std::vector<std::optional<nlohmann::json>>;

/// `metric` in a run's metrics.json; none where absent or not measured (null).
std::optional<double> MetricValue(const std::optional<nlohmann::json>& metrics, const std::string& metric);

/// The header cells after a run's own: ",exit_code,pass" and a column per known metric.
std::string MetricHeader();

/// A run's cells under MetricHeader: its exit code (empty when unknown), its verdict (1 or 0)
/// and every known metric, empty where `metrics` has none.
std::string MetricCells(std::optional<int> exit_code, const std::optional<nlohmann::json>& metrics);

}  // namespace heli::campaign

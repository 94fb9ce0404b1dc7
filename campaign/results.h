#pragma once
// What a batch of runs reads back from its runs' folders and writes in its tables.
#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>

namespace heli::campaign {

/// A CSV field: quoted (quotes doubled) where it holds a comma, a quote or a line break.
std::string CsvField(std::string s);

/// A run folder's metrics.json where it holds a verdict and its metrics; none where it is
/// missing or unreadable (the run's cells are left empty, not the batch lost).
std::optional<nlohmann::json> ReadRunMetrics(const std::filesystem::path& run_dir);

/// The header cells after a run's own: ",exit_code,pass" and a column per known metric.
std::string MetricHeader();

/// A run's cells under MetricHeader: its exit code (empty when unknown), its verdict (1 or 0)
/// and every known metric, empty where `metrics` has none.
std::string MetricCells(std::optional<int> exit_code, const std::optional<nlohmann::json>& metrics);

}  // namespace heli::campaign

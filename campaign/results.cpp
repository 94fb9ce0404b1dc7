#include "campaign/results.h"

#include <fstream>
#include <sstream>

#include "hil/metrics.h"

namespace heli::campaign {

std::string CsvField(std::string s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string quoted = "\"";
  for (const char c : s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::optional<nlohmann::json> ReadRunMetrics(const std::filesystem::path& run_dir) {
  std::ifstream file(run_dir / "metrics.json");
  if (!file) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(file, nullptr, /*allow_exceptions=*/false);
  const bool readable = j.is_object() && j.contains("pass") && j["pass"].is_boolean() && j.contains("metrics") &&
                        j["metrics"].is_object();
  if (!readable) return std::nullopt;
  // A run stopped by a signal is not a result: a resumed batch flies it again.
  if (j.contains("ended") && j["ended"] == "stopped") return std::nullopt;
  return j;
}

std::optional<double> MetricValue(const std::optional<nlohmann::json>& metrics, const std::string& metric) {
  if (!metrics || !(*metrics)["metrics"].contains(metric) || !(*metrics)["metrics"][metric].is_number()) {
    return std::nullopt;
  }
  return (*metrics)["metrics"][metric].get<double>();
}

std::string MetricHeader() {
  std::string header = ",exit_code,pass";
  for (const std::string& m : hil::KnownMetrics()) header += "," + m;
  return header;
}

std::string MetricCells(std::optional<int> exit_code, const std::optional<nlohmann::json>& metrics) {
  std::ostringstream out;
  out << ",";
  if (exit_code) out << *exit_code;
  out << ",";
  if (metrics) out << ((*metrics)["pass"].get<bool>() ? "1" : "0");
  for (const std::string& m : hil::KnownMetrics()) {
    out << ",";
    if (const std::optional<double> v = MetricValue(metrics, m)) out << *v;
  }
  return out.str();
}

}  // namespace heli::campaign

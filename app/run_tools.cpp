#include "app/run_tools.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/config.h"
#include "report/run_report.h"
#include "hil/run_config.h"

namespace heli::app {

using hil::Verdict;
using hil::Metrics;
using hil::Judge;
using hil::Criterion;
using hil::CheckCriteriaNames;
using hil::LoadRunConfig;
using hil::OutputFolder;
using hil::ReadMetricsJson;
using report::WriteReport;
namespace {

namespace fs = std::filesystem;

// A finished run folder: its configuration and metrics are there (ConfigError otherwise).
fs::path RunFolder(const std::string& dir) {
  const fs::path path = OutputFolder(dir);
  for (const char* file : {"config.yaml", "metrics.json"}) {
    if (!fs::exists(path / file)) {
      throw config::ConfigError({path.string() + ": not a finished heli-hil run folder (no " + file + ")"});
    }
  }
  return path;
}

Metrics MetricsOf(const fs::path& run_dir) {
  Metrics m;
  try {
    const nlohmann::json j = ReadMetricsJson(run_dir);
    m = hil::MetricsFromJson(j["metrics"]);
  } catch (const std::exception& e) {
    throw config::ConfigError({(run_dir / "metrics.json").string() + ": " + e.what()});
  }
  return m;
}

std::string Cell(const Metrics& m, const std::string& name) {
  const auto it = m.find(name);
  if (it == m.end()) return "-";
  if (!it->second) return "not measured";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", *it->second);
  return b;
}

std::string Difference(const Metrics& a, const Metrics& b, const std::string& name) {
  const auto ia = a.find(name), ib = b.find(name);
  if (ia == a.end() || ib == b.end() || !ia->second || !ib->second) return "";
  const double before = *ia->second, d = *ib->second - before;
  if (d == 0) return "=";
  char out[64];
  if (before != 0) {
    std::snprintf(out, sizeof out, "%+.4g (%+.1f %%)", d, 100.0 * d / std::abs(before));
  } else {
    std::snprintf(out, sizeof out, "%+.4g", d);
  }
  return out;
}

// "PASS 4/4" from a run's metrics.json.
std::string VerdictSummary(const fs::path& run_dir) {
  const nlohmann::json j = ReadMetricsJson(run_dir);
  int passed = 0, total = 0;
  const nlohmann::json criteria = j.value("criteria", nlohmann::json::array());
  for (const auto& c : criteria) {
    ++total;
    passed += c.value("pass", false) ? 1 : 0;
  }
  return std::string(j.value("pass", false) ? "PASS " : "FAIL ") + std::to_string(passed) + "/" + std::to_string(total);
}

std::string RealTimeFactor(const fs::path& run_dir) {
  if (!fs::exists(run_dir / "timing.json")) return "-";
  std::ifstream in(run_dir / "timing.json");
  const nlohmann::json t = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!t.is_object() || !t.contains("real_time_factor") || !t["real_time_factor"].is_number()) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", t["real_time_factor"].get<double>());
  return b;
}

}  // namespace

void PrintVerdicts(const std::vector<Verdict>& verdicts, bool quiet) {
  for (const Verdict& v : verdicts) {
    if (quiet && v.pass) continue;
    std::string bound;
    if (v.criterion.max) bound += "max " + std::to_string(*v.criterion.max);
    if (v.criterion.min) bound += std::string(bound.empty() ? "" : " ") + "min " + std::to_string(*v.criterion.min);
    char value[32] = "not measured";
    if (v.value) std::snprintf(value, sizeof value, "%12.4f", *v.value);
    std::printf("%s %-40s %12s  (%s)\n", v.pass ? "PASS" : "FAIL", v.criterion.metric.c_str(), value, bound.c_str());
  }
}

int CheckCommand(const CheckOptions& o) {
  const fs::path run_dir = RunFolder(o.run_dir);
  const std::string source = o.criteria_from.empty() ? (run_dir / "config.yaml").string() : o.criteria_from;
  const std::vector<Criterion> criteria = LoadRunConfig(source, o.sets).criteria;
  CheckCriteriaNames(criteria, source);
  const std::vector<Verdict> verdicts = Judge(criteria, MetricsOf(run_dir));
  PrintVerdicts(verdicts, o.quiet);
  bool all_pass = true;
  for (const Verdict& v : verdicts) all_pass = all_pass && v.pass;
  std::printf("%s: %s (%zu criteria from %s)\n", run_dir.c_str(), all_pass ? "PASS" : "FAIL", verdicts.size(),
              source.c_str());
  return all_pass ? 0 : 1;
}

int ReportCommand(const std::string& dir) {
  const fs::path run_dir = RunFolder(dir);
  if (!fs::exists(run_dir / "telemetry.csv")) {
    throw config::ConfigError({run_dir.string() + ": not a finished heli-hil run folder (no telemetry.csv)"});
  }
  WriteReport(run_dir);
  std::printf("report: %s\n", (run_dir / "index.html").c_str());
  return 0;
}

int CompareCommand(const CompareOptions& o) {
  if (o.format != "text" && o.format != "csv") {
    throw config::ConfigError({"--format " + o.format + ": expected text or csv"});
  }
  const fs::path a_dir = RunFolder(o.run_a), b_dir = RunFolder(o.run_b);
  const Metrics a = MetricsOf(a_dir), b = MetricsOf(b_dir);
  std::set<std::string> names;
  for (const auto& [name, value] : a) names.insert(name);
  for (const auto& [name, value] : b) names.insert(name);
  const bool csv = o.format == "csv";
  if (csv) {
    std::printf("metric,a,b,difference\n");
  } else {
    std::printf("%-44s %14s %14s  %s\n", "metric", "A", "B", "B - A");
  }
  for (const std::string& name : names) {
    if (csv) {
      std::printf("%s,%s,%s,%s\n", name.c_str(), Cell(a, name).c_str(), Cell(b, name).c_str(),
                  Difference(a, b, name).c_str());
    } else {
      std::printf("%-44s %14s %14s  %s\n", name.c_str(), Cell(a, name).c_str(), Cell(b, name).c_str(),
                  Difference(a, b, name).c_str());
    }
  }
  if (csv) return 0;
  std::printf("%-44s %14s %14s\n", "criteria (each run's own)", VerdictSummary(a_dir).c_str(),
              VerdictSummary(b_dir).c_str());
  std::printf("%-44s %14s %14s\n", "real-time factor (wall clock)", RealTimeFactor(a_dir).c_str(),
              RealTimeFactor(b_dir).c_str());
  std::printf("A: %s\nB: %s\n", a_dir.c_str(), b_dir.c_str());
  return 0;
}

}  // namespace heli::app

#include "campaign/sweep.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "campaign/local_runs.h"
#include "campaign/results.h"
#include "core/config.h"
#include "hil/metrics.h"
#include "hil/run_config.h"

namespace heli::campaign {
namespace {

using hil::KnownMetrics;
using hil::OutputFolder;
using hil::PartialFolder;

namespace fs = std::filesystem;

std::vector<std::string> SplitCommas(const std::string& s) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t comma = s.find(',', start);
    parts.push_back(s.substr(start, comma - start));
    if (comma == std::string::npos) return parts;
    start = comma + 1;
  }
}

// summary.csv: one row per variant, its values, exit code, verdict and every metric.
// Returns whether every variant had its metrics.
bool WriteSummary(const fs::path& path, const std::vector<SweepAxis>& axes, const std::vector<RunJob>& variants,
                  const std::vector<std::vector<std::string>>& sets) {
  std::ofstream out(path);
  out << "variant";
  for (const SweepAxis& a : axes) out << "," << CsvField(a.path);
  out << MetricHeader() << "\n";
  bool all_measured = true;
  for (size_t i = 0; i < variants.size(); ++i) {
    const RunJob& v = variants[i];
    out << v.dir.filename().string();
    for (const std::string& s : sets[i]) out << "," << CsvField(s.substr(s.find('=') + 1));
    const std::optional<nlohmann::json> metrics = ReadRunMetrics(v.dir);
    all_measured = all_measured && metrics.has_value();
    out << MetricCells(v.exit_code, metrics) << "\n";
  }
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
  return all_measured;
}

}  // namespace

std::string VariantFolderName(size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "variant_%03zu", index);
  return name;
}

std::vector<SweepAxis> ParseSweepAxes(const std::vector<std::string>& sets) {
  std::vector<SweepAxis> axes;
  std::vector<std::string> problems;
  for (const std::string& s : sets) {
    const size_t eq = s.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == s.size()) {
      problems.push_back("--set " + s + ": expected path=v1,v2,...");
      continue;
    }
    SweepAxis axis{s.substr(0, eq), SplitCommas(s.substr(eq + 1))};
    for (const std::string& v : axis.values) {
      if (v.empty()) problems.push_back("--set " + s + ": an empty value");
    }
    axes.push_back(std::move(axis));
  }
  if (axes.empty() && problems.empty()) problems.push_back("--set: a sweep needs at least one path=v1,v2,...");
  config::ThrowIfAny("heli-hil sweep", problems);
  return axes;
}

std::vector<std::vector<std::string>> SweepVariants(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<std::string>> variants = {{}};
  for (const SweepAxis& a : axes) {
    std::vector<std::vector<std::string>> grown;
    for (const auto& v : variants) {
      for (const std::string& value : a.values) {
        grown.push_back(v);
        grown.back().push_back(a.path + "=" + value);
      }
    }
    variants = std::move(grown);
  }
  return variants;
}

int SweepCommand(const SweepOptions& o, const std::string& self,
                 void (*validate)(const std::string& scenario, const std::vector<std::string>& sets)) {
  const std::vector<SweepAxis> axes = ParseSweepAxes(o.sets);
  const auto sets = SweepVariants(axes);
  for (const auto& s : sets) validate(o.scenario, s);  // bad input stops the sweep before it runs
  const fs::path out =
      o.out.empty() ? fs::path("runs") / (fs::path(o.scenario).stem().string() + "_sweep") : OutputFolder(o.out);
  if (fs::exists(out) && !fs::exists(out / "summary.csv")) {
    throw config::ConfigError({"--out " + out.string() + ": exists and is not a heli-hil sweep folder (left untouched)"});
  }
  // Written beside the target and moved in place at the end: no half-written sweep folder.
  const fs::path partial = PartialFolder(out);
  fs::remove_all(partial);
  fs::create_directories(partial);
  std::vector<RunJob> variants;
  for (size_t i = 0; i < sets.size(); ++i) {
    RunJob job{o.scenario, {}, partial / VariantFolderName(i)};
    if (o.seed) job.args.insert(job.args.end(), {"--seed", std::to_string(*o.seed)});
    for (const std::string& s : sets[i]) job.args.insert(job.args.end(), {"--set", s});
    variants.push_back(std::move(job));
  }
  const int jobs = JobsOrCores(o.jobs);
  bool all_measured = false;
  try {
    RunLocally(self, variants, jobs, [](const RunJob& v) {
      std::printf("variant %s: %s\n", v.dir.filename().c_str(), DescribeExit(v.exit_code));
      std::fflush(stdout);  // progress, also where the output goes to a file
    });
    all_measured = WriteSummary(partial / "summary.csv", axes, variants, sets);
  } catch (...) {
    fs::remove_all(partial);
    throw;
  }
  fs::remove_all(out);
  fs::rename(partial, out);
  std::printf("%zu variants, %d at a time: %s\n", variants.size(), jobs, (out / "summary.csv").c_str());
  return all_measured ? 0 : 4;
}

}  // namespace heli::campaign

#include "campaign/montecarlo.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/config.h"
#include "hil/metrics.h"
#include "hil/report.h"
#include "campaign/sweep.h"

namespace heli::campaign {

using hil::Criterion;
using hil::kUnmeasured;
using hil::KnownMetrics;
using hil::NearestRankPercentile;
using hil::ReadMetricsJson;
using hil::LoadRunConfig;
using hil::OutputFolder;
using hil::RunConfig;

namespace {

namespace fs = std::filesystem;

bool LowerIsWorse(const std::string& metric, const std::vector<Criterion>& criteria) {
  for (const Criterion& c : criteria) {
    if (c.metric == metric) return c.min && !c.max;
  }
  return false;
}

void WriteStatistics(const fs::path& path, const std::vector<MetricSpread>& spreads) {
  std::ofstream out(path);
  out << "metric,runs,unmeasured,mean,p95,worst,min,max,worst_side\n";
  for (const MetricSpread& s : spreads) {
    out << s.metric << "," << s.runs << "," << s.unmeasured << ",";
    if (s.runs > 0) out << s.mean << "," << s.p95 << "," << s.worst << "," << s.min << "," << s.max;
    else out << ",,,,";
    out << "," << (s.lower_is_worse ? "low" : "high") << "\n";
  }
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

}  // namespace

std::vector<MetricSpread> Spreads(const std::vector<std::pair<std::string, std::vector<double>>>& values,
                                  const std::vector<Criterion>& criteria) {
  std::vector<MetricSpread> spreads;
  for (const auto& [metric, all] : values) {
    MetricSpread s;
    s.metric = metric;
    s.lower_is_worse = LowerIsWorse(metric, criteria);
    std::vector<double> measured;
    for (double v : all) {
      if (v >= kUnmeasured) ++s.unmeasured;
      else measured.push_back(v);
    }
    s.runs = static_cast<int>(measured.size());
    if (!measured.empty()) {
      std::sort(measured.begin(), measured.end());
      double sum = 0;
      for (double v : measured) sum += v;
      s.mean = sum / static_cast<double>(measured.size());
      s.min = measured.front();
      s.max = measured.back();
      s.worst = s.lower_is_worse ? s.min : s.max;
      s.p95 = s.lower_is_worse ? NearestRankPercentile(measured, 5.0) : NearestRankPercentile(measured, 95.0);
    }
    spreads.push_back(s);
  }
  return spreads;
}

int MonteCarloCommand(const MonteCarloOptions& o, const std::string& self,
                      void (*validate)(const std::string& scenario, const std::vector<std::string>& sets)) {
  if (o.runs < 1 || o.runs > 100000) throw config::ConfigError({"--runs " + std::to_string(o.runs) + ": must be in 1..100000"});
  const RunConfig base = LoadRunConfig(o.scenario, o.sets);
  const std::uint64_t first = o.seed.value_or(base.seed);
  std::string seeds = "seed=";
  for (int i = 0; i < o.runs; ++i) seeds += (i ? "," : "") + std::to_string(first + static_cast<std::uint64_t>(i));
  SweepOptions sweep;
  sweep.scenario = o.scenario;
  sweep.jobs = o.jobs;
  sweep.out = o.out.empty() ? (fs::path("runs") / (fs::path(o.scenario).stem().string() + "_montecarlo")).string() : o.out;
  sweep.sets = o.sets;
  sweep.sets.push_back(seeds);
  const int swept = SweepCommand(sweep, self, validate);
  const fs::path out = OutputFolder(sweep.out);

  std::vector<std::pair<std::string, std::vector<double>>> values;
  for (const std::string& m : KnownMetrics()) values.push_back({m, {}});
  int passed = 0, measured = 0;
  for (int i = 0; i < o.runs; ++i) {
    const fs::path run = out / VariantFolderName(static_cast<size_t>(i));
    if (!fs::exists(run / "metrics.json")) continue;
    const nlohmann::json j = ReadMetricsJson(run);
    ++measured;
    passed += j.value("pass", false) ? 1 : 0;
    for (auto& [metric, column] : values) column.push_back(j["metrics"].value(metric, kUnmeasured));
  }
  const std::vector<MetricSpread> spreads = Spreads(values, base.criteria);
  WriteStatistics(out / "statistics.csv", spreads);

  std::printf("%d runs (seeds %llu..%llu): %d passed every criterion\n", o.runs, static_cast<unsigned long long>(first),
              static_cast<unsigned long long>(first + static_cast<std::uint64_t>(o.runs) - 1), passed);
  std::printf("%-42s %12s %12s %12s %12s\n", "criterion metric", "bound", "mean", "p95", "worst");
  for (const Criterion& c : base.criteria) {
    for (const MetricSpread& s : spreads) {
      if (s.metric != c.metric) continue;
      char bound[64];
      std::snprintf(bound, sizeof bound, c.max ? "max %g" : "min %g", c.max ? *c.max : *c.min);
      std::printf("%-42s %12s %12.4g %12.4g %12.4g\n", s.metric.c_str(), bound, s.mean, s.p95, s.worst);
    }
  }
  std::printf("per run: %s\nper metric: %s\n", (out / "summary.csv").c_str(), (out / "statistics.csv").c_str());
  if (swept != 0 || measured < o.runs) return 4;
  return passed == o.runs ? 0 : 1;
}

}  // namespace heli::campaign

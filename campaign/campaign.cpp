#include "campaign/campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "campaign/local_runs.h"
#include "campaign/results.h"
#include "campaign/statistics.h"
#include "core/config.h"
#include "hil/metrics.h"
#include "hil/run_config.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;

// What identifies a campaign in its folder: the scenario and every run's seed and overrides.
// A resume is refused when the command would run another campaign there.
std::string PlanText(const std::string& scenario, const std::vector<PlannedRun>& plan) {
  std::ostringstream out;
  out << "scenario " << scenario << "\n";
  for (const PlannedRun& r : plan) {
    out << RunFolderName(r.index) << " seed " << r.seed;
    for (const std::string& s : r.sets) out << " --set " << s;
    out << "\n";
  }
  return out.str();
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Written whole or not at all: a campaign killed while writing leaves no half file.
void WriteAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

std::optional<int> ReadExitCode(const fs::path& path) {
  std::ifstream in(path);
  int code = 0;
  if (in >> code) return code;
  return std::nullopt;
}

// The folder, made or checked: a new one gets the plan; an existing one must hold this plan.
void PrepareFolder(const fs::path& out, const std::string& plan_text) {
  const fs::path plan = out / "plan.txt";
  if (fs::exists(out)) {
    if (!fs::exists(plan)) {
      throw config::ConfigError(
          {"--out " + out.string() + ": exists and is not a heli-hil campaign folder (left untouched)"});
    }
    if (ReadText(plan) != plan_text) {
      throw config::ConfigError({"--out " + out.string() +
                                 ": holds another campaign (its plan.txt differs: other runs, seeds or values; left "
                                 "untouched)"});
    }
    return;
  }
  fs::create_directories(out);
  WriteAtomically(plan, plan_text);
}

// summary.csv: one row per run: index, seed, every drawn value, exit code, verdict, every metric.
// Returns whether every run has its metrics.
bool WriteSummary(const fs::path& out, const std::vector<PlannedRun>& plan) {
  std::ostringstream csv;
  csv << "run,seed";
  if (!plan.empty()) {
    for (const DrawnValue& d : plan.front().drawn) csv << "," << CsvField(d.key);
  }
  csv << MetricHeader() << "\n";
  bool all_measured = true;
  for (const PlannedRun& r : plan) {
    const fs::path dir = out / RunFolderName(r.index);
    csv << r.index << "," << r.seed;
    for (const DrawnValue& d : r.drawn) csv << "," << CsvField(d.text);
    const std::optional<nlohmann::json> metrics = ReadRunMetrics(dir);
    all_measured = all_measured && metrics.has_value();
    csv << MetricCells(ReadExitCode(dir.string() + ".exit"), metrics) << "\n";
  }
  WriteAtomically(out / "summary.csv", csv.str());
  return all_measured;
}

// One metric over the runs that measured it, its percentiles on the side its criterion bounds.
struct MetricRow {
  std::string metric;
  std::vector<double> values;
  int unmeasured{0};
  const hil::Criterion* criterion{nullptr};
  int passed{0};  // runs within the criterion's bound
};

std::string Number(double x) { return config::ExactText(x); }

std::string StatisticsLine(const MetricRow& m) {
  std::ostringstream line;
  const bool low_side = m.criterion && m.criterion->min && !m.criterion->max;
  line << m.metric << "," << m.values.size() << "," << m.unmeasured;
  if (m.values.empty()) {
    line << ",,,,,,,";
  } else {
    double sum = 0, sq = 0;
    for (const double v : m.values) sum += v;
    const double n = static_cast<double>(m.values.size()), mean = sum / n;
    for (const double v : m.values) sq += (v - mean) * (v - mean);
    const double sd = m.values.size() > 1 ? std::sqrt(sq / (n - 1)) : 0.0;
    const auto pct = [&](double p) { return hil::NearestRankPercentile(m.values, low_side ? 100.0 - p : p); };
    const double worst = low_side ? *std::min_element(m.values.begin(), m.values.end())
                                  : *std::max_element(m.values.begin(), m.values.end());
    line << "," << Number(mean) << "," << Number(sd) << "," << Number(pct(50)) << "," << Number(pct(95)) << ","
         << Number(pct(99)) << "," << Number(worst) << "," << (low_side ? "low" : "high");
  }
  if (!m.criterion) return line.str() + ",,,,,,\n";
  const hil::Criterion& c = *m.criterion;
  const long runs = static_cast<long>(m.values.size()) + m.unmeasured;  // an unmeasured run did not pass
  line << "," << (c.max ? "max " + Number(*c.max) : "min " + Number(*c.min)) << "," << m.passed << "," << runs;
  if (runs > 0) {
    const Interval ci = ClopperPearson(m.passed, runs);
    line << "," << Number(static_cast<double>(m.passed) / static_cast<double>(runs)) << "," << Number(ci.low) << ","
         << Number(ci.high);
  } else {
    line << ",,,";
  }
  return line.str() + "\n";
}

// statistics.csv: per metric the spread over the runs, and per criterion its pass rate with the
// 95 % Clopper-Pearson interval. Prints the criteria's rows.
void WriteStatistics(const fs::path& out, const std::vector<PlannedRun>& plan,
                     const std::vector<hil::Criterion>& criteria) {
  std::vector<MetricRow> rows;
  for (const std::string& m : hil::KnownMetrics()) {
    MetricRow row;
    row.metric = m;
    for (const hil::Criterion& c : criteria) {
      if (c.metric == m) row.criterion = &c;
    }
    rows.push_back(std::move(row));
  }
  for (const PlannedRun& r : plan) {
    const std::optional<nlohmann::json> metrics = ReadRunMetrics(out / RunFolderName(r.index));
    for (MetricRow& row : rows) {
      const bool has = metrics && (*metrics)["metrics"].contains(row.metric) &&
                       (*metrics)["metrics"][row.metric].is_number();
      const double v = has ? (*metrics)["metrics"][row.metric].get<double>() : hil::kUnmeasured;
      if (v >= hil::kUnmeasured) {
        ++row.unmeasured;
        continue;
      }
      row.values.push_back(v);
      if (row.criterion) {
        const hil::Criterion& c = *row.criterion;
        row.passed += (!c.max || v <= *c.max) && (!c.min || v >= *c.min) ? 1 : 0;
      }
    }
  }
  std::string csv = "metric,runs,unmeasured,mean,sd,p50,p95,p99,worst,bounded_side,criterion,passed,judged,pass_rate,"
                    "ci95_low,ci95_high\n";
  for (const MetricRow& row : rows) csv += StatisticsLine(row);
  WriteAtomically(out / "statistics.csv", csv);
  std::printf("%-40s %14s %9s %22s\n", "criterion metric", "bound", "pass rate", "95 % interval");
  for (const MetricRow& row : rows) {
    if (!row.criterion) continue;
    const long runs = static_cast<long>(row.values.size()) + row.unmeasured;
    const Interval ci = ClopperPearson(row.passed, std::max(runs, 1L));
    const hil::Criterion& c = *row.criterion;
    char bound[64];
    std::snprintf(bound, sizeof bound, c.max ? "max %g" : "min %g", c.max ? *c.max : *c.min);
    std::printf("%-40s %14s %4ld/%-4ld [%.3f, %.3f]\n", row.metric.c_str(), bound, static_cast<long>(row.passed), runs,
                ci.low, ci.high);
  }
}

}  // namespace

std::vector<std::string> CampaignFile::Validate() const {
  config::Problems p;
  p.Require(!scenario.empty(), "scenario", "must name the scenario file");
  p.Require(runs >= 1 && runs <= 1'000'000, "runs", "must be in 1..1000000");
  std::set<std::string> keys;
  for (size_t i = 0; i < dispersions.size(); ++i) {
    const std::string at = "dispersions." + std::to_string(i);
    p.Nest(at, dispersions[i].Validate());
    p.Require(keys.insert(dispersions[i].key).second, at + ".key", "'" + dispersions[i].key + "' is dispersed twice");
  }
  for (size_t i = 0; i < sets.size(); ++i) {
    p.Require(sets[i].find('=') != std::string::npos, "sets." + std::to_string(i), "expected path=value");
  }
  return p.Take();
}

CampaignFile LoadCampaignFile(const std::string& path) {
  CampaignFile file;
  config::Load(config::Document::Load(path), file);
  const fs::path scenario(file.scenario);
  if (scenario.is_relative()) file.scenario = (fs::path(path).parent_path() / scenario).lexically_normal().string();
  return file;
}

std::string RunFolderName(long index) {
  char name[32];
  std::snprintf(name, sizeof name, "run_%04ld", index);
  return name;
}

std::vector<PlannedRun> PlanRuns(const CampaignFile& file, const std::vector<std::string>& extra_sets) {
  std::vector<PlannedRun> plan;
  for (long i = 0; i < file.runs; ++i) {
    PlannedRun r;
    r.index = i;
    r.seed = RunSeed(file.seed, i);
    r.drawn = DrawRun(file.dispersions, file.seed, i);
    r.sets = file.sets;
    r.sets.insert(r.sets.end(), extra_sets.begin(), extra_sets.end());
    for (const DrawnValue& d : r.drawn) r.sets.push_back(d.Override());
    plan.push_back(std::move(r));
  }
  return plan;
}

int CampaignCommand(const CampaignOptions& o, const std::string& self,
                    void (*validate)(const std::string& scenario, const std::vector<std::string>& sets)) {
  CampaignFile file = LoadCampaignFile(o.file);
  if (o.runs) file.runs = *o.runs;
  config::ThrowIfAny(o.file + " (with --runs)", file.Validate());
  const std::vector<PlannedRun> plan = PlanRuns(file, o.sets);
  for (const PlannedRun& r : plan) {  // every run's configuration before anything runs
    try {
      validate(file.scenario, r.sets);
    } catch (const config::ConfigError& e) {
      std::vector<std::string> problems;
      for (const std::string& p : e.problems()) problems.push_back(o.file + ": " + RunFolderName(r.index) + ": " + p);
      throw config::ConfigError(problems);
    }
  }
  const fs::path out =
      o.out.empty() ? fs::path("runs") / fs::path(o.file).stem() : hil::OutputFolder(o.out);
  PrepareFolder(out, PlanText(file.scenario, plan));
  std::vector<RunJob> jobs;
  for (const PlannedRun& r : plan) {
    const fs::path dir = out / RunFolderName(r.index);
    if (ReadRunMetrics(dir)) continue;  // done in an earlier pass
    fs::remove_all(dir);
    fs::remove(dir.string() + ".exit");
    RunJob job{file.scenario, {"--seed", std::to_string(r.seed)}, dir};
    for (const std::string& s : r.sets) job.args.insert(job.args.end(), {"--set", s});
    jobs.push_back(std::move(job));
  }
  const int parallel = JobsOrCores(o.jobs);
  std::printf("%zu of %d runs to do, %d at a time, in %s\n", jobs.size(), file.runs, parallel, out.c_str());
  RunLocally(self, jobs, parallel, [](const RunJob& j) {
    WriteAtomically(j.dir.string() + ".exit", std::to_string(j.exit_code) + "\n");
    std::printf("%s: %s\n", j.dir.filename().c_str(), DescribeExit(j.exit_code));
  });
  const bool all_measured = WriteSummary(out, plan);
  WriteStatistics(out, plan, hil::LoadRunConfig(file.scenario, plan.front().sets).criteria);
  std::printf("per run: %s\nper metric: %s\n", (out / "summary.csv").c_str(), (out / "statistics.csv").c_str());
  if (!all_measured) return 4;
  for (const PlannedRun& r : plan) {
    if (!(*ReadRunMetrics(out / RunFolderName(r.index)))["pass"].get<bool>()) return 1;
  }
  return 0;
}

}  // namespace heli::campaign

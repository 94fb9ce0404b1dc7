#include "campaign/batch.h"

#include <nlohmann/json.hpp>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "campaign/campaign_report.h"
#include "campaign/local_runs.h"
#include "campaign/results.h"
#include "campaign/statistics.h"
#include "core/config.h"
#include "hil/metrics.h"
#include "hil/run_config.h"
#include "hil/stop.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Written whole or not at all: a batch killed while writing leaves no half file (and two
// processes writing the same file at once, Slurm tasks, do not share a temporary).
void WriteAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + "." + std::to_string(static_cast<long>(::getpid())) + ".tmp";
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

// plan.json: every run as it is started. Its text is the batch's identity in its folder.
std::string PlanJson(const std::vector<PlannedRun>& plan) {
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  for (const PlannedRun& r : plan) {
    nlohmann::ordered_json drawn = nlohmann::ordered_json::array();
    for (const DrawnValue& d : r.drawn) drawn.push_back({{"key", d.key}, {"text", d.text}});
    runs.push_back({{"index", r.index}, {"scenario", r.scenario}, {"seed", r.seed}, {"drawn", drawn}, {"sets", r.sets}});
  }
  return nlohmann::ordered_json{{"runs", runs}}.dump(1) + "\n";
}

std::vector<PlannedRun> ReadPlan(const fs::path& dir) {
  std::ifstream in(dir / "plan.json");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("runs") || !j["runs"].is_array() || j["runs"].empty()) {
    throw config::ConfigError({dir.string() + ": not a heli-hil batch folder (no readable plan.json)"});
  }
  std::vector<PlannedRun> plan;
  try {
    for (const nlohmann::json& run : j["runs"]) {
      PlannedRun r;
      r.index = run.at("index").get<long>();
      r.scenario = run.at("scenario").get<std::string>();
      r.seed = run.at("seed").get<std::uint64_t>();
      for (const nlohmann::json& d : run.at("drawn")) r.drawn.push_back({d.at("key"), d.at("text")});
      r.sets = run.at("sets").get<std::vector<std::string>>();
      plan.push_back(std::move(r));
    }
  } catch (const nlohmann::json::exception& e) {
    throw config::ConfigError({(dir / "plan.json").string() + ": " + e.what()});
  }
  return plan;
}

// The folder, made or checked: a new one gets the plan; an existing one must hold this plan.
void PrepareFolder(const fs::path& out, const std::string& plan_json) {
  const fs::path plan = out / "plan.json";
  if (fs::exists(out)) {
    if (!fs::exists(plan)) {
      throw config::ConfigError({"--out " + out.string() + ": exists and is not a heli-hil batch folder (left untouched)"});
    }
    if (ReadText(plan) != plan_json) {
      throw config::ConfigError({"--out " + out.string() +
                                 ": holds another batch (its plan.json differs: other runs, seeds or values; left "
                                 "untouched)"});
    }
    return;
  }
  fs::create_directories(out);
  WriteAtomically(plan, plan_json);
}

// summary.csv: one row per run: index, seed, every drawn value, exit code, verdict, every metric.
// Returns whether every run has its metrics.
bool WriteSummary(const fs::path& out, const std::vector<PlannedRun>& plan, const RunMetrics& metrics) {
  std::ostringstream csv;
  csv << "run,seed";
  for (const DrawnValue& d : plan.front().drawn) csv << "," << CsvField(d.key);
  csv << MetricHeader() << "\n";
  bool all_measured = true;
  for (size_t i = 0; i < plan.size(); ++i) {
    const PlannedRun& r = plan[i];
    csv << r.index << "," << r.seed;
    for (const DrawnValue& d : r.drawn) csv << "," << CsvField(d.text);
    all_measured = all_measured && metrics[i].has_value();
    csv << MetricCells(ReadExitCode(out / (RunFolderName(r.index) + ".exit")), metrics[i]) << "\n";
  }
  WriteAtomically(out / "summary.csv", csv.str());
  return all_measured;
}

std::string Number(double x) { return config::ExactText(x); }

// A scenario of the batch: its criteria and its runs (positions in the plan).
struct ScenarioGroup {
  std::string path;
  std::string name;  // its file's stem
  std::vector<hil::Criterion> criteria;
  std::vector<size_t> runs;
};

// The plan's scenarios in the order they first appear.
std::vector<ScenarioGroup> GroupByScenario(const std::vector<PlannedRun>& plan) {
  std::vector<ScenarioGroup> groups;
  for (size_t i = 0; i < plan.size(); ++i) {
    const PlannedRun& r = plan[i];
    auto group = std::find_if(groups.begin(), groups.end(), [&](const ScenarioGroup& g) { return g.path == r.scenario; });
    if (group == groups.end()) {
      group = groups.insert(groups.end(), {r.scenario, fs::path(r.scenario).stem().string(),
                                           hil::LoadRunConfig(r.scenario, r.sets).criteria, {}});
    }
    group->runs.push_back(i);
  }
  return groups;
}

std::string StatisticsLine(const std::string& scenario, const MetricStatistics& s) {
  std::ostringstream line;
  line << CsvField(scenario) << "," << s.metric << "," << s.runs << "," << s.unmeasured;
  if (s.runs == 0) {
    line << ",,,,,,,";
  } else {
    line << "," << Number(s.mean) << "," << Number(s.sd) << "," << Number(s.p50) << "," << Number(s.p95) << ","
         << Number(s.p99) << "," << Number(s.worst) << "," << (s.low_side ? "low" : "high");
  }
  if (!s.criterion) return line.str() + ",,,,,,\n";
  const hil::Criterion& c = *s.criterion;
  line << "," << (c.max ? "max " + Number(*c.max) : "min " + Number(*c.min)) << "," << s.passed << "," << s.Judged();
  if (s.Judged() > 0) {
    const Interval ci = s.PassInterval();
    line << "," << Number(static_cast<double>(s.passed) / static_cast<double>(s.Judged())) << "," << Number(ci.low)
         << "," << Number(ci.high);
  } else {
    line << ",,,";
  }
  return line.str() + "\n";
}

// The criteria's statistics of one scenario as a table.
void PrintCriteria(const std::vector<MetricStatistics>& judged) {
  std::printf("%-36s %12s %10s %10s %10s %9s %16s\n", "criterion metric", "bound", "mean", "p95", "worst", "passed",
              "95 % interval");
  for (const MetricStatistics& s : judged) {
    const hil::Criterion& c = *s.criterion;
    char bound[64];
    std::snprintf(bound, sizeof bound, c.max ? "max %g" : "min %g", c.max ? *c.max : *c.min);
    const Interval ci = s.PassInterval();
    std::printf("%-36s %12s %10.4g %10.4g %10.4g %4ld/%-4ld [%.3f, %.3f]\n", s.metric.c_str(), bound, s.mean, s.p95,
                s.worst, s.passed, s.Judged(), ci.low, ci.high);
  }
}

// statistics.csv: per scenario and metric the spread over its runs, and per criterion its pass
// rate with the 95 % Clopper-Pearson interval. Prints the criteria's rows.
void WriteStatistics(const fs::path& out, const RunMetrics& metrics, const std::vector<ScenarioGroup>& groups) {
  std::string csv = "scenario,metric,runs,unmeasured,mean,sd,p50,p95,p99,worst,bounded_side,criterion,passed,judged,"
                    "pass_rate,ci95_low,ci95_high\n";
  for (const ScenarioGroup& g : groups) {
    std::vector<MetricStatistics> judged;
    for (const std::string& m : hil::KnownMetrics()) {
      std::optional<hil::Criterion> criterion;
      for (const hil::Criterion& c : g.criteria) {
        if (c.metric == m) criterion = c;
      }
      std::vector<std::optional<double>> values;
      for (const size_t i : g.runs) values.push_back(MetricValue(metrics[i], m));
      const MetricStatistics s = Summarize(m, values, criterion);
      csv += StatisticsLine(g.name, s);
      if (criterion) judged.push_back(s);
    }
    if (groups.size() > 1) std::printf("%s (%zu runs):\n", g.name.c_str(), g.runs.size());
    PrintCriteria(judged);
  }
  WriteAtomically(out / "statistics.csv", csv);
}

// The runs without metrics: never run, failed before writing them, or killed mid-way.
std::vector<const PlannedRun*> Missing(const fs::path& out, const std::vector<PlannedRun>& plan) {
  std::vector<const PlannedRun*> missing;
  for (const PlannedRun& r : plan) {
    if (!ReadRunMetrics(out / RunFolderName(r.index))) missing.push_back(&r);
  }
  return missing;
}

RunJob JobFor(const fs::path& out, const PlannedRun& r) {
  const fs::path dir = out / RunFolderName(r.index);
  fs::remove_all(dir);
  fs::remove(dir.string() + ".exit");
  RunJob job{r.scenario, {}, dir};
  for (const std::string& s : r.sets) job.args.insert(job.args.end(), {"--set", s});
  // Last: the planned seed wins over a `seed=` among the overrides (a Monte Carlo's --set seed=S
  // names its first seed, not every run's).
  job.args.insert(job.args.end(), {"--set", "seed=" + std::to_string(r.seed)});
  return job;
}

void RunHere(const fs::path& out, const std::string& self, const std::vector<const PlannedRun*>& runs, int parallel) {
  std::vector<RunJob> jobs;
  for (const PlannedRun* r : runs) jobs.push_back(JobFor(out, *r));
  RunLocally(self, jobs, parallel, [](const RunJob& j) {
    WriteAtomically(j.dir.string() + ".exit", std::to_string(j.exit_code) + "\n");
    std::printf("%s: %s\n", j.dir.filename().c_str(), DescribeExit(j.exit_code));
    std::fflush(stdout);  // progress, also where the output goes to a file
  });
}

// A word for a POSIX shell: single-quoted.
std::string ShellWord(const std::string& s) {
  std::string out = "'";
  for (const char ch : s) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

// Runs `command`, its output returned; runtime_error naming it when it fails.
std::string Capture(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run: " + command);
  std::string output;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error(command + " failed: " + output);
  return output;
}

void WriteScript(const fs::path& path, const std::string& command) {
  WriteAtomically(path, "#!/bin/sh\n" + command + "\n");
  fs::permissions(path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
}

// Slurm refuses array indices from its MaxArraySize (1001 unless the cluster raises it).
constexpr long kMaxArrayTasks = 1001;

// Runs per array task: as asked, else one, or as few more as keep the tasks within the limit.
long RunsPerTask(const BatchOptions& o, size_t runs) {
  const long n = static_cast<long>(runs);
  const long fewest = std::max(1L, (n + kMaxArrayTasks - 1) / kMaxArrayTasks);
  if (o.runs_per_task > 0 && o.runs_per_task < fewest) {
    throw config::ConfigError({"--runs-per-task " + std::to_string(o.runs_per_task) + ": " + std::to_string(n) +
                               " runs would make more array tasks than Slurm's MaxArraySize (" +
                               std::to_string(kMaxArrayTasks) + "); give at least " + std::to_string(fewest)});
  }
  return o.runs_per_task > 0 ? o.runs_per_task : fewest;
}

// This submission's task list, slurm/submission_N.txt (N the first unused): line i the runs of
// array task i, `per_task` of them in index order. Each submission has its own, so a resume
// never changes the runs of tasks an earlier one still has queued.
fs::path WriteTaskList(const fs::path& slurm, const std::vector<const PlannedRun*>& runs, long per_task) {
  int n = 0;
  while (fs::exists(slurm / ("submission_" + std::to_string(n) + ".txt"))) ++n;
  std::string lines;
  for (size_t i = 0; i < runs.size(); ++i) {
    const bool last_of_task = (static_cast<long>(i) + 1) % per_task == 0 || i + 1 == runs.size();
    lines += std::to_string(runs[i]->index) + (last_of_task ? "\n" : " ");
  }
  const fs::path list = fs::absolute(slurm / ("submission_" + std::to_string(n) + ".txt"));
  WriteAtomically(list, lines);
  return list;
}

// The batch's Slurm jobs (slurm/jobs.txt) still queued or running, as squeue lists them; empty
// when none is (or there is no squeue: then none can be).
std::string QueuedJobs(const fs::path& dir) {
  std::ifstream jobs(dir / "slurm" / "jobs.txt");
  std::set<std::string> ours;
  for (std::string what, id; jobs >> what >> id;) ours.insert(id);
  if (ours.empty()) return "";
  // Every queued job, ours picked out: squeue -j refuses ids it has forgotten (ended ones).
  std::string all;
  try {
    all = Capture("squeue -h -o '%i %T %R'");
  } catch (const std::runtime_error&) {
    return "";  // no Slurm here: nothing of ours can be queued
  }
  std::istringstream lines(all);
  std::string queued;
  for (std::string line; std::getline(lines, line);) {
    const std::string id = line.substr(0, line.find_first_of(" _"));  // an array task: 123_4 or 123_[5-9]
    if (ours.count(id)) queued += line + "\n";
  }
  return queued;
}

std::string JobId(const std::string& sbatch_output) { return sbatch_output.substr(0, sbatch_output.find_first_of(";\n")); }

int Submit(const fs::path& out, const BatchOptions& o, const std::string& self,
           const std::vector<const PlannedRun*>& runs) {
  const long per_task = RunsPerTask(o, runs.size());
  const fs::path slurm = fs::absolute(out / "slurm");
  fs::create_directories(slurm);
  const std::string dir = ShellWord(fs::absolute(out).string());
  // The task list is the script's argument: one script for every submission.
  WriteScript(slurm / "task.sh", "exec " + ShellWord(self) + " campaign task " + dir + " \"$1\" \"$SLURM_ARRAY_TASK_ID\"");
  WriteScript(slurm / "collect.sh", "exec " + ShellWord(self) + " campaign collect " + dir);
  std::string options;
  for (const std::string& s : o.slurm_options) options.append(" ").append(ShellWord(s));
  std::string array_id;
  const long tasks = (static_cast<long>(runs.size()) + per_task - 1) / per_task;
  if (!runs.empty()) {
    const fs::path list = WriteTaskList(slurm, runs, per_task);
    const fs::path log = slurm / (list.stem().string() + "_task_%a.out");
    array_id = JobId(Capture("sbatch --parsable --job-name=heli-campaign --cpus-per-task=1 --array=0-" +
                             std::to_string(tasks - 1) + " --output=" + ShellWord(log.string()) + options + " " +
                             ShellWord((slurm / "task.sh").string()) + " " + ShellWord(list.string())));
  }
  const std::string after = array_id.empty() ? "" : " --dependency=afterany:" + array_id;
  const std::string collect_id =
      JobId(Capture("sbatch --parsable --job-name=heli-campaign-collect --cpus-per-task=1" + after + " --output=" +
                    ShellWord((slurm / "collect.out").string()) + options + " " + ShellWord((slurm / "collect.sh").string())));
  // Appended: `status` and the next submission see every submission's jobs.
  const std::string earlier = ReadText(slurm / "jobs.txt");
  WriteAtomically(slurm / "jobs.txt",
                  earlier + (array_id.empty() ? "" : "array " + array_id + "\n") + "collect " + collect_id + "\n");
  std::printf("submitted %zu runs as job array %s (%ld tasks of up to %ld runs), collected by job %s once it ends: "
              "heli-hil campaign status %s\n",
              runs.size(), array_id.empty() ? "(none)" : array_id.c_str(), tasks, per_task, collect_id.c_str(),
              out.c_str());
  return 0;
}

// The runs on line `task` of `task_list`.
std::vector<long> TaskRuns(const std::string& task_list, long task) {
  std::ifstream list(task_list);
  std::string line;
  bool found = false;
  for (long n = 0; !found && std::getline(list, line); ++n) found = n == task;
  std::istringstream words(found ? line : "");
  std::vector<long> indices;
  for (long i = 0; words >> i;) indices.push_back(i);
  if (indices.empty()) throw config::ConfigError({task_list + ": no line " + std::to_string(task) + " of runs"});
  return indices;
}

}  // namespace

std::string RunFolderName(long index) {
  char name[32];
  std::snprintf(name, sizeof name, "run_%04ld", index);
  return name;
}

int RunBatch(const std::vector<PlannedRun>& plan, const BatchOptions& o, const std::string& self, ValidateFn validate) {
  if (o.backend != "local" && o.backend != "slurm") {
    throw config::ConfigError({"--backend " + o.backend + ": expected local or slurm"});
  }
  if (plan.empty()) throw config::ConfigError({"a batch of no runs"});
  for (const PlannedRun& r : plan) {  // every run's configuration before anything runs
    try {
      validate(r.scenario, r.sets);
    } catch (const config::ConfigError& e) {
      std::vector<std::string> problems;
      for (const std::string& p : e.problems()) problems.push_back(o.origin + ": " + RunFolderName(r.index) + ": " + p);
      throw config::ConfigError(problems);
    }
  }
  const fs::path out = hil::OutputFolder(o.out);
  PrepareFolder(out, PlanJson(plan));
  // Runs still queued or flying would be started a second time beside themselves.
  if (const std::string queued = QueuedJobs(out); !queued.empty()) {
    throw config::ConfigError({"--out " + out.string() + ": its Slurm jobs are still queued or running (wait, or "
                               "scancel them, then run the same command again):\n" + queued});
  }
  const std::vector<const PlannedRun*> missing = Missing(out, plan);
  if (o.backend == "slurm") return Submit(out, o, self, missing);
  const int parallel = JobsOrCores(o.jobs);
  std::printf("%zu of %zu runs to do, %d at a time, in %s\n", missing.size(), plan.size(), parallel, out.c_str());
  RunHere(out, self, missing, parallel);
  if (const int signal_number = hil::StopSignal()) {
    std::printf("stopped by %s: %zu of %zu runs still to do; the same command again runs them (%s)\n",
                hil::SignalName(signal_number).c_str(), Missing(out, plan).size(), plan.size(), out.c_str());
    return hil::StoppedExitCode(signal_number);
  }
  return CollectBatch(out.string());
}

int RunBatchTask(const std::string& dir, const std::string& task_list, long task, const std::string& self) {
  const std::vector<PlannedRun> plan = ReadPlan(dir);
  int exit_code = 0;  // one after another; the first failure's exit code is the task's
  for (const long i : TaskRuns(task_list, task)) {
    if (i < 0 || i >= static_cast<long>(plan.size())) {
      throw config::ConfigError({task_list + ": run " + std::to_string(i) + " is not a run of " + dir});
    }
    const PlannedRun& r = plan[static_cast<size_t>(i)];
    if (ReadRunMetrics(fs::path(dir) / RunFolderName(r.index))) continue;  // done already: not run twice
    if (const int signal_number = hil::StopSignal()) return hil::StoppedExitCode(signal_number);  // scancel
    RunHere(dir, self, {&r}, 1);
    const int run_exit = ReadExitCode(fs::path(dir) / (RunFolderName(r.index) + ".exit")).value_or(4);
    if (exit_code == 0) exit_code = run_exit;
  }
  return exit_code;
}

int CollectBatch(const std::string& dir) {
  const fs::path out(dir);
  const std::vector<PlannedRun> plan = ReadPlan(out);
  RunMetrics metrics;  // read once, for every table
  for (const PlannedRun& r : plan) metrics.push_back(ReadRunMetrics(out / RunFolderName(r.index)));
  const bool all_measured = WriteSummary(out, plan, metrics);
  const std::vector<ScenarioGroup> groups = GroupByScenario(plan);
  std::vector<const std::vector<hil::Criterion>*> criteria(plan.size());  // each run's own scenario's
  for (const ScenarioGroup& g : groups) {
    for (const size_t i : g.runs) criteria[i] = &g.criteria;
  }
  long passed = 0;
  for (const std::optional<nlohmann::json>& run : metrics) passed += run && (*run)["pass"].get<bool>() ? 1 : 0;
  const Interval ci = ClopperPearson(passed, static_cast<long>(plan.size()));
  std::printf("%zu runs: %ld passed every criterion (95 %% interval of the rate [%.3f, %.3f])\n", plan.size(), passed,
              ci.low, ci.high);
  WriteStatistics(out, metrics, groups);
  WriteCampaignReport(out, plan, metrics, criteria);
  std::printf("per run: %s\nper metric: %s\nreport: %s\n", (out / "summary.csv").c_str(),
              (out / "statistics.csv").c_str(), (out / "index.html").c_str());
  if (!all_measured) return 4;
  return passed == static_cast<long>(plan.size()) ? 0 : 1;
}

int BatchStatus(const std::string& dir) {
  const std::vector<PlannedRun> plan = ReadPlan(dir);
  int done = 0, failed = 0, stopped = 0, flying = 0, waiting = 0;
  for (const PlannedRun& r : plan) {
    const fs::path run = fs::path(dir) / RunFolderName(r.index);
    const std::optional<int> exit_code = ReadExitCode(run.string() + ".exit");
    if (ReadRunMetrics(run)) ++done;
    else if (exit_code && (*exit_code == hil::StoppedExitCode(SIGINT) || *exit_code == hil::StoppedExitCode(SIGTERM))) ++stopped;
    else if (exit_code) ++failed;
    else if (fs::exists(hil::PartialFolder(run))) ++flying;  // a run writes its folder beside it first
    else ++waiting;
  }
  std::printf("%s: %zu runs: %d done, %d failed (no metrics: see run_NNNN.log), %d stopped by a signal, %d under way "
              "or killed mid-way, %d not yet run\n",
              dir.c_str(), plan.size(), done, failed, stopped, flying, waiting);
  if (fs::exists(fs::path(dir) / "slurm" / "jobs.txt")) {
    const std::string queued = QueuedJobs(dir);
    std::printf("slurm jobs: %s\n", queued.empty() ? "none queued or running" : "");
    if (!queued.empty()) std::printf("%s", queued.c_str());
  }
  return 0;
}

}  // namespace heli::campaign

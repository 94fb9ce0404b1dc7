#include "app/run_command.h"

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>

#include "app/run_tools.h"
#include "core/config.h"
#include "hil/metrics.h"
#include "hil/realtime.h"
#include "hil/run_config.h"
#include "hil/simulation.h"
#include "hil/stop.h"
#include "hil/telemetry.h"
#include "link/net.h"
#include "report/run_report.h"

namespace heli::app {
namespace {

namespace fs = std::filesystem;
using heli::hil::RunConfig;

// The link's options make sense only with the on-board computer behind it, at an address.
void CheckLinkOptions(const RunOptions& options, const RunConfig& config) {
  std::vector<std::string> problems;
  const bool remote = config.onboard != "in_process";
  for (const auto& [given, name] : {std::pair{!options.listen.empty(), "--listen"}, {options.external, "--external"},
                                    {!options.onboard_program.empty(), "--onboard-program"}}) {
    if (given && !remote) problems.push_back(std::string(name) + ": needs --onboard lockstep or realtime (or the scenario's onboard key)");
  }
  if (options.external && !options.onboard_program.empty()) {
    problems.push_back("--external and --onboard-program: one starts no on-board program, the other names one");
  }
  if (!options.listen.empty()) {
    try {
      heli::link::ParseEndpoint(options.listen);
    } catch (const heli::link::LinkError& e) {
      problems.push_back(std::string("--listen ") + e.what());
    }
  }
  if (!problems.empty()) throw heli::config::ConfigError(problems);
}

// A folder may be replaced only if it is absent or a previous run folder: --out must never
// delete a user's files.
void CheckReplaceable(const fs::path& out) {
  if (!fs::exists(out)) return;
  const bool run_folder = fs::is_directory(out) && fs::exists(out / "config.yaml") &&
                          (fs::exists(out / "telemetry.csv") || fs::exists(out / "metrics.json"));
  if (!run_folder) {
    throw heli::config::ConfigError({"--out " + out.string() + ": exists and is not a heli-hil run folder (left untouched)"});
  }
}

// The wall-clock time per stage: timing.json and the --timing report. Kept out of metrics.json,
// which is part of the run's bit-identical results. With render and vision on their own
// thread, the loop's stages and its wait for vision add up to the total, and the vision
// thread's two stages are beside them.
std::vector<std::pair<const char*, double>> StageSeconds(const heli::hil::StageTimes& t) {
  std::vector<std::pair<const char*, double>> stages = {
      {"sensors", t.sensors}, {"control", t.control}, {"link", t.link}, {"dynamics", t.dynamics}, {"telemetry", t.telemetry}};
  if (t.threaded) {
    stages.emplace_back("vision_wait", t.vision_wait);
  } else {
    stages.insert(stages.begin() + 1, {{"render", t.render}, {"vision", t.vision}});
  }
  double accounted = 0;
  for (const auto& [name, seconds] : stages) accounted += seconds;
  stages.emplace_back("other", t.total - accounted);
  return stages;
}

std::string TimingJson(const heli::hil::RunOutcome& outcome, double simulated_s) {
  const heli::hil::StageTimes& t = outcome.times;
  nlohmann::ordered_json j;
  j["renderer"] = outcome.gl_renderer;
  j["vision_thread"] = t.threaded;
  j["stages_s"] = nlohmann::ordered_json::object();
  for (const auto& [name, seconds] : StageSeconds(t)) j["stages_s"][name] = seconds;
  if (t.threaded) j["vision_thread_s"] = {{"render", t.render}, {"vision", t.vision}};
  j["fields"] = {{"drawing", t.drawn.drawing == heli::hil::FieldDrawing::kWhole ? "whole" : "windowed"},
                 {"drawn", t.drawn.fields},
                 {"pixels_drawn_share", t.drawn.Share()},
                 {"passes_per_field", t.drawn.PerField(t.drawn.passes)},
                 {"sub_exposures_per_field", t.drawn.SubExposuresPerField()}};
  if (!outcome.realtime_stages_json.empty()) {
    j["realtime_scheduling"] = outcome.realtime_scheduling;
    j["realtime_stages"] = nlohmann::ordered_json::parse(outcome.realtime_stages_json);
  }
  j["total_s"] = t.total;
  j["simulated_s"] = simulated_s;
  j["real_time_factor"] = t.total > 0 ? simulated_s / t.total : 0.0;
  return j.dump(2) + "\n";
}

void PrintTiming(const heli::hil::RunOutcome& outcome, double simulated_s) {
  const heli::hil::StageTimes& t = outcome.times;
  std::printf("timing (%s%s):\n", outcome.gl_renderer.c_str(), t.threaded ? "; render and vision on their own thread" : "");
  for (const auto& [name, seconds] : StageSeconds(t)) {
    std::printf("  %-12s %9.3f s  %5.1f %%\n", name, seconds, 100.0 * seconds / t.total);
  }
  if (t.threaded) {
    std::printf("  vision thread: render %.3f s (%.1f %%), vision %.3f s (%.1f %%)\n", t.render,
                100.0 * t.render / t.total, t.vision, 100.0 * t.vision / t.total);
  }
  std::printf("  fields: %ld drawn %s, %.1f %% of their pixels, %.2f passes and %.2f sub-exposures a field\n",
              t.drawn.fields, t.drawn.drawing == heli::hil::FieldDrawing::kWhole ? "whole" : "as the vision sensor asked",
              100.0 * t.drawn.Share(), t.drawn.PerField(t.drawn.passes), t.drawn.SubExposuresPerField());
  std::printf("  total        %9.3f s for %.1f s simulated: real-time factor %.2f\n", t.total, simulated_s,
              simulated_s / t.total);
  if (outcome.realtime_stages_json.empty()) return;
  const heli::hil::Metrics& m = outcome.metrics;
  std::printf("paced to the wall clock (loop thread %s): %.0f ticks, %.0f past their deadline (%.2f %%); start "
              "late by %.3f ms at the 99th percentile, %.3f ms at most\n",
              outcome.realtime_scheduling.c_str(), m.at("realtime_ticks").value_or(0.0), m.at("realtime_deadline_misses").value_or(0.0), m.at("realtime_deadline_miss_percent").value_or(0.0),
              m.at("realtime_lateness_p99_ms").value_or(0.0), m.at("realtime_lateness_max_ms").value_or(0.0));
  std::printf("  %-12s %8s %9s %9s %9s %8s\n", "stage", "calls", "mean ms", "p99 ms", "max ms", "misses");
  const nlohmann::ordered_json stages = nlohmann::ordered_json::parse(outcome.realtime_stages_json);
  for (const auto& [name, s] : stages.items()) {
    std::printf("  %-12s %8ld %9.3f %9.3f %9.3f %8ld\n", name.c_str(), s["calls"].get<long>(), s["mean_ms"].get<double>(),
                s["p99_ms"].get<double>(), s["max_ms"].get<double>(), s["misses"].get<long>());
  }
}

// Said also with --quiet: the real-time tests skip on this line (the verdict stands).
void WarnOfAStolenHost(const heli::hil::Metrics& metrics, const std::vector<heli::hil::Verdict>& verdicts) {
  const std::optional<double> steal = heli::hil::HostStealExplainingFailures(metrics, verdicts);
  if (!steal) return;
  std::printf("heli-hil: only wall-clock criteria failed, and the host stole %.0f %% of the CPU during this paced "
              "run (steal time): they measure the host, not the loop\n",
              *steal);
}

// On a terminal: simulated time, real-time factor and the time left, redrawn in place.
heli::hil::ProgressCallback ProgressLine(double duration_s) {
  return [duration_s, last_wall_s = -1.0](double simulated_s, double wall_s) mutable {
    if (wall_s - last_wall_s < 0.25 && simulated_s < duration_s) return;
    last_wall_s = wall_s;
    const double factor = wall_s > 0 ? simulated_s / wall_s : 0.0;
    std::fprintf(stderr, "\r\033[K  t %6.1f / %.1f s   %5.2fx real time   %4.0f s left", simulated_s, duration_s,
                 factor, factor > 0 ? (duration_s - simulated_s) / factor : 0.0);
    if (simulated_s >= duration_s) std::fprintf(stderr, "\r\033[K");
  };
}

}  // namespace

int RunCommand(const RunOptions& options, const std::string& onboard_executable) {
  std::vector<std::string> sets = options.sets;
  if (options.seed) sets.insert(sets.begin(), "seed=" + std::to_string(*options.seed));
  if (!options.onboard.empty()) sets.push_back("onboard=" + options.onboard);
  if (!options.render.empty()) sets.push_back("render=" + options.render);
  const RunConfig config = heli::hil::LoadRunConfig(options.scenario, sets);
  heli::hil::CheckCriteriaNames(config.criteria, options.scenario);
  CheckLinkOptions(options, config);

  const fs::path out =
      options.out.empty() ? fs::path("runs") / fs::path(options.scenario).stem() : heli::hil::OutputFolder(options.out);
  // Written beside the target and moved in place at the end: no half-written run folder.
  CheckReplaceable(out);
  const fs::path partial = heli::hil::PartialFolder(out);
  fs::remove_all(partial);
  fs::create_directories(partial);
  heli::hil::RunOutcome outcome;
  bool all_pass = true;
  try {
    heli::hil::WriteTextFile(partial / "config.yaml", heli::hil::ResolvedYaml(config));
    const bool terminal = !options.quiet && isatty(STDERR_FILENO);
    heli::hil::LoopOptions loop;
    if (terminal) loop.progress = ProgressLine(config.duration_s);
    loop.video = options.video;
    loop.single_thread = options.single_thread;
    loop.realtime = options.realtime;
    if (!options.listen.empty()) loop.remote.listen = options.listen;
    if (!options.external) {
      loop.remote.onboard_executable = options.onboard_program.empty() ? onboard_executable : options.onboard_program;
    }
    loop.stop_signal = heli::hil::StopSignal;
    outcome = heli::hil::RunClosedLoop(config, partial.string(), loop);
    const auto verdicts = heli::hil::Judge(config.criteria, outcome.metrics);
    heli::hil::WriteTextFile(partial / "metrics.json",
                             heli::hil::MetricsJson(outcome.metrics, verdicts, heli::hil::EndingOf(outcome)));
    heli::hil::WriteTextFile(partial / "timing.json", TimingJson(outcome, outcome.metrics.at("simulated_s").value_or(0.0)));
    try {
      heli::report::WriteReport(partial);
    } catch (const std::runtime_error& e) {  // the run's records stand without their plots
      std::fprintf(stderr, "heli-hil: report not drawn: %s\n", e.what());
    }
    PrintVerdicts(verdicts, options.quiet);
    for (const auto& v : verdicts) all_pass = all_pass && v.pass;
    WarnOfAStolenHost(outcome.metrics, verdicts);
  } catch (...) {
    fs::remove_all(partial);
    throw;
  }
  fs::remove_all(out);
  fs::rename(partial, out);
  if (options.timing) PrintTiming(outcome, outcome.metrics.at("simulated_s").value_or(0.0));
  std::printf("run folder: %s\n", out.string().c_str());
  std::fflush(stdout);
  if (outcome.stop_signal) {
    std::fprintf(stderr, "heli-hil: %s: the metrics of the part flown are in %s (\"complete\": false)\n",
                 heli::hil::EndingOf(outcome).reason.c_str(), (out / "metrics.json").c_str());
    return heli::hil::StoppedExitCode(outcome.stop_signal);
  }
  if (outcome.diverged) {
    std::fprintf(stderr, "heli-hil: %s (telemetry kept up to that point)\n", outcome.divergence.c_str());
    return kExitDiverged;
  }
  if (outcome.link_lost) {
    std::fprintf(stderr, "heli-hil: link: %s (telemetry kept up to that point)\n", outcome.link_error.c_str());
    return kExitLinkLost;
  }
  return all_pass ? 0 : kExitCriteriaFailed;
}


}  // namespace heli::app

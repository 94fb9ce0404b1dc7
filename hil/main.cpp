// heli-hil: the command line of the closed-loop simulator.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "campaign/campaign.h"
#include "campaign/montecarlo.h"
#include "campaign/envelope.h"
#include "campaign/sweep.h"
#include "core/config.h"
#include "analysis/margins.h"
#include "hil/metrics.h"
#include "hil/realtime.h"
#include "analysis/plant_tools.h"
#include "hil/render_tool.h"
#include "hil/report.h"
#include "hil/run_tools.h"
#include "hil/run_config.h"
#include "hil/simulation.h"
#include "hil/stop.h"
#include "analysis/step_tool.h"
#include "analysis/validation_report.h"
#include "hil/telemetry.h"
#include "link/net.h"
#include "scenes/renderer.h"
#include "sim/trim.h"

namespace {

namespace fs = std::filesystem;
using heli::hil::RunConfig;

constexpr int kExitCriteriaFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitDiverged = 3;
constexpr int kExitInternalError = 4;
constexpr int kExitLinkLost = 5;

struct RunOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> sets;
  bool timing{false};
  bool quiet{false};
  bool video{false};
  bool single_thread{false};
  bool realtime{false};
  std::string onboard;   ///< in_process, lockstep or realtime (overrides the scenario's)
  std::string render;    ///< windowed or full (overrides the scenario's)
  std::string listen;    ///< the link's address
  std::string onboard_program;  ///< started with --connect (default: heli-hil-onboard beside heli-hil)
  bool external{false};  ///< wait for a heli-hil-onboard started elsewhere
};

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
              outcome.realtime_scheduling.c_str(), m.at("realtime_ticks"), m.at("realtime_deadline_misses"), m.at("realtime_deadline_miss_percent"),
              m.at("realtime_lateness_p99_ms"), m.at("realtime_lateness_max_ms"));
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

int Run(const RunOptions& options, const std::string& onboard_executable) {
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
    heli::hil::WriteTextFile(partial / "timing.json", TimingJson(outcome, outcome.metrics.at("simulated_s")));
    try {
      heli::hil::WriteReport(partial);
    } catch (const std::runtime_error& e) {  // the run's records stand without their plots
      std::fprintf(stderr, "heli-hil: report not drawn: %s\n", e.what());
    }
    heli::hil::PrintVerdicts(verdicts, options.quiet);
    for (const auto& v : verdicts) all_pass = all_pass && v.pass;
    WarnOfAStolenHost(outcome.metrics, verdicts);
  } catch (...) {
    fs::remove_all(partial);
    throw;
  }
  fs::remove_all(out);
  fs::rename(partial, out);
  if (options.timing) PrintTiming(outcome, outcome.metrics.at("simulated_s"));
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

// A sweep variant's configuration, loaded as `run` would (ConfigError when bad).
void ValidateVariant(const std::string& scenario, const std::vector<std::string>& sets) {
  heli::hil::CheckCriteriaNames(heli::hil::LoadRunConfig(scenario, sets).criteria, scenario);
}

// The options of every batch of runs (campaign, sweep, montecarlo): where and how it runs.
void AddBatchOptions(CLI::App* cmd, heli::campaign::BatchOptions& o, const std::string& default_out) {
  cmd->add_option("--out", o.out, "batch folder (default: " + default_out + "); the same command on it again runs only "
                                  "the runs without metrics");
  cmd->add_option("--jobs", o.jobs, "local: runs at once (default: one per core)")->check(CLI::Range(1, 256));
  cmd->add_option("--backend", o.backend, "local (processes here) or slurm (a job array, sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}));
  cmd->add_option("--slurm-option", o.slurm_options,
                  "an sbatch option for every job, as it is (--partition=P, --time=10, --account=A)");
  cmd->add_option("--runs-per-task", o.runs_per_task,
                  "slurm: runs one array task flies in turn (default 1, or as many as Slurm's array limit needs)")
      ->check(CLI::Range(1, 1000000));
}

std::string SelfExecutable(const char* argv0) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(argv0) : self.string();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heli-hil: closed-loop simulator for vision-based helicopter hover stabilization"};
  app.require_subcommand(1);
  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "run a scenario and judge its criteria");
  run_cmd->add_option("scenario", run.scenario, "scenario file (YAML)")->required();
  run_cmd->add_option("--out", run.out, "run folder (default: runs/<scenario name>)");
  run_cmd->add_option("--seed", run.seed, "scenario seed (overrides the file's)");
  run_cmd->add_option("--set", run.sets, "override a parameter: path=value (e.g. vision.tracking.min_peak=0.7)");
  run_cmd->add_flag("--timing", run.timing, "print time per stage and the real-time factor");
  run_cmd->add_flag("--quiet", run.quiet, "print only failed criteria and the run folder");
  run_cmd->add_flag("--single-thread", run.single_thread,
                    "render and vision in line with the loop, not on a thread of their own (the same results)");
  run_cmd->add_flag("--video", run.video, "camera.mp4: the fields vision took, with its windows and features drawn in");
  run_cmd->add_flag("--realtime", run.realtime, "pace the loop to the wall clock; deadline misses and jitter per stage");
  run_cmd->add_option("--render", run.render,
                      "draw what the vision sensor reads of each field (windowed, the default: the same results) "
                      "or every field whole (full)")
      ->check(CLI::IsMember({"windowed", "full"}));
  run_cmd->add_option("--onboard", run.onboard,
                      "the on-board computer in this process (in_process), or heli-hil-onboard in lockstep or realtime")
      ->check(CLI::IsMember({"in_process", "lockstep", "realtime"}));
  run_cmd->add_option("--listen", run.listen, "the link's address, HOST:PORT (default 127.0.0.1, any free port)");
  run_cmd->add_option("--onboard-program", run.onboard_program,
                      "the on-board program to start, given --connect HOST:PORT (default: heli-hil-onboard)");
  run_cmd->add_flag("--external", run.external,
                    "start no heli-hil-onboard: wait for one to connect (heli-hil-onboard --connect HOST:PORT)");

  heli::campaign::SweepOptions sweep;
  CLI::App* scenario_sweep_cmd = app.add_subcommand(
      "sweep", "run every combination of swept values of a scenario (a batch: here or on Slurm, resumable)");
  scenario_sweep_cmd->add_option("scenario", sweep.scenario, "scenario file (YAML)")->required();
  scenario_sweep_cmd->add_option("--set", sweep.sets,
                                 "a swept parameter: path=v1,v2,... (several: every combination)")->required();
  scenario_sweep_cmd->add_option("--seed", sweep.seed, "scenario seed for every variant (overrides the file's)");
  AddBatchOptions(scenario_sweep_cmd, sweep.batch, "runs/<scenario>_sweep");

  heli::campaign::EnvelopeOptions envelope;
  CLI::App* envelope_cmd = app.add_subcommand(
      "envelope", "fly a scenario over heights x wind speeds x wind directions (a batch: here or on Slurm, "
                  "resumable) and chart where it holds ADS-33E's hover boxes");
  envelope_cmd->add_option("scenario", envelope.scenario, "scenario file (YAML)")->required();
  envelope_cmd->add_option("--altitudes", envelope.altitudes_m, "hover heights [m], e.g. 2,20,60,120")
      ->delimiter(',')->required();
  envelope_cmd->add_option("--winds", envelope.winds_kt, "steady wind speeds [kt], each with Dryden turbulence of that W20")
      ->delimiter(',')->required();
  envelope_cmd->add_option("--directions", envelope.directions, "wind directions, evenly round from the nose (default 8)");
  envelope_cmd->add_option("--seed", envelope.seed, "scenario seed for every run (overrides the file's)");
  envelope_cmd->add_option("--set", envelope.sets, "override a parameter for every run: path=value");
  AddBatchOptions(envelope_cmd, envelope.batch, "runs/<scenario>_envelope");

  heli::campaign::CampaignOptions campaign;
  CLI::App* campaign_cmd = app.add_subcommand(
      "campaign", "run a campaign file: a scenario with its parameters dispersed, resumable; pass rates with intervals");
  campaign_cmd->add_option("file", campaign.file, "campaign file (YAML, campaigns/*.yaml)");
  campaign_cmd->add_option("--runs", campaign.runs, "number of runs (instead of the file's)")->check(CLI::Range(1, 1000000));
  campaign_cmd->add_option("--set", campaign.sets, "override a parameter for every run: path=value");
  AddBatchOptions(campaign_cmd, campaign.batch, "runs/<campaign name>");
  std::string campaign_dir, task_list;
  long task = 0;
  CLI::App* campaign_status_cmd =
      campaign_cmd->add_subcommand("status", "how far a batch folder (campaign, sweep, montecarlo) is: done, failed, to run; its Slurm jobs");
  campaign_status_cmd->add_option("dir", campaign_dir, "batch folder")->required();
  CLI::App* campaign_collect_cmd =
      campaign_cmd->add_subcommand("collect", "a batch folder's tables and report from what its runs left");
  campaign_collect_cmd->add_option("dir", campaign_dir, "batch folder")->required();
  CLI::App* campaign_task_cmd =
      campaign_cmd->add_subcommand("task", "what a Slurm array task does: the runs on line N of a task list");
  campaign_task_cmd->group("");  // internal
  campaign_task_cmd->add_option("dir", campaign_dir, "batch folder")->required();
  campaign_task_cmd->add_option("list", task_list, "a submission's task list")->required();
  campaign_task_cmd->add_option("task", task, "its line")->required()->check(CLI::NonNegativeNumber);

  heli::campaign::MonteCarloOptions montecarlo;
  CLI::App* montecarlo_cmd = app.add_subcommand(
      "montecarlo", "run a scenario with N seeds (a batch: here or on Slurm, resumable); statistics per metric");
  montecarlo_cmd->add_option("scenario", montecarlo.scenario, "scenario file (YAML)")->required();
  montecarlo_cmd->add_option("--runs", montecarlo.runs, "number of runs (seeds)")->required();
  montecarlo_cmd->add_option("--seed", montecarlo.seed, "first seed (default: the scenario's)");
  montecarlo_cmd->add_option("--set", montecarlo.sets, "override a parameter for every run: path=value");
  AddBatchOptions(montecarlo_cmd, montecarlo.batch, "runs/<scenario>_montecarlo");

  heli::analysis::MarginsOptions margins;
  CLI::App* tune_cmd = app.add_subcommand("tune", "tools to tune the control laws");
  tune_cmd->require_subcommand(1);
  CLI::App* margins_cmd = tune_cmd->add_subcommand(
      "margins", "gain and phase margins of the linearized loop, broken at each actuator in turn");
  margins_cmd->add_option("--speed-kt", margins.speed_kt, "hover in a wind of this speed, 0..40 [kt]");
  CLI::Option* height_opt =
      margins_cmd->add_option("--height-m", margins.height_m, "the gains as scheduled at this height over the ground [m]");
  margins_cmd->add_flag("--schedule", margins.schedule, "the margins at each of the gain schedule's points")
      ->excludes(height_opt);
  margins_cmd->add_option("--format", margins.format, "text or json");
  margins_cmd->add_option("--set", margins.sets, "override: plant path=value, or control.path=value");

  heli::analysis::StepOptions step;
  CLI::App* step_cmd = tune_cmd->add_subcommand("step", "the closed loop's response to a step of one command, with a plot");
  step_cmd->add_option("--axis", step.axis, "north, east, height or heading")->required();
  step_cmd->add_option("--size", step.size, "the step [m or deg] (default 1 m, 10 deg)");
  step_cmd->add_option("--scenario", step.scenario, "the hover to start from (default scenarios/hover.yaml)");
  step_cmd->add_option("--out", step.out, "folder (default runs/step_<axis>)");
  step_cmd->add_option("--set", step.sets, "override a parameter as for run");

  heli::analysis::PlantToolOptions plant_options;
  auto add_plant_options = [&plant_options](CLI::App* cmd) {
    cmd->add_option("--speed-kt", plant_options.speed_kt, "horizontal true airspeed, 0..140 [kt]");
    cmd->add_option("--climb-mps", plant_options.climb_mps, "climb rate through the air, -5..15 [m/s]");
    cmd->add_option("--sideslip-deg", plant_options.sideslip_deg, "sideslip, positive: air from the right [deg]");
    cmd->add_option("--altitude-m", plant_options.altitude_m, "height above the ground elevation [m]");
    cmd->add_option("--mass-kg", plant_options.mass_kg, "gross mass [kg] (default: sim/bo105.yaml)");
    cmd->add_option("--height-agl-m", plant_options.height_agl_m,
                    "CG height above ground for the ground effect [m] (default: out of ground effect)");
    cmd->add_option("--format", plant_options.format, "text or json");
    cmd->add_option("--set", plant_options.sets, "plant parameter override: path=value (e.g. mass.ixx=1500)");
  };
  CLI::App* trim_cmd = app.add_subcommand("trim", "solve the trim (KINSOL) and print controls and attitudes");
  add_plant_options(trim_cmd);
  CLI::App* sweep_cmd = app.add_subcommand("trim-sweep", "trim over a speed range; table, CSV and a plot of the trim curves");
  add_plant_options(sweep_cmd);
  sweep_cmd->add_option("--to-kt", plant_options.to_kt, "last speed [kt] (from --speed-kt)");
  sweep_cmd->add_option("--step-kt", plant_options.step_kt, "speed step [kt]");
  sweep_cmd->add_option("--csv", plant_options.csv, "write the table as CSV");
  sweep_cmd->add_option("--plot", plant_options.plot, "write the trim curves as PNG");
  CLI::App* linearize_cmd = app.add_subcommand("linearize", "linear 8-state model about the trim (Padfield layout)");
  add_plant_options(linearize_cmd);
  linearize_cmd->add_flag("--full", plant_options.full,
                          "also the model with servo, flapping, inflow and engine states");
  linearize_cmd->add_flag("--parts", plant_options.parts,
                          "also each derivative's shares: main rotor, tail rotor, fuselage, tailplane, fin");
  heli::analysis::ValidateOptions validate;
  CLI::App* validate_cmd = app.add_subcommand(
      "validate", "the plant against Helisim's BO 105 derivatives and modes (0-140 kt) and the flight-test trims: a report");
  validate_cmd->add_option("--out", validate.out, "report folder (default runs/validation)");
  validate_cmd->add_option("--set", validate.sets, "plant parameter override: path=value (another configuration)");
  heli::hil::RenderToolOptions render;
  CLI::App* render_cmd = app.add_subcommand("render", "render a scene from a pose as the camera delivers it (PNG)");
  render_cmd->add_option("--scene", render.scene, "scene file (scenes/*.yaml)")->required();
  render_cmd->add_option("--pose", render.pose, "N,E,H,roll_deg,pitch_deg,yaw_deg of the helicopter (H: CG above ground)")
      ->required();
  render_cmd->add_option("--out", render.out, "PNG file")->required();
  render_cmd->add_flag("--frame", render.frame, "both fields interleaved into the 756x576 frame");
  render_cmd->add_flag("--radiance", render.radiance, "the rendered radiance, before the CCD and frame grabber");
  render_cmd->add_option("--seed", render.seed, "scene and noise seed");
  render_cmd->add_option("--set", render.sets, "override a parameter as for run (e.g. camera.effects.gain=1.5)");
  heli::hil::CheckOptions check;
  CLI::App* check_cmd = app.add_subcommand("check", "judge a finished run's criteria again on its metrics.json");
  check_cmd->add_option("run_dir", check.run_dir, "run folder")->required();
  check_cmd->add_option("--criteria", check.criteria_from, "take the criteria from this scenario file instead");
  check_cmd->add_option("--set", check.sets, "override a criterion: criteria.N.max=V");
  check_cmd->add_flag("--quiet", check.quiet, "print only failed criteria");
  std::string report_dir;
  CLI::App* report_cmd = app.add_subcommand("report", "redraw a run folder's plots and index.html");
  report_cmd->add_option("run_dir", report_dir, "run folder")->required();
  heli::hil::CompareOptions compare;
  CLI::App* compare_cmd = app.add_subcommand("compare", "two runs' metrics side by side");
  compare_cmd->add_option("run_a", compare.run_a, "run folder A")->required();
  compare_cmd->add_option("run_b", compare.run_b, "run folder B")->required();
  compare_cmd->add_option("--format", compare.format, "text or csv");
  CLI11_PARSE(app, argc, argv);
  // The long-running commands stop cleanly on SIGINT and SIGTERM (hil/stop.h); the others end.
  for (const CLI::App* cmd : {run_cmd, scenario_sweep_cmd, envelope_cmd, campaign_cmd, montecarlo_cmd}) {
    if (cmd->parsed()) heli::hil::InstallStopHandlers();
  }

  try {
    if (run_cmd->parsed()) {
      return Run(run, (fs::path(SelfExecutable(argv[0])).parent_path() / "heli-hil-onboard").string());
    }
    if (margins_cmd->parsed()) return heli::analysis::MarginsCommand(margins);
    if (validate_cmd->parsed()) return heli::analysis::ValidateCommand(validate);
    if (step_cmd->parsed()) return heli::analysis::StepCommand(step);
    if (scenario_sweep_cmd->parsed()) return heli::campaign::SweepCommand(sweep, SelfExecutable(argv[0]), ValidateVariant);
    if (envelope_cmd->parsed()) {
      return heli::campaign::EnvelopeCommand(envelope, SelfExecutable(argv[0]), ValidateVariant);
    }
    if (trim_cmd->parsed()) return heli::analysis::TrimCommand(plant_options);
    if (linearize_cmd->parsed()) return heli::analysis::LinearizeCommand(plant_options);
    if (sweep_cmd->parsed()) return heli::analysis::TrimSweepCommand(plant_options);
    if (render_cmd->parsed()) return heli::hil::RenderCommand(render);
    if (campaign_status_cmd->parsed()) return heli::campaign::BatchStatus(campaign_dir);
    if (campaign_collect_cmd->parsed()) return heli::campaign::CollectBatch(campaign_dir);
    if (campaign_task_cmd->parsed()) {
      return heli::campaign::RunBatchTask(campaign_dir, task_list, task, SelfExecutable(argv[0]));
    }
    if (campaign_cmd->parsed()) {
      if (campaign.file.empty()) {
        throw heli::config::ConfigError({"heli-hil campaign: a campaign file (or: status DIR, collect DIR)"});
      }
      return heli::campaign::CampaignCommand(campaign, SelfExecutable(argv[0]), ValidateVariant);
    }
    if (montecarlo_cmd->parsed()) {
      return heli::campaign::MonteCarloCommand(montecarlo, SelfExecutable(argv[0]), ValidateVariant);
    }
    if (check_cmd->parsed()) return heli::hil::CheckCommand(check);
    if (report_cmd->parsed()) return heli::hil::ReportCommand(report_dir);
    if (compare_cmd->parsed()) return heli::hil::CompareCommand(compare);
  } catch (const heli::config::ConfigError& e) {
    std::fprintf(stderr, "heli-hil: bad input:\n");
    for (const std::string& p : e.problems()) std::fprintf(stderr, "  %s\n", p.c_str());
    return kExitBadInput;
  } catch (const heli::sim::TrimError& e) {
    std::fprintf(stderr, "heli-hil: no trim: %s\n", e.what());
    return kExitBadInput;
  } catch (const heli::link::LinkError& e) {
    std::fprintf(stderr, "heli-hil: link: %s\n", e.what());
    return kExitLinkLost;
  } catch (const heli::scenes::RenderError& e) {
    std::fprintf(stderr, "heli-hil: renderer: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heli-hil: error: %s\n", e.what());
    return kExitInternalError;
  }
  return 0;
}

// heli-hil: the command line of the closed-loop simulator.
// It parses the options and hands each command to its module; it owns no logic of its own.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

#include "analysis/margins.h"
#include "analysis/plant_tools.h"
#include "analysis/sea_motion.h"
#include "analysis/step_tool.h"
#include "analysis/validation_report.h"
#include "app/config_reference.h"
#include "app/render_command.h"
#include "app/run_command.h"
#include "app/run_tools.h"
#include "campaign/campaign.h"
#include "campaign/envelope.h"
#include "campaign/montecarlo.h"
#include "campaign/sweep.h"
#include "core/config.h"
#include "hil/metrics.h"
#include "hil/run_config.h"
#include "hil/stop.h"
#include "link/net.h"
#include "scenes/renderer.h"
#include "sim/trim.h"

namespace {

namespace fs = std::filesystem;
using namespace heli::app;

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
  heli::analysis::SeaMotionOptions sea_motion;
  CLI::App* sea_motion_cmd = app.add_subcommand(
      "sea-motion", "a boat's roll, pitch and heave rate in each sea state of world/sea.yaml, beside the deck limits");
  sea_motion_cmd->add_option("--boat", sea_motion.boat, "a boat of world/boats.yaml");
  sea_motion_cmd->add_option("--seed", sea_motion.seed, "the seas' components");
  sea_motion_cmd->add_option("--duration-s", sea_motion.duration_s, "each record's length [s]");
  sea_motion_cmd->add_option("--sample-hz", sea_motion.sample_hz, "the records' sample rate [Hz]");
  sea_motion_cmd->add_option("--format", sea_motion.format, "text or json");
  heli::analysis::ValidateOptions validate;
  CLI::App* validate_cmd = app.add_subcommand(
      "validate", "the plant against Helisim's BO 105 derivatives and modes (0-140 kt) and the flight-test trims: a report");
  validate_cmd->add_option("--out", validate.out, "report folder (default runs/validation)");
  validate_cmd->add_option("--set", validate.sets, "plant parameter override: path=value (another configuration)");
  heli::app::RenderToolOptions render;
  CLI::App* render_cmd = app.add_subcommand("render", "render a scene from a pose as the camera delivers it (PNG)");
  render_cmd->add_option("--scene", render.scene, "scene file (scenes/*.yaml)")->required();
  render_cmd->add_option("--pose", render.pose, "N,E,H,roll_deg,pitch_deg,yaw_deg of the helicopter (H: CG above ground)")
      ->required();
  render_cmd->add_option("--out", render.out, "PNG file")->required();
  render_cmd->add_flag("--frame", render.frame, "both fields interleaved into the 756x576 frame");
  render_cmd->add_flag("--radiance", render.radiance, "the rendered radiance, before the CCD and frame grabber");
  render_cmd->add_option("--seed", render.seed, "scene and noise seed");
  render_cmd->add_option("--set", render.sets, "override a parameter as for run (e.g. camera.effects.gain=1.5)");
  heli::app::CheckOptions check;
  CLI::App* check_cmd = app.add_subcommand("check", "judge a finished run's criteria again on its metrics.json");
  check_cmd->add_option("run_dir", check.run_dir, "run folder")->required();
  check_cmd->add_option("--criteria", check.criteria_from, "take the criteria from this scenario file instead");
  check_cmd->add_option("--set", check.sets, "override a criterion: criteria.N.max=V");
  check_cmd->add_flag("--quiet", check.quiet, "print only failed criteria");
  std::string report_dir;
  CLI::App* report_cmd = app.add_subcommand("report", "redraw a run folder's plots and index.html");
  report_cmd->add_option("run_dir", report_dir, "run folder")->required();
  heli::app::CompareOptions compare;
  CLI::App* compare_cmd = app.add_subcommand("compare", "two runs' metrics side by side");
  compare_cmd->add_option("run_a", compare.run_a, "run folder A")->required();
  compare_cmd->add_option("run_b", compare.run_b, "run folder B")->required();
  compare_cmd->add_option("--format", compare.format, "text or csv");
  CLI::App* reference_cmd = app.add_subcommand(
      "config-reference", "every configuration key with its type, default, unit, accepted values and meaning (Markdown: "
                          "docs/configuration.md)");
  CLI11_PARSE(app, argc, argv);
  // The long-running commands stop cleanly on SIGINT and SIGTERM (hil/stop.h); the others end.
  for (const CLI::App* cmd : {run_cmd, scenario_sweep_cmd, envelope_cmd, campaign_cmd, montecarlo_cmd}) {
    if (cmd->parsed()) heli::hil::InstallStopHandlers();
  }

  try {
    if (run_cmd->parsed()) {
      return RunCommand(run, (fs::path(SelfExecutable(argv[0])).parent_path() / "heli-hil-onboard").string());
    }
    if (margins_cmd->parsed()) return heli::analysis::MarginsCommand(margins);
    if (validate_cmd->parsed()) return heli::analysis::ValidateCommand(validate);
    if (step_cmd->parsed()) return heli::analysis::StepCommand(step);
    if (scenario_sweep_cmd->parsed()) return heli::campaign::SweepCommand(sweep, SelfExecutable(argv[0]), ValidateVariant);
    if (envelope_cmd->parsed()) {
      return heli::campaign::EnvelopeCommand(envelope, SelfExecutable(argv[0]), ValidateVariant);
    }
    if (trim_cmd->parsed()) return heli::analysis::TrimCommand(plant_options);
    if (sea_motion_cmd->parsed()) return heli::analysis::SeaMotionCommand(sea_motion);
    if (linearize_cmd->parsed()) return heli::analysis::LinearizeCommand(plant_options);
    if (sweep_cmd->parsed()) return heli::analysis::TrimSweepCommand(plant_options);
    if (render_cmd->parsed()) return heli::app::RenderCommand(render);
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
    if (check_cmd->parsed()) return heli::app::CheckCommand(check);
    if (report_cmd->parsed()) return heli::app::ReportCommand(report_dir);
    if (compare_cmd->parsed()) return heli::app::CompareCommand(compare);
    if (reference_cmd->parsed()) return heli::app::ConfigReferenceCommand();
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

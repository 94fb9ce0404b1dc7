#include "analysis/step_tool.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/config.h"
#include "report/plot.h"
#include "hil/run_config.h"
#include "hil/simulation.h"
#include "hil/telemetry.h"

namespace heli::analysis {

using hil::DataDir;
using hil::LoadRunConfig;
using hil::Event;
using hil::OutputFolder;
using hil::ReadCsvColumns;
using hil::RunConfig;
using hil::RunOutcome;
using report::Series;
using report::WritePng;
using hil::WriteTextFile;
namespace {

namespace fs = std::filesystem;

constexpr double kStepAtS = 5.0;     // settled hover before it
constexpr double kDurationS = 30.0;  // long enough to settle
constexpr double kBand = 0.05;       // settling band, of the step

// The telemetry's columns by name.
struct Axis {
  const char* true_column;
  const char* estimate_column;
  const char* unit;
  double default_size;
};

const std::map<std::string, Axis>& Axes() {
  static const std::map<std::string, Axis> axes = {{"north", {"x_true_m", "x_est_m", "m", 1.0}},
                                                   {"east", {"y_true_m", "y_est_m", "m", 1.0}},
                                                   {"height", {"h_true_m", "h_est_m", "m", 1.0}},
                                                   {"heading", {"psi_true_deg", "psi_est_deg", "deg", 10.0}}};
  return axes;
}

}  // namespace

StepFigures StepFiguresOf(const std::vector<double>& t, const std::vector<double>& r) {
  StepFigures f;
  double t10 = -1, t90 = -1, peak = 0, last_outside = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t10 < 0 && r[i] >= 0.1) t10 = t[i];
    if (t90 < 0 && r[i] >= 0.9) t90 = t[i];
    peak = std::max(peak, r[i]);
    if (std::abs(r[i] - 1.0) > kBand) last_outside = t[i];
  }
  f.rise_time_s = t10 >= 0 && t90 >= 0 ? t90 - t10 : t.empty() ? 0 : t.back();
  f.overshoot_pct = std::max(0.0, 100.0 * (peak - 1.0));
  f.settling_time_s = last_outside;
  return f;
}

int StepCommand(const StepOptions& o) {
  const auto axis_it = Axes().find(o.axis);
  if (axis_it == Axes().end()) throw config::ConfigError({"--axis " + o.axis + ": expected north, east, height or heading"});
  const Axis& axis = axis_it->second;
  const double size = o.size != 0 ? o.size : axis.default_size;
  const std::string scenario = o.scenario.empty() ? (fs::path(DataDir()) / "scenarios/hover.yaml").string() : o.scenario;
  std::vector<std::string> sets = o.sets;
  sets.push_back("duration_s=" + std::to_string(kDurationS));
  RunConfig config = LoadRunConfig(scenario, sets);
  config.criteria.clear();
  Event step;
  step.at_s = kStepAtS;
  if (o.axis == "north") step.north_m = config.initial.north_m + size;
  if (o.axis == "east") step.east_m = config.initial.east_m + size;
  if (o.axis == "height") step.altitude_m = config.initial.altitude_m + size;
  if (o.axis == "heading") step.heading_deg = config.initial.heading_deg + size;
  config::ThrowIfAny("--size", step.Validate());
  config.events.push_back(step);

  const fs::path out = o.out.empty() ? fs::path("runs") / ("step_" + o.axis) : OutputFolder(o.out);
  StepFigures f;
  hil::WriteFolderWhole(out, "step.json", "step", [&](const fs::path& partial) {
    const RunOutcome outcome = RunClosedLoop(config, partial.string());
    if (outcome.diverged) throw std::runtime_error("the loop diverged: " + outcome.divergence);
    auto columns = ReadCsvColumns((partial / "telemetry.csv").string());
    for (const char* c : {"t_s", "est_image_t_s", axis.true_column, axis.estimate_column}) {
      if (columns[c].empty()) throw std::runtime_error(std::string("telemetry.csv: no column ") + c);
    }
    const std::vector<double>& t = columns["t_s"];
    const std::vector<double>& y = columns[axis.true_column];
    const std::vector<double>& y_est = columns[axis.estimate_column];
    const std::vector<double>& est_image_t = columns["est_image_t_s"];
    // The reference before the step (telemetry's north and east count from the start point).
    const double ref0 = o.axis == "height" ? config.initial.altitude_m : o.axis == "heading" ? config.initial.heading_deg : 0.0;
    // Normalized from the value at the step.
    double y0 = y.front();
    for (size_t i = 0; i < t.size() && t[i] <= kStepAtS; ++i) y0 = y[i];
    std::vector<double> after_t, after_r;
    Series truth{"true", {}, {}}, estimate{"estimated", {}, {}}, command{"commanded", {}, {}};
    // Heading: the response as the turn from y0, wrapped to +-180 deg (the truth wraps at 180).
    const auto from_y0 = [&](double v) { return o.axis == "heading" ? std::remainder(v - y0, 360.0) : v - y0; };
    for (size_t i = 0; i < t.size(); ++i) {
      truth.x.push_back(t[i]), truth.y.push_back(y0 + from_y0(y[i]));
      if (est_image_t[i] > 0) estimate.x.push_back(t[i]), estimate.y.push_back(y0 + from_y0(y_est[i]));  // once arrived
      command.x.push_back(t[i]), command.y.push_back(t[i] < kStepAtS ? ref0 : ref0 + size);
      if (t[i] >= kStepAtS) after_t.push_back(t[i] - kStepAtS), after_r.push_back(from_y0(y[i]) / size);
    }
    f = StepFiguresOf(after_t, after_r);
    WritePng({{"step of the " + o.axis + " command", "t [s]", o.axis + " [" + axis.unit + "]", {command, truth, estimate}}},
             (partial / "step.png").string(), 1, 900, 420);
    nlohmann::ordered_json j = {{"axis", o.axis}, {"size", size}, {"unit", axis.unit},
                                {"rise_time_s", f.rise_time_s}, {"overshoot_pct", f.overshoot_pct},
                                {"settling_time_s", f.settling_time_s}};
    WriteTextFile(partial / "step.json", j.dump(2) + "\n");
  });
  std::printf("%s step of %g %s: rise time (10-90 %%) %.2f s, overshoot %.1f %%, settling (5 %%) %.2f s\n",
              o.axis.c_str(), size, axis.unit, f.rise_time_s, f.overshoot_pct, f.settling_time_s);
  std::printf("plot and telemetry: %s\n", out.string().c_str());
  return 0;
}

}  // namespace heli::analysis

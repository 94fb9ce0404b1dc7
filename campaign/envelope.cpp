#include "campaign/envelope.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "core/config.h"
#include "core/units.h"
#include "hil/metrics.h"
#include "report/plot.h"
#include "hil/telemetry.h"
#include "hil/run_config.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAltitudeKey = "initial.altitude_m";
constexpr const char* kVerdictNames[] = {"desired", "adequate", "not judged", "beyond adequate", "diverged", "refused"};
// A run's drawn values: the height, the wind speed, the direction it blows from.
enum DrawnIndex { kAltitudeValue, kWindValue, kFromValue };

// A height the loader refuses for the hover alone (the camera's far limit, the altimeter's
// range): the reason. Any other problem is the scenario's and stops the command.
std::optional<std::string> RefusalAt(const std::string& scenario, std::vector<std::string> sets, double altitude_m) {
  const std::string key = std::string(kAltitudeKey) + ": ";
  sets.push_back(std::string(kAltitudeKey) + "=" + config::ExactText(altitude_m));
  try {
    hil::LoadRunConfig(scenario, sets);
    return std::nullopt;
  } catch (const config::ConfigError& e) {
    for (const std::string& p : e.problems()) {
      if (p.find(key) == std::string::npos) throw;
    }
    const std::string& first = e.problems().front();
    return first.substr(first.find(key) + key.size());
  }
}

// One cell of the chart: a height and a wind speed, over its directions.
struct Cell {
  double altitude_m{0}, wind_kt{0};
  std::vector<long> runs;  ///< indices into the plan, one per direction
  std::optional<std::string> refused;
};

// A run's largest deviation's share of the desired box (0 where none was measured).
double ShareOfDesired(const std::optional<nlohmann::json>& m, const hil::Ads33Box& desired) {
  const auto at = [&](const char* metric, double box) { return MetricValue(m, metric).value_or(0.0) / box; };
  return std::max({at("ads33_hover_position_max_m", desired.position_m), at("ads33_hover_height_max_m", desired.height_m),
                   at("ads33_hover_heading_max_deg", desired.heading_deg)});
}

// What a run had left of each stick's travel and of the engines' power after settling: the
// tightest is why a box is missed where the hold runs out of authority.
struct Margins {
  std::string tightest;   ///< the stick or "power" with the least left (several joined by '+')
  double left{1.0};       ///< its share left (negative: the power asked beyond the rating)
  double power_max_kw{0};
  std::array<double, 4> stick_max{};  ///< |stick| at most, Command order
};

constexpr const char* kSticks[] = {"collective", "lon_cyclic", "lat_cyclic", "pedal"};

std::optional<Margins> AuthorityLeft(const fs::path& run_dir, double settle_s, double max_power_kw) {
  std::map<std::string, std::vector<double>> t;
  try {
    t = hil::ReadCsvColumns((run_dir / "telemetry.csv").string());
  } catch (const std::runtime_error&) {
    return std::nullopt;
  }
  const std::vector<double>& time = t["t_s"];
  Margins m;
  for (size_t i = 0; i < time.size(); ++i) {
    if (time[i] < settle_s) continue;
    for (size_t s = 0; s < 4; ++s) m.stick_max[s] = std::max(m.stick_max[s], std::abs(t[kSticks[s]][i]));
    m.power_max_kw = std::max(m.power_max_kw, t["rotor_power_true_kw"][i]);
  }
  std::array<std::pair<const char*, double>, 5> left;
  for (size_t s = 0; s < 4; ++s) left[s] = {kSticks[s], 1.0 - m.stick_max[s]};
  left[4] = {"power", 1.0 - m.power_max_kw / max_power_kw};
  for (const auto& [name, share] : left) m.left = std::min(m.left, share);
  // Every one at the least (two sticks at their stops are both named).
  constexpr double kTie = 0.005;
  for (const auto& [name, share] : left) {
    if (share <= m.left + kTie) m.tightest += (m.tightest.empty() ? "" : "+") + std::string(name);
  }
  return m;
}

std::string Fixed(std::optional<double> v, int decimals) {
  if (!v) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, *v);
  return buffer;
}

// `cells`: a row per height, each a cell per wind speed, in the order of `altitudes` and `winds`.
void WriteEnvelope(const fs::path& out, const std::vector<double>& altitudes, const std::vector<double>& winds,
                   const std::vector<Cell>& cells, const std::vector<PlannedRun>& plan,
                   const RunMetrics& metrics, const hil::RunConfig& base, const std::string& title) {
  const hil::Ads33Box& desired = base.metrics.ads33_hover.desired;
  report::CellChart chart;
  chart.title = title;
  chart.x_label = "steady wind [kt] (with Dryden turbulence of that W20), the worst direction";
  chart.y_label = "height [m]";
  for (const double w : winds) chart.columns.push_back(Fixed(w, 0) + " kt");
  for (const double a : altitudes) chart.rows.push_back(Fixed(a, 0) + " m");
  chart.classes = {{"desired", 0x7fc97f}, {"adequate", 0xfdd835}, {"not judged", 0xbdbdbd},
                   {"beyond adequate", 0xe57373}, {"diverged", 0x8e24aa}, {"refused before the run", 0xe0e0e0}};
  chart.class_of.assign(altitudes.size(), std::vector<int>(winds.size(), -1));
  chart.text.assign(altitudes.size(), std::vector<std::vector<std::string>>(winds.size()));
  std::string csv =
      "altitude_m,wind_kt,verdict,worst_from_deg,position_max_m,height_max_m,heading_max_deg,collective_max,"
      "lon_cyclic_max,lat_cyclic_max,pedal_max,power_max_kw,tightest,tightest_left,attitude_hold_s,runs,refused\n";
  const auto cell_csv = [](std::optional<double> v) { return v ? config::ExactText(*v) : std::string(); };
  std::printf("%8s %8s  %-16s %9s %8s %8s %9s  %s\n", "height", "wind", "verdict", "from", "pos [m]", "hgt [m]",
              "hdg [deg]", "why a box is missed: attitude hold, or the least left of a stick or the power");
  for (size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = cells[i];
    const size_t row = i / winds.size(), col = i % winds.size();
    CellVerdict j;
    if (!c.refused) {
      RunMetrics runs;
      for (const long i : c.runs) runs.push_back(metrics[i]);
      j = JudgeDirections(runs, desired);
    }
    chart.class_of[row][col] = static_cast<int>(j.verdict);
    const char* verdict = kVerdictNames[static_cast<int>(j.verdict)];
    const std::string head = config::ExactText(c.altitude_m) + "," + config::ExactText(c.wind_kt) + "," + verdict + ",";
    if (c.refused) {
      chart.text[row][col] = {"refused"};
      csv += head + ",,,,,,,,,,,,0," + CsvField(*c.refused) + "\n";
      std::printf("%6.0f m %5.0f kt  %-16s (%s)\n", c.altitude_m, c.wind_kt, verdict, c.refused->c_str());
      continue;
    }
    const long run = c.runs[j.worst];
    const std::optional<double> position = MetricValue(metrics[run], "ads33_hover_position_max_m"),
                                height = MetricValue(metrics[run], "ads33_hover_height_max_m"),
                                heading = MetricValue(metrics[run], "ads33_hover_heading_max_deg");
    const std::string from = c.wind_kt > 0 ? plan[run].drawn[kFromValue].text : "";
    const std::optional<Margins> margins =
        AuthorityLeft(out / RunFolderName(plan[run].index), base.metrics.settle_s, base.plant.engine.max_power_kw);
    // Why a box is missed: the estimate given up (attitude hold), or the authority run short.
    const double attitude_hold_s = MetricValue(metrics[run], "attitude_hold_s").value_or(0.0);
    const std::string least = attitude_hold_s > 0 ? "attitude hold " + Fixed(attitude_hold_s, 0) + " s"
                              : margins           ? margins->tightest + " " + Fixed(100 * margins->left, 0) + " %"
                                                  : "-";
    chart.text[row][col] = {Fixed(position, 2) + " | " + Fixed(height, 2) + " m",
                            c.wind_kt > 0 ? "from " + from + " deg" : "calm", least};
    csv += head + from + "," + cell_csv(position) + "," + cell_csv(height) + "," + cell_csv(heading) + ",";
    for (size_t s = 0; s < 4; ++s) csv += (margins ? config::ExactText(margins->stick_max[s]) : "") + ",";
    csv += (margins ? config::ExactText(margins->power_max_kw) + "," + margins->tightest + "," +
                          config::ExactText(margins->left)
                    : ",,") +
           "," + config::ExactText(attitude_hold_s) + "," + std::to_string(c.runs.size()) + ",\n";
    std::printf("%6.0f m %5.0f kt  %-16s %9s %8s %8s %9s  %s\n", c.altitude_m, c.wind_kt, verdict,
                from.empty() ? "-" : from.c_str(), Fixed(position, 2).c_str(), Fixed(height, 2).c_str(),
                Fixed(heading, 1).c_str(), least.c_str());
  }
  hil::WriteTextFile(out / "envelope.csv", csv);
  report::WriteCellPng(chart, (out / "envelope.png").string());
  std::printf("(each cell: the worst direction's largest true deviations in the judged hover, horizontal | height,\n"
              " and why it missed a box: the time it held attitude for want of a usable estimate, or else what\n"
              " it had least left after settling of a stick's travel or of the engines' power rating)\n"
              "table: %s\nchart: %s\n",
              (out / "envelope.csv").c_str(), (out / "envelope.png").c_str());
}

std::vector<std::string> OptionProblems(const EnvelopeOptions& o) {
  config::Problems p;
  p.Require(!o.altitudes_m.empty(), "--altitudes", "give at least one height [m]");
  for (const double a : o.altitudes_m) p.Require(std::isfinite(a), "--altitudes", "each must be a number of metres");
  p.Require(!o.winds_kt.empty(), "--winds", "give at least one wind speed [kt]");
  for (const double w : o.winds_kt) p.Require(std::isfinite(w) && w >= 0 && w <= 60, "--winds", "each must be in 0..60 kt");
  p.Require(o.directions >= 1 && o.directions <= 36, "--directions", "must be in 1..36");
  return p.Take();
}

}  // namespace

Verdict VerdictOf(const std::optional<nlohmann::json>& metrics) {
  const std::optional<double> desired = MetricValue(metrics, "ads33_hover_desired");
  const std::optional<double> adequate = MetricValue(metrics, "ads33_hover_adequate");
  const std::optional<double> diverged = MetricValue(metrics, "diverged");
  if (diverged && *diverged > 0) return Verdict::kDiverged;
  // -1: that box's hover was too short to judge (the adequate box stabilizes later).
  if (!desired || !adequate || *desired < 0 || *adequate < 0) return Verdict::kNotJudged;
  if (*desired > 0) return Verdict::kDesired;
  return *adequate > 0 ? Verdict::kAdequate : Verdict::kBeyond;
}

CellVerdict JudgeDirections(const RunMetrics& runs, const hil::Ads33Box& desired) {
  CellVerdict j;
  double worst_share = -1;
  for (size_t i = 0; i < runs.size(); ++i) {
    const Verdict v = VerdictOf(runs[i]);
    const double share = ShareOfDesired(runs[i], desired);
    if (j.worst < 0 || v > j.verdict || (v == j.verdict && share > worst_share)) {
      j.verdict = v, j.worst = static_cast<long>(i), worst_share = share;
    }
  }
  return j;
}

std::vector<double> WindNed(double speed_kt, double from_deg, double heading_deg) {
  const double from = (heading_deg + from_deg) * std::numbers::pi / 180.0;
  const double v = speed_kt * kMpsPerKt;
  return {-v * std::cos(from), -v * std::sin(from), 0.0};
}

int EnvelopeCommand(const EnvelopeOptions& o, const std::string& self, ValidateFn validate) {
  config::ThrowIfAny("heli-hil envelope", OptionProblems(o));
  const std::string scenario = fs::absolute(o.scenario).lexically_normal().string();
  const hil::RunConfig base = hil::LoadRunConfig(scenario, o.sets);
  std::vector<double> altitudes = o.altitudes_m, winds = o.winds_kt;
  std::sort(altitudes.begin(), altitudes.end());
  std::sort(winds.begin(), winds.end());
  altitudes.erase(std::unique(altitudes.begin(), altitudes.end()), altitudes.end());
  winds.erase(std::unique(winds.begin(), winds.end()), winds.end());

  std::vector<PlannedRun> plan;
  std::vector<Cell> cells;
  for (const double a : altitudes) {
    const std::optional<std::string> refused = RefusalAt(scenario, o.sets, a);
    for (const double w : winds) {
      Cell cell{a, w, {}, refused};
      // Calm air has no direction: one run.
      for (int d = 0; !refused && d < (w > 0 ? o.directions : 1); ++d) {
        const double from_deg = 360.0 * d / o.directions;
        const std::vector<double> wind = WindNed(w, from_deg, base.initial.heading_deg);
        PlannedRun r;
        r.index = static_cast<long>(plan.size());
        r.scenario = scenario;
        r.drawn = {{"altitude_m", config::ExactText(a)}, {"wind_kt", config::ExactText(w)},
                   {"wind_from_deg", config::ExactText(from_deg)}};
        r.sets = o.sets;
        r.sets.insert(r.sets.end(),
                      {std::string(kAltitudeKey) + "=" + config::ExactText(a),
                       "plant.environment.wind_ned=[" + config::ExactText(wind[0]) + ", " + config::ExactText(wind[1]) + ", 0]",
                       "plant.environment.turbulence.w20_kt=" + config::ExactText(w)});
        r.seed = o.seed.value_or(base.seed);
        cell.runs.push_back(r.index);
        plan.push_back(std::move(r));
      }
      cells.push_back(std::move(cell));
    }
  }
  if (plan.empty()) {
    throw config::ConfigError({"heli-hil envelope: --altitudes: every height is refused (" + *cells.front().refused + ")"});
  }
  BatchOptions batch = o.batch;
  batch.origin = o.scenario + " (envelope)";
  if (batch.out.empty()) batch.out = (fs::path("runs") / (fs::path(o.scenario).stem().string() + "_envelope")).string();
  const fs::path out(batch.out);
  const auto read_metrics = [&] {
    RunMetrics metrics;
    for (const PlannedRun& r : plan) metrics.push_back(ReadRunMetrics(out / RunFolderName(r.index)));
    return metrics;
  };
  const auto measured = [](const RunMetrics& m) { return std::all_of(m.begin(), m.end(), [](const auto& r) { return r.has_value(); }); };
  // Every run done (on Slurm, the command again after its jobs): nothing to submit, only to
  // collect here (the batch still checks that the folder holds this plan).
  if (measured(read_metrics())) batch.backend = "local";
  const int code = RunBatch(plan, batch, self, validate);
  const RunMetrics metrics = read_metrics();
  if (!measured(metrics)) {
    std::printf("the envelope chart is drawn once every run has its metrics: run the same command again when they "
                "have (heli-hil campaign status %s)\n", batch.out.c_str());
    return code == 1 ? 4 : code;
  }
  WriteEnvelope(out, altitudes, winds, cells, plan, metrics, base,
                "ADS-33E hover: " + fs::path(o.scenario).stem().string() + ", " + std::to_string(o.directions) +
                    " wind directions");
  return 0;
}

}  // namespace heli::campaign

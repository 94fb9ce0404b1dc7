#include "campaign/envelope.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "core/config.h"
#include "hil/plot.h"
#include "hil/run_config.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;

constexpr double kMpsPerKt = 1852.0 / 3600.0;
constexpr const char* kAltitudeKey = "initial.altitude_m";
constexpr const char* kVerdictNames[] = {"desired", "adequate", "beyond adequate", "not judged", "refused"};

// A height the loader refuses for the hover alone (the camera's far limit, the altimeter's
// range): the reason. Any other problem is the scenario's and stops the command.
std::optional<std::string> RefusalAt(const std::string& scenario, double altitude_m) {
  const std::string key = std::string(kAltitudeKey) + ": ";
  try {
    hil::LoadRunConfig(scenario, {std::string(kAltitudeKey) + "=" + config::ExactText(altitude_m)});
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

// A run's errors against the desired box, the worst axis's share of it (for the worst direction).
double ShareOfDesired(const std::optional<nlohmann::json>& m, const hil::Ads33Box& desired) {
  const auto at = [&](const char* metric, double box) {
    const std::optional<double> v = MetricValue(m, metric);
    return v && *v >= 0 ? *v / box : 0.0;
  };
  return std::max({at("ads33_hover_position_max_m", desired.position_m), at("ads33_hover_height_max_m", desired.height_m),
                   at("ads33_hover_heading_max_deg", desired.heading_deg)});
}

std::string Fixed(double v, int decimals) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

struct Judged {
  Verdict verdict{Verdict::kRefused};
  long worst_run{-1};  ///< the direction with the worst verdict (and, among those, the largest share)
};

Judged JudgeCell(const Cell& cell, const RunMetrics& metrics, const hil::Ads33Box& desired) {
  Judged j;
  if (cell.refused) return j;
  double worst_share = -1;
  for (const long i : cell.runs) {
    const Verdict v = VerdictOf(metrics[i]);
    const double share = ShareOfDesired(metrics[i], desired);
    if (j.worst_run < 0 || v > j.verdict || (v == j.verdict && share > worst_share)) {
      j.verdict = v, j.worst_run = i, worst_share = share;
    }
  }
  return j;
}

void WriteEnvelope(const fs::path& out, const std::vector<Cell>& cells, const std::vector<PlannedRun>& plan,
                   const RunMetrics& metrics, const hil::Ads33Box& desired, const std::string& title) {
  std::vector<double> altitudes, winds;
  for (const Cell& c : cells) {
    if (std::find(altitudes.begin(), altitudes.end(), c.altitude_m) == altitudes.end()) altitudes.push_back(c.altitude_m);
    if (std::find(winds.begin(), winds.end(), c.wind_kt) == winds.end()) winds.push_back(c.wind_kt);
  }
  hil::CellChart chart;
  chart.title = title;
  chart.x_label = "steady wind [kt] (with Dryden turbulence of that W20), the worst direction";
  chart.y_label = "height [m]";
  for (const double w : winds) chart.columns.push_back(Fixed(w, 0) + " kt");
  for (const double a : altitudes) chart.rows.push_back(Fixed(a, 0) + " m");
  chart.classes = {{"desired", 0x7fc97f}, {"adequate", 0xfdd835}, {"beyond adequate", 0xe57373},
                   {"not judged", 0xbdbdbd}, {"refused before the run", 0xe0e0e0}};
  chart.class_of.assign(altitudes.size(), std::vector<int>(winds.size(), -1));
  chart.text.assign(altitudes.size(), std::vector<std::vector<std::string>>(winds.size()));
  std::ofstream csv(out / "envelope.csv");
  csv << "altitude_m,wind_kt,verdict,worst_from_deg,position_max_m,height_max_m,heading_max_deg,runs,refused\n";
  std::printf("%8s %8s  %-16s %9s %8s %8s %8s\n", "height", "wind", "verdict", "from", "pos [m]", "hgt [m]", "hdg [deg]");
  for (const Cell& c : cells) {
    const size_t row = std::find(altitudes.begin(), altitudes.end(), c.altitude_m) - altitudes.begin();
    const size_t col = std::find(winds.begin(), winds.end(), c.wind_kt) - winds.begin();
    const Judged j = JudgeCell(c, metrics, desired);
    chart.class_of[row][col] = static_cast<int>(j.verdict);
    const char* verdict = kVerdictNames[static_cast<int>(j.verdict)];
    if (c.refused) {
      chart.text[row][col] = {"refused"};
      csv << config::ExactText(c.altitude_m) << ',' << config::ExactText(c.wind_kt) << ',' << verdict << ",,,,,0,"
          << CsvField(*c.refused) << '\n';
      std::printf("%6.0f m %5.0f kt  %-16s (%s)\n", c.altitude_m, c.wind_kt, verdict, c.refused->c_str());
      continue;
    }
    const auto metric = [&](const char* name) {
      const std::optional<double> v = MetricValue(metrics[j.worst_run], name);
      return v && *v >= 0 ? *v : std::nan("");
    };
    const double position = metric("ads33_hover_position_max_m"), height = metric("ads33_hover_height_max_m"),
                 heading = metric("ads33_hover_heading_max_deg");
    const std::string from = c.wind_kt > 0 ? plan[j.worst_run].drawn[2].text : "";
    chart.text[row][col] = {Fixed(position, 2) + " | " + Fixed(height, 2) + " m",
                            c.wind_kt > 0 ? "from " + from + " deg" : "calm"};
    csv << config::ExactText(c.altitude_m) << ',' << config::ExactText(c.wind_kt) << ',' << verdict << ',' << from << ','
        << config::ExactText(position) << ',' << config::ExactText(height) << ',' << config::ExactText(heading) << ','
        << c.runs.size() << ",\n";
    std::printf("%6.0f m %5.0f kt  %-16s %9s %8.2f %8.2f %8.1f\n", c.altitude_m, c.wind_kt, verdict,
                from.empty() ? "-" : from.c_str(), position, height, heading);
  }
  if (!csv) throw std::runtime_error((out / "envelope.csv").string() + ": cannot write");
  hil::WriteCellPng(chart, (out / "envelope.png").string());
  std::printf("(each cell: the worst direction's largest true deviations in the judged hover, horizontal | height)\n"
              "table: %s\nchart: %s\n",
              (out / "envelope.csv").c_str(), (out / "envelope.png").c_str());
}

std::vector<std::string> OptionProblems(const EnvelopeOptions& o) {
  config::Problems p;
  p.Require(!o.altitudes_m.empty(), "--altitudes", "give at least one height [m]");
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
  if (!desired || !adequate || (diverged && *diverged > 0) || *desired < 0) return Verdict::kNotJudged;
  if (*desired > 0) return Verdict::kDesired;
  return *adequate > 0 ? Verdict::kAdequate : Verdict::kBeyond;
}

std::vector<double> WindNed(double speed_kt, double from_deg, double heading_deg) {
  const double from = (heading_deg + from_deg) * std::numbers::pi / 180.0;
  const double v = speed_kt * kMpsPerKt;
  return {-v * std::cos(from), -v * std::sin(from), 0.0};
}

int EnvelopeCommand(const EnvelopeOptions& o, const std::string& self, ValidateFn validate) {
  config::ThrowIfAny("heli-hil envelope", OptionProblems(o));
  const std::string scenario = fs::absolute(o.scenario).lexically_normal().string();
  const hil::RunConfig base = hil::LoadRunConfig(scenario, {});
  std::vector<double> altitudes = o.altitudes_m, winds = o.winds_kt;
  std::sort(altitudes.begin(), altitudes.end());
  std::sort(winds.begin(), winds.end());
  altitudes.erase(std::unique(altitudes.begin(), altitudes.end()), altitudes.end());
  winds.erase(std::unique(winds.begin(), winds.end()), winds.end());

  std::vector<PlannedRun> plan;
  std::vector<Cell> cells;
  for (const double a : altitudes) {
    const std::optional<std::string> refused = RefusalAt(scenario, a);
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
        r.sets = {std::string(kAltitudeKey) + "=" + config::ExactText(a),
                  "plant.environment.wind_ned=[" + config::ExactText(wind[0]) + ", " + config::ExactText(wind[1]) + ", 0]",
                  "plant.environment.turbulence.w20_kt=" + config::ExactText(w)};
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
  const int code = RunBatch(plan, batch, self, validate);
  const fs::path out(batch.out);
  RunMetrics metrics;
  for (const PlannedRun& r : plan) metrics.push_back(ReadRunMetrics(out / RunFolderName(r.index)));
  if (std::any_of(metrics.begin(), metrics.end(), [](const auto& m) { return !m.has_value(); })) {
    std::printf("the envelope chart is drawn once every run has its metrics: run the same command again when they "
                "have (heli-hil campaign status %s)\n", batch.out.c_str());
    return code == 1 ? 4 : code;
  }
  WriteEnvelope(out, cells, plan, metrics, base.metrics.ads33_hover.desired,
                "ADS-33E hover: " + fs::path(o.scenario).stem().string() + ", " + std::to_string(o.directions) +
                    " wind directions");
  return 0;
}

}  // namespace heli::campaign

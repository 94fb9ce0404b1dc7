#include "report/run_report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "report/integrity_report.h"
#include "hil/metrics.h"
#include "report/plot.h"
#include "hil/run_config.h"
#include "hil/telemetry.h"

namespace heli::report {

using hil::ReadCsvColumns;
using hil::EstimateRowsOf;
using hil::WriteTextFile;
using hil::PartialFolder;
using hil::ReadMetricsJson;
namespace {

namespace fs = std::filesystem;
using Columns = std::map<std::string, std::vector<double>>;

// The telemetry's columns, each checked to be there.
class Telemetry {
 public:
  explicit Telemetry(const fs::path& path) : path_(path), columns_(ReadCsvColumns(path.string())) {}
  const std::vector<double>& operator[](const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) throw std::runtime_error(path_.string() + ": no column " + name);
    return it->second;
  }
  bool Has(const std::string& name) const { return columns_.count(name) > 0; }
  const Columns& columns() const { return columns_; }

 private:
  fs::path path_;
  Columns columns_;
};

// Degrees made continuous across +-180 deg, so that a turn plots as one line.
std::vector<double> Unwrapped(std::vector<double> deg) {
  for (size_t i = 1; i < deg.size(); ++i) deg[i] = deg[i - 1] + std::remainder(deg[i] - deg[i - 1], 360.0);
  return deg;
}

std::vector<size_t> EstimateRows(const Telemetry& t) { return EstimateRowsOf(t["est_image_t_s"], t["features_used"]); }

// The Stanford diagram, and the HPL beside the true error in time (an unusable estimate's HPL
// is not drawn: it offered none).
std::vector<Chart> IntegrityCharts(const Telemetry& t, const fs::path& run_dir) {
  const std::vector<IntegrityPoint> points = IntegrityPointsOf(t.columns(), run_dir / "telemetry.csv");
  const double al = AlertLimitOf(run_dir), edge = 2.5 * al;
  // Untitled (the legend shares the top with a title); the error clipped as the diagram's.
  Series error{"true error", {}, {}}, hpl{"HPL (available)", {}, {}, true};
  for (const IntegrityPoint& p : points) {
    error.x.push_back(p.t_s), error.y.push_back(std::min(p.error_m, edge));
    if (p.available) hpl.x.push_back(p.t_s), hpl.y.push_back(p.hpl_m);
  }
  const double end_s = points.empty() ? 0.0 : points.back().t_s;
  Chart in_time{"", "t [s]", "horizontal [m]", {std::move(error), std::move(hpl), {"AL", {0, end_s}, {al, al}, false}}};
  return {StanfordDiagram(points, al, ""), std::move(in_time)};
}

// A metric of metrics.json's "metrics" (or a criterion's field); none where absent or null (not
// measured).
std::optional<double> Get(const nlohmann::json& m, const std::string& key) {
  const auto it = m.find(key);
  return it != m.end() && it->is_number() ? std::optional(it->get<double>()) : std::nullopt;
}

std::string Number(std::optional<double> v) {
  if (!v) return "not measured";
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", *v);
  return b;
}

// The integrity metrics in a sentence: the ground position's, and in moving-target mode the
// relative position's (metrics under `prefix`).
std::string IntegrityLine(const nlohmann::json& m, const std::string& prefix, const char* what) {
  if (!Get(m, prefix + "availability")) return "";
  const auto value = [&](const char* name) { return Get(m, prefix + name).value_or(0.0); };
  char b[480];
  std::snprintf(b, sizeof b,
                "<p>%s: available (usable or degraded) %.2f %% of the estimates in flight (%ld from capture on); "
                "misleading %ld, hazardously misleading %ld; longest time to alert %.2f s; median HPL %.3f m.</p>\n",
                what, 100.0 * value("availability"), static_cast<long>(value("estimates")),
                static_cast<long>(value("misleading")), static_cast<long>(value("hazardous")),
                value("time_to_alert_max_s"), value("hpl_median_m"));  // measured wherever availability is
  return b;
}

std::string IntegrityLine(const nlohmann::json& m) {
  return IntegrityLine(m, "integrity_", "Position over the ground") +
         IntegrityLine(m, "target_integrity_", "Position relative to the moving target");
}

std::vector<double> Pick(const std::vector<double>& column, const std::vector<size_t>& rows) {
  std::vector<double> picked;
  picked.reserve(rows.size());
  for (size_t i : rows) picked.push_back(column[i]);
  return picked;
}

// Where a panel's measurement comes from: a vision estimate, drawn at its image's time from the
// rows that carry a new one, or the AHRS, drawn at every row's own time.
struct Measurement {
  const std::vector<size_t>* estimate_rows;  ///< null: the AHRS
  std::string column, label;
};

// One of Figure 5's panels: the truth, the measurement and the command model the controller
// asked for.
Chart MeasuredVsTrue(const Telemetry& t, const std::string& title, const std::string& unit,
                     const std::string& true_column, const Measurement& measurement, const std::string& model_column,
                     bool angle) {
  const std::vector<double>& time = t["t_s"];
  const std::vector<size_t>* rows = measurement.estimate_rows;
  const std::string& measured_column = measurement.column;
  const bool at_image = rows != nullptr;
  std::vector<double> measured_t = at_image ? Pick(t["est_image_t_s"], *rows) : time;
  std::vector<double> measured = at_image ? Pick(t[measured_column], *rows) : t[measured_column];
  auto shape = [angle](std::vector<double> v) { return angle ? Unwrapped(std::move(v)) : v; };
  Chart chart{title, "t [s]", unit, {}};
  chart.series.push_back({"true", time, shape(t[true_column])});
  chart.series.push_back({measurement.label, std::move(measured_t), shape(std::move(measured))});
  chart.series.push_back({"commanded (model)", time, shape(t[model_column])});
  return chart;
}

std::vector<Chart> Figure5(const Telemetry& t) {
  const std::vector<size_t> rows = EstimateRows(t);
  const auto vision = [&rows](const char* column) { return Measurement{&rows, column, "measured (vision)"}; };
  const auto ahrs = [](const char* column) { return Measurement{nullptr, column, "measured (AHRS)"}; };
  return {MeasuredVsTrue(t, "North", "m", "x_true_m", vision("x_est_m"), "x_model_m", false),
          MeasuredVsTrue(t, "East", "m", "y_true_m", vision("y_est_m"), "y_model_m", false),
          MeasuredVsTrue(t, "Height", "m", "h_true_m", vision("h_est_m"), "h_model_m", false),
          MeasuredVsTrue(t, "Heading", "deg", "psi_true_deg", vision("psi_est_deg"), "psi_model_deg", true),
          MeasuredVsTrue(t, "Roll", "deg", "phi_true_deg", ahrs("ahrs_phi_deg"), "phi_model_deg", false),
          MeasuredVsTrue(t, "Pitch", "deg", "theta_true_deg", ahrs("ahrs_theta_deg"), "theta_model_deg", false)};
}

// Each estimate against the truth at its image time, as the metrics judge it.
std::vector<Chart> EstimateErrors(const Telemetry& t) {
  const std::vector<size_t> rows = EstimateRows(t);
  std::vector<double> time, horizontal, height, heading;
  for (size_t i : rows) {
    time.push_back(t["est_image_t_s"][i]);
    horizontal.push_back(std::hypot(t["x_est_m"][i] - t["x_true_at_image_m"][i], t["y_est_m"][i] - t["y_true_at_image_m"][i]));
    height.push_back(t["h_est_m"][i] - t["h_true_at_image_m"][i]);
    heading.push_back(std::remainder(t["psi_est_deg"][i] - t["psi_true_at_image_deg"][i], 360.0));
  }
  return {{"Horizontal estimate error", "t [s]", "m", {{"|estimate - truth|", time, horizontal}}},
          {"Height estimate error", "t [s]", "m", {{"estimate - truth", time, height}}},
          {"Heading estimate error", "t [s]", "deg", {{"estimate - truth", time, heading}}},
          {"Features",
           "t [s]",
           "count",
           {{"tracked", t["t_s"], t["features_tracked"]}, {"used", t["t_s"], t["features_used"]}}}};
}

}  // namespace

std::string Escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

namespace {

// Json: nlohmann::ordered_json keeps the file's order (timing.json lists the stages in the
// loop's order).
template <class Json>
Json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot be read");
  try {
    return Json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + ": not valid JSON (" + e.what() + ")");
  }
}

std::string CriteriaTable(const nlohmann::json& metrics) {
  std::string html = "<h2>Criteria</h2>\n<table>\n<tr><th>metric</th><th>bound</th><th>value</th><th>verdict</th></tr>\n";
  const nlohmann::json criteria = metrics.value("criteria", nlohmann::json::array());
  for (const auto& c : criteria) {
    std::string bound;
    if (c.contains("min")) bound += "&ge; " + Number(Get(c, "min"));
    if (c.contains("max")) bound += std::string(bound.empty() ? "" : ", ") + "&le; " + Number(Get(c, "max"));
    const bool pass = c.value("pass", false);
    html += "<tr><td>" + Escaped(c.value("metric", "")) + "</td><td>" + bound + "</td><td>" +
            Number(Get(c, "value")) + "</td><td class=\"" + (pass ? "pass\">PASS" : "fail\">FAIL") +
            "</td></tr>\n";
  }
  return html + "</table>\n";
}

std::string Ads33Line(const nlohmann::json& m) {
  auto verdict = [&](const char* key) {
    const double v = Get(m, key).value_or(-1.0);
    return v > 0 ? std::string("<span class=\"pass\">met</span>")
                 : v == 0 ? std::string("<span class=\"fail\">not met</span>") : std::string("not judged");
  };
  return "<p>ADS-33E hover (true position against the hold point, " + Number(Get(m, "ads33_hover_judged_s")) +
         " s judged): desired " + verdict("ads33_hover_desired") + ", adequate " + verdict("ads33_hover_adequate") +
         "; largest deviations " + Number(Get(m, "ads33_hover_position_max_m")) + " m horizontally, " +
         Number(Get(m, "ads33_hover_height_max_m")) + " m in height, " +
         Number(Get(m, "ads33_hover_heading_max_deg")) + " deg in heading.</p>\n";
}

// Rows of stage, seconds and share of the total, each stage's name prefixed.
std::string StageRows(const nlohmann::ordered_json& stages, double total, const std::string& prefix) {
  std::string html;
  for (const auto& [stage, seconds] : stages.items()) {
    char row[200];
    std::snprintf(row, sizeof row, "<tr><td>%s%s</td><td>%.3f s</td><td>%.1f %%</td></tr>\n", prefix.c_str(),
                  stage.c_str(), seconds.get<double>(), total > 0 ? 100.0 * seconds.get<double>() / total : 0.0);
    html += row;
  }
  return html;
}

std::string TimingTable(const fs::path& run_dir) {
  if (!fs::exists(run_dir / "timing.json")) return "";
  const auto t = ReadJson<nlohmann::ordered_json>(run_dir / "timing.json");
  std::string html = "<h2>Time per stage (wall clock, " + Escaped(t.value("renderer", "")) + ")</h2>\n<table>\n";
  const double total = t.value("total_s", 0.0);
  html += StageRows(t.value("stages_s", nlohmann::ordered_json::object()), total, "");
  html += StageRows(t.value("vision_thread_s", nlohmann::ordered_json::object()), total, "vision thread: ");
  if (t.contains("fields")) {
    const auto& f = t["fields"];
    char row[300];
    std::snprintf(row, sizeof row,
                  "<tr><td>fields drawn (%s)</td><td>%ld</td><td>%.1f %% of their pixels; %.2f passes, %.2f "
                  "sub-exposures a field</td></tr>\n",
                  f.value("drawing", "").c_str(), f.value("drawn", 0L), 100.0 * f.value("pixels_drawn_share", 0.0),
                  f.value("passes_per_field", 0.0), f.value("sub_exposures_per_field", 0.0));
    html += row;
  }
  char last[200];
  std::snprintf(last, sizeof last, "<tr><th>total</th><th>%.3f s</th><th>real-time factor %.2f</th></tr>\n", total,
                t.value("real_time_factor", 0.0));
  return html + last + "</table>\n";
}

std::string MetricsTable(const nlohmann::json& m) {
  std::string html = "<h2>Metrics</h2>\n<table>\n";
  for (const auto& [name, value] : m.items()) {
    html += "<tr><td>" + Escaped(name) + "</td><td>" + Number(value.is_number() ? std::optional(value.get<double>()) : std::nullopt) +
            "</td></tr>\n";
  }
  return html + "</table>\n";
}

std::string IndexHtml(const fs::path& run_dir, const nlohmann::json& metrics) {
  // The run's name: its folder's, without the suffix of the folder it is written in first.
  std::string folder = run_dir.filename().string();
  const std::string partial_suffix = PartialFolder("x").filename().string().substr(1);
  if (folder.size() > partial_suffix.size() && folder.ends_with(partial_suffix)) {
    folder.resize(folder.size() - partial_suffix.size());
  }
  const std::string name = Escaped(folder);
  const bool pass = metrics.value("pass", false);
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + name +
      "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1300px}table{border-collapse:collapse;"
      "margin-bottom:1em}td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}.pass{color:#1a7f1a;"
      "font-weight:bold}.fail{color:#c0141c;font-weight:bold}img{max-width:100%}</style></head><body>\n";
  html += "<h1>" + name + ": <span class=\"" + (pass ? "pass\">PASS" : "fail\">FAIL") + "</span></h1>\n";
  if (!metrics.value("complete", true)) {
    html += "<p class=\"fail\">Incomplete: " + Escaped(metrics.value("reason", std::string("ended early"))) +
            ". The metrics are those of the part flown.</p>\n";
  }
  html += "<p>Files: <a href=\"config.yaml\">config.yaml</a> (the resolved configuration, itself a scenario), "
          "<a href=\"telemetry.csv\">telemetry.csv</a>, <a href=\"features.csv\">features.csv</a>, "
          "<a href=\"events.csv\">events.csv</a>, <a href=\"metrics.json\">metrics.json</a>";
  if (fs::exists(run_dir / "camera.mp4")) html += ", <a href=\"camera.mp4\">camera.mp4</a>";
  html += ".</p>\n";
  const nlohmann::json& m = metrics.at("metrics");
  html += CriteriaTable(metrics) + Ads33Line(m);
  html += "<h2>Time histories (the paper's Figure 5)</h2>\n<img src=\"figure5.png\" alt=\"figure 5\">\n";
  html += "<h2>Estimate errors against the truth at each image's time, and features</h2>\n"
          "<img src=\"estimate_errors.png\" alt=\"estimate errors\">\n";
  if (fs::exists(run_dir / "integrity.png")) {
    html += "<h2>Integrity: the protection level against the true error (left: the Stanford diagram), and in "
            "time</h2>\n" +
            IntegrityLine(m) + "<img src=\"integrity.png\" alt=\"integrity\">\n";
  }
  if (fs::exists(run_dir / "camera.mp4")) {
    html += "<h2>Camera (the fields vision took: search windows, templates, predictions, shades)</h2>\n"
            "<video controls src=\"camera.mp4\" width=\"756\"></video>\n";
  }
  html += TimingTable(run_dir) + MetricsTable(m);
  return html + "</body></html>\n";
}

}  // namespace

void WriteReport(const fs::path& run_dir) {
  const Telemetry telemetry(run_dir / "telemetry.csv");
  const nlohmann::json metrics = ReadMetricsJson(run_dir);
  WritePng(Figure5(telemetry), (run_dir / "figure5.png").string(), 2, 640, 300);
  WritePng(EstimateErrors(telemetry), (run_dir / "estimate_errors.png").string(), 2, 640, 300);
  // A folder from before the estimates carried their integrity has no Stanford diagram.
  if (telemetry.Has("hpl_m")) {
    WritePng(IntegrityCharts(telemetry, run_dir), (run_dir / "integrity.png").string(), 2, 640, 480);
  }
  WriteTextFile(run_dir / "index.html", IndexHtml(run_dir, metrics));
}

}  // namespace heli::report

#include "campaign/campaign_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "campaign/results.h"
#include "campaign/statistics.h"
#include "report/integrity_report.h"
#include "hil/metrics.h"
#include "report/plot.h"
#include "report/run_report.h"
#include "hil/telemetry.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
constexpr int kHistogramBins = 20;
constexpr size_t kWorstRunsListed = 5;

// Each run's value of `metric` (NaN where it has none).
std::vector<double> Column(const RunMetrics& metrics, const std::string& metric) {
  std::vector<double> out;
  for (const auto& m : metrics) {
    out.push_back(MetricValue(m, metric).value_or(kNone));
  }
  return out;
}

std::vector<double> Finite(const std::vector<double>& x) {
  std::vector<double> out;
  for (const double v : x) {
    if (std::isfinite(v)) out.push_back(v);
  }
  return out;
}

double BoundOf(const hil::Criterion& c) { return c.max ? *c.max : *c.min; }

// A vertical line at `x` spanning [lo, hi].
report::Series Vertical(const std::string& label, double x, double lo, double hi) { return {label, {x, x}, {lo, hi}}; }

// The histogram as a step outline, and the empirical CDF, each with the bound.
std::vector<report::Chart> CriterionCharts(const hil::Criterion& c, const std::vector<double>& values) {
  const double bound = BoundOf(c);
  double lo = std::min(*std::min_element(values.begin(), values.end()), bound);
  double hi = std::max(*std::max_element(values.begin(), values.end()), bound);
  if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;  // every run at the bound (diverged: 0): one bar about it
  const double width = (hi - lo) / kHistogramBins;
  std::vector<int> counts(kHistogramBins, 0);
  for (const double v : values) ++counts[std::min(kHistogramBins - 1, static_cast<int>((v - lo) / width))];
  report::Series outline{"runs", {}, {}};
  for (int b = 0; b < kHistogramBins; ++b) {
    outline.x.insert(outline.x.end(), {lo + b * width, lo + (b + 1) * width});
    outline.y.insert(outline.y.end(), {static_cast<double>(counts[b]), static_cast<double>(counts[b])});
  }
  const double top = *std::max_element(counts.begin(), counts.end());
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  report::Series cdf{"empirical CDF", {}, {}};
  for (size_t i = 0; i < sorted.size(); ++i) {
    cdf.x.insert(cdf.x.end(), {sorted[i], sorted[i]});
    cdf.y.insert(cdf.y.end(), {static_cast<double>(i) / sorted.size(), static_cast<double>(i + 1) / sorted.size()});
  }
  const std::string bound_label = (c.max ? "max " : "min ") + config::ExactText(bound);
  // Untitled: the x label names the metric, and a long name would run into the legend.
  return {{"", c.metric, "runs", {outline, Vertical(bound_label, bound, 0.0, top)}},
          {"", c.metric, "share of runs", {cdf, Vertical(bound_label, bound, 0.0, 1.0)}}};
}

// A drawn value as a number: itself, a wind's speed, or a choice's place among the values seen.
double AsNumber(const std::string& text, std::vector<std::string>& seen) {
  if (!text.empty() && text.front() == '[') {
    double n = 0, e = 0;
    std::sscanf(text.c_str(), "[%lf, %lf", &n, &e);
    return std::hypot(n, e);
  }
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() && *end == '\0') return v;
  const auto it = std::find(seen.begin(), seen.end(), text);
  if (it != seen.end()) return static_cast<double>(it - seen.begin());
  seen.push_back(text);
  return static_cast<double>(seen.size() - 1);
}

bool SameCriterion(const hil::Criterion& a, const hil::Criterion& b) {
  return a.metric == b.metric && a.max == b.max && a.min == b.min;
}

bool Judges(const std::vector<hil::Criterion>& criteria, const hil::Criterion& c) {
  return std::any_of(criteria.begin(), criteria.end(), [&](const hil::Criterion& x) { return SameCriterion(x, c); });
}

// Every criterion of the runs' scenarios once, in the order they first appear.
std::vector<hil::Criterion> DistinctCriteria(const std::vector<const std::vector<hil::Criterion>*>& of_runs) {
  std::vector<hil::Criterion> distinct;
  for (const std::vector<hil::Criterion>* run : of_runs) {
    for (const hil::Criterion& c : *run) {
      if (!Judges(distinct, c)) distinct.push_back(c);
    }
  }
  return distinct;
}

// Every run's estimates on one Stanford diagram (integrity.png), and the shares of misleading
// and hazardously misleading estimates with their 95 % intervals; empty when no run folder
// has them (a run that failed to start).
std::string IntegritySection(const fs::path& out, const std::vector<PlannedRun>& plan) {
  std::vector<report::IntegrityPoint> points;
  double alert_limit_m = 0;
  for (const PlannedRun& r : plan) {
    try {
      report::RunIntegrity run = report::ReadRunIntegrity(out / RunFolderName(r.index));
      points.insert(points.end(), run.points.begin(), run.points.end());
      alert_limit_m = std::max(alert_limit_m, run.alert_limit_m);
    } catch (const std::runtime_error&) {
      continue;  // no telemetry: the run did not fly
    }
  }
  if (points.empty()) return "";
  report::WritePng({report::StanfordDiagram(points, alert_limit_m, "")},  // untitled: the legend is its top
                (out / "integrity.png").string(), 1, 720, 540);
  const report::StanfordCounts c = report::CountRegions(points, alert_limit_m);
  const long n = static_cast<long>(points.size());
  const long misleading = c.misleading + c.hazardous;
  const Interval mi = ClopperPearson(misleading, n), hmi = ClopperPearson(c.hazardous, n);
  char line[600];
  std::snprintf(line, sizeof line,
                "<h2>Integrity (the Stanford diagram of all runs)</h2>\n<p>%ld estimates from capture on; available (usable or degraded) %.4f. "
                "Misleading (error beyond the HPL while available) %ld: %.2e, 95 %% interval [%.2e, %.2e]; "
                "hazardously misleading (beyond the %.2f m alert limit while available) %ld: %.2e, [%.2e, %.2e] "
                "(Clopper-Pearson).</p>\n<img src=\"integrity.png\" alt=\"Stanford diagram\">\n",
                n, static_cast<double>(n - c.unavailable) / n, misleading, static_cast<double>(misleading) / n,
                mi.low, mi.high, alert_limit_m, c.hazardous, static_cast<double>(c.hazardous) / n, hmi.low, hmi.high);
  return line;
}

}  // namespace

std::optional<double> RelativeMargin(const hil::Criterion& c, double value) {
  const double bound = BoundOf(c);
  if (!std::isfinite(value) || bound == 0.0) return std::nullopt;
  return (c.max ? bound - value : value - bound) / std::abs(bound);
}

void WriteCampaignReport(const fs::path& out, const std::vector<PlannedRun>& plan, const RunMetrics& metrics,
                         const std::vector<const std::vector<hil::Criterion>*>& criteria) {
  // Each run's worst margin over the criteria it can be judged on; a chart pair per criterion
  // (scenarios with the same one share it) over the runs it judges.
  std::vector<double> worst(plan.size(), kNone);
  std::vector<report::Chart> criterion_charts;
  for (const hil::Criterion& c : DistinctCriteria(criteria)) {
    std::vector<double> column = Column(metrics, c.metric);
    for (size_t i = 0; i < plan.size(); ++i) {
      if (!Judges(*criteria[i], c)) column[i] = kNone;
    }
    const std::vector<double> measured = Finite(column);
    if (!measured.empty()) {
      for (report::Chart& chart : CriterionCharts(c, measured)) criterion_charts.push_back(std::move(chart));
    }
    for (size_t i = 0; i < plan.size(); ++i) {
      const std::optional<double> m = RelativeMargin(c, column[i]);
      if (m) worst[i] = std::isfinite(worst[i]) ? std::min(worst[i], *m) : *m;
    }
  }
  if (!criterion_charts.empty()) report::WritePng(criterion_charts, (out / "criteria.png").string(), 2, 520, 300);
  std::vector<report::Chart> sensitivity;
  for (size_t d = 0; !plan.empty() && d < plan.front().drawn.size(); ++d) {
    std::vector<std::string> seen;
    report::Series runs{"runs", {}, {}, true};
    for (size_t i = 0; i < plan.size(); ++i) {
      if (!std::isfinite(worst[i])) continue;
      runs.x.push_back(AsNumber(plan[i].drawn[d].text, seen));
      runs.y.push_back(worst[i]);
    }
    if (runs.x.empty()) continue;
    const auto [lo, hi] = std::minmax_element(runs.x.begin(), runs.x.end());
    const std::string& key = plan.front().drawn[d].key;
    const std::string x_label = key + (plan.front().drawn[d].text.front() == '[' ? " (speed)" : "");
    // Untitled: the x label names the key, and a long key would run into the legend.
    sensitivity.push_back({"", x_label, "worst margin", {runs, {"failed below", {*lo, *hi}, {0.0, 0.0}}}});
  }
  if (!sensitivity.empty()) report::WritePng(sensitivity, (out / "sensitivity.png").string(), 3, 420, 280);

  const std::string integrity = IntegritySection(out, plan);

  // index.html: the verdicts, the figures, the worst runs.
  long passed_all = 0, judged = static_cast<long>(plan.size());
  for (const auto& m : metrics) passed_all += m && (*m)["pass"].get<bool>() ? 1 : 0;
  std::ostringstream html;
  html << "<!doctype html>\n<html><head><meta charset=\"utf-8\"><title>campaign</title></head><body>\n";
  html << "<h1>campaign: " << plan.size() << " runs</h1>\n";
  if (judged > 0) {
    const Interval ci = ClopperPearson(passed_all, judged);
    char line[200];
    std::snprintf(line, sizeof line, "<p>%ld of %ld runs passed every criterion: %.3f, 95 %% interval [%.3f, %.3f] "
                                     "(Clopper-Pearson).</p>\n",
                  passed_all, judged, static_cast<double>(passed_all) / judged, ci.low, ci.high);
    html << line;
  }
  html << "<p>Per run: <a href=\"summary.csv\">summary.csv</a>; per metric: <a href=\"statistics.csv\">"
          "statistics.csv</a>.</p>\n";
  if (!criterion_charts.empty()) html << "<h2>Criteria</h2>\n<img src=\"criteria.png\" alt=\"criteria\">\n";
  if (!sensitivity.empty()) {
    html << "<h2>What drives the failures</h2>\n<p>Each run's worst margin to a criterion (a share of its bound; "
            "below 0 it failed) against each drawn value.</p>\n<img src=\"sensitivity.png\" alt=\"sensitivity\">\n";
  }
  html << integrity;
  std::vector<size_t> order;
  for (size_t i = 0; i < plan.size(); ++i) {
    if (std::isfinite(worst[i])) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return worst[a] < worst[b]; });
  html << "<h2>The worst runs</h2>\n<table>\n<tr><th>run</th><th>worst margin</th>";
  if (!plan.empty()) {
    for (const DrawnValue& d : plan.front().drawn) html << "<th>" << report::Escaped(d.key) << "</th>";
  }
  html << "</tr>\n";
  for (size_t n = 0; n < std::min(order.size(), kWorstRunsListed); ++n) {
    const PlannedRun& r = plan[order[n]];
    const std::string name = RunFolderName(r.index);
    char margin[32];
    std::snprintf(margin, sizeof margin, "%+.3f", worst[order[n]]);
    html << "<tr><td><a href=\"" << name << "/index.html\">" << name << "</a></td><td>" << margin << "</td>";
    for (const DrawnValue& d : r.drawn) html << "<td>" << report::Escaped(d.text) << "</td>";
    html << "</tr>\n";
  }
  html << "</table>\n</body></html>\n";
  hil::WriteTextFile(out / "index.html", html.str());
}

}  // namespace heli::campaign

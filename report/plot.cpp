#include "report/plot.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace heli::report {

void WriteImage(const std::string& path, const cv::Mat& image) {
  std::error_code ec;  // the folder it names is made (--out runs/a.png in a fresh clone)
  if (std::filesystem::path(path).has_parent_path()) std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the PNG");
}

namespace {

const cv::Scalar kColors[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214}, {189, 103, 148}, {75, 86, 140}};
const cv::Scalar kInk{40, 40, 40};
const cv::Scalar kGrid{225, 225, 225};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;

std::string Format(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buffer;
}

struct Range {
  double lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void Pad() {
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) lo -= 0.5, hi += 0.5;
  }
};

// The series' labels in one row above the plot area, ending at `right_px`: never over the data.
void DrawLegend(cv::Mat& canvas, const Chart& chart, int right_px, int baseline_px) {
  int x = right_px;
  for (size_t i = chart.series.size(); i-- > 0;) {
    int text_baseline = 0;
    const cv::Size text = cv::getTextSize(chart.series[i].label, kFont, kFontScale, 1, &text_baseline);
    x -= text.width + 30;
    const cv::Point start(x, baseline_px - 4);
    cv::line(canvas, start, start + cv::Point(22, 0), kColors[i % std::size(kColors)], 2, cv::LINE_AA);
    cv::putText(canvas, chart.series[i].label, {x + 26, baseline_px}, kFont, kFontScale, kInk, 1, cv::LINE_AA);
    x -= 12;
  }
}

// Ticks over [lo, hi] whose labels fit side by side along `width_px`: fewer where they are long.
std::vector<double> FittingTicks(double lo, double hi, int width_px) {
  std::vector<double> ticks;
  for (int target = 6; target >= 2; --target) {
    ticks = NiceTicks(lo, hi, target);
    int widest = 0;
    for (const double t : ticks) widest = std::max(widest, cv::getTextSize(Format(t), kFont, kFontScale, 1, nullptr).width);
    if (static_cast<int>(ticks.size()) * (widest + 10) <= width_px) break;
  }
  return ticks;
}

void DrawChart(cv::Mat& canvas, const cv::Rect& panel, const Chart& chart) {
  Range rx, ry;
  for (const Series& s : chart.series) {
    for (double v : s.x) rx.Add(v);
    for (double v : s.y) ry.Add(v);
  }
  rx.Pad();
  ry.Pad();
  const cv::Rect area(panel.x + 70, panel.y + 30, panel.width - 90, panel.height - 75);
  const std::vector<double> xt = FittingTicks(rx.lo, rx.hi, area.width), yt = NiceTicks(ry.lo, ry.hi);
  const double x0 = std::min(rx.lo, xt.front()), x1 = std::max(rx.hi, xt.back());
  const double y0 = std::min(ry.lo, yt.front()), y1 = std::max(ry.hi, yt.back());
  auto px = [&](double x) { return area.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * area.width)); };
  auto py = [&](double y) { return area.y + area.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * area.height)); };
  for (double t : xt) {
    cv::line(canvas, {px(t), area.y}, {px(t), area.y + area.height}, kGrid, 1);
    const int half_width = cv::getTextSize(Format(t), kFont, kFontScale, 1, nullptr).width / 2;  // centred on its tick
    cv::putText(canvas, Format(t), {px(t) - half_width, area.y + area.height + 18}, kFont, kFontScale, kInk, 1,
                cv::LINE_AA);
  }
  for (double t : yt) {
    cv::line(canvas, {area.x, py(t)}, {area.x + area.width, py(t)}, kGrid, 1);
    cv::putText(canvas, Format(t), {panel.x + 8, py(t) + 5}, kFont, kFontScale, kInk, 1, cv::LINE_AA);
  }
  cv::rectangle(canvas, area, kInk, 1);
  cv::putText(canvas, chart.title, {area.x, panel.y + 20}, kFont, 0.55, kInk, 1, cv::LINE_AA);
  const int label_width = cv::getTextSize(chart.x_label, kFont, kFontScale, 1, nullptr).width;
  cv::putText(canvas, chart.x_label, {std::max(panel.x + 4, area.x + (area.width - label_width) / 2), panel.y + panel.height - 12},
              kFont, kFontScale, kInk, 1, cv::LINE_AA);
  cv::putText(canvas, chart.y_label, {area.x + 6, area.y + 16}, kFont, kFontScale, kInk, 1, cv::LINE_AA);
  for (size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    const cv::Scalar color = kColors[i % std::size(kColors)];
    std::vector<cv::Point> points;
    for (size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
      if (std::isfinite(s.x[k]) && std::isfinite(s.y[k])) points.emplace_back(px(s.x[k]), py(s.y[k]));
    }
    if (s.markers) {
      for (const cv::Point& p : points) cv::circle(canvas, p, 3, color, cv::FILLED, cv::LINE_AA);
    } else if (points.size() > 1) {
      cv::polylines(canvas, points, false, color, 2, cv::LINE_AA);
    }
  }
  DrawLegend(canvas, chart, area.x + area.width, panel.y + 15);
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target) {
  // The 1-2-5 step whose tick count is nearest the target.
  const double raw = (hi - lo) / std::max(target - 1, 1);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  int best = std::numeric_limits<int>::max();
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    const double candidate = m * magnitude;
    const int count = static_cast<int>(std::floor(hi / candidate) - std::ceil(lo / candidate)) + 1;
    if (std::abs(count - target) < best) {
      best = std::abs(count - target);
      step = candidate;
    }
  }
  std::vector<double> ticks;
  const long first = static_cast<long>(std::floor(lo / step));
  const long last = static_cast<long>(std::ceil(hi / step));
  for (long i = first; i <= last; ++i) ticks.push_back(static_cast<double>(i) * step);  // no accumulation
  return ticks;
}

void WritePng(const std::vector<Chart>& charts, const std::string& path, int columns, int panel_width_px,
              int panel_height_px) {
  const int rows = (static_cast<int>(charts.size()) + columns - 1) / columns;
  cv::Mat canvas(rows * panel_height_px, columns * panel_width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < charts.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    DrawChart(canvas, cv::Rect(c * panel_width_px, r * panel_height_px, panel_width_px, panel_height_px), charts[i]);
  }
  WriteImage(path, canvas);
}

void WriteCellPng(const CellChart& chart, const std::string& path) {
  constexpr int kCellW = 140, kCellH = 60, kLeft = 110, kTop = 56, kBottom = 92, kRight = 20, kLine = 16;
  const int columns = static_cast<int>(chart.columns.size()), rows = static_cast<int>(chart.rows.size());
  const auto width_of = [](const std::string& text, double scale = kFontScale) {
    return cv::getTextSize(text, kFont, scale, 1, nullptr).width;
  };
  int legend_px = 0;
  for (const CellChart::Class& k : chart.classes) legend_px += 24 + width_of(k.label) + 22;
  // Wide enough for the cells, and for the title, the axis's label and the legend under them.
  const int width_px = std::max({kLeft + columns * kCellW + kRight, width_of(chart.title, 0.55) + 40,
                                 kLeft + width_of(chart.x_label) + kRight, kLeft + legend_px + kRight});
  cv::Mat canvas(kTop + rows * kCellH + kBottom, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto colour = [](unsigned rgb) { return cv::Scalar(rgb & 0xff, (rgb >> 8) & 0xff, (rgb >> 16) & 0xff); };
  const auto centred = [&](const std::string& text, cv::Point centre, double scale = kFontScale) {
    const cv::Size size = cv::getTextSize(text, kFont, scale, 1, nullptr);
    cv::putText(canvas, text, {centre.x - size.width / 2, centre.y + size.height / 2}, kFont, scale, kInk, 1, cv::LINE_AA);
  };
  centred(chart.title, {canvas.cols / 2, 18}, 0.55);
  for (int r = 0; r < rows; ++r) {
    const int y = kTop + (rows - 1 - r) * kCellH;  // the first row at the bottom
    centred(chart.rows[r], {kLeft - 40, y + kCellH / 2});
    for (int c = 0; c < columns; ++c) {
      const cv::Rect cell(kLeft + c * kCellW, y, kCellW, kCellH);
      const int k = chart.class_of[r][c];
      cv::rectangle(canvas, cell, k >= 0 ? colour(chart.classes[k].rgb) : cv::Scalar(255, 255, 255), cv::FILLED);
      cv::rectangle(canvas, cell, cv::Scalar(255, 255, 255), 2);
      const std::vector<std::string>& lines = chart.text[r][c];
      const int first = cell.y + kCellH / 2 - (static_cast<int>(lines.size()) - 1) * kLine / 2;
      for (size_t i = 0; i < lines.size(); ++i) centred(lines[i], {cell.x + kCellW / 2, first + static_cast<int>(i) * kLine});
    }
  }
  const int axis_y = kTop + rows * kCellH;
  for (int c = 0; c < columns; ++c) centred(chart.columns[c], {kLeft + c * kCellW + kCellW / 2, axis_y + 14});
  cv::putText(canvas, chart.x_label, {kLeft, axis_y + 40}, kFont, kFontScale, kInk, 1, cv::LINE_AA);
  cv::putText(canvas, chart.y_label, {6, kTop - 10}, kFont, kFontScale, kInk, 1, cv::LINE_AA);
  // The legend: a swatch and a name per class, in one row under the axis.
  int x = kLeft;
  for (const CellChart::Class& k : chart.classes) {
    cv::rectangle(canvas, cv::Rect(x, axis_y + 58, 18, 14), colour(k.rgb), cv::FILLED);
    cv::putText(canvas, k.label, {x + 24, axis_y + 70}, kFont, kFontScale, kInk, 1, cv::LINE_AA);
    x += 24 + width_of(k.label) + 22;
  }
  WriteImage(path, canvas);
}

}  // namespace heli::report

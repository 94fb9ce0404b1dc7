#pragma once
// Line charts as PNG (OpenCV drawing): the run folder's plots and the tools' figures.
// Deterministic: same data, same bytes.
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace heli::report {

/// Writes `image` as a PNG at `path`, making its folder; std::runtime_error naming it when it cannot.
void WriteImage(const std::string& path, const cv::Mat& image);

/// One line of a chart (or, with `markers`, its points alone: a scatter).
struct Series {
  std::string label;
  std::vector<double> x, y;
  bool markers{false};
};

/// One panel: axes with ticks, labelled lines and a legend.
struct Chart {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
};

/// Draws the charts in a grid of `columns` panels of panel_width x panel_height pixels and
/// writes a PNG; throws std::runtime_error when the file cannot be written.
void WritePng(const std::vector<Chart>& charts, const std::string& path, int columns = 2,
              int panel_width_px = 640, int panel_height_px = 360);

/// A grid of coloured cells with text in them, over two labelled axes (a heat map of verdicts).
struct CellChart {
  /// A kind of cell: its colour and its name in the legend.
  struct Class {
    std::string label;
    unsigned rgb;  ///< 0xRRGGBB
  };
  std::string title;
  std::string x_label, y_label;
  std::vector<std::string> columns;  ///< the x axis's labels, left to right
  std::vector<std::string> rows;     ///< the y axis's, bottom to top
  std::vector<Class> classes;
  /// Per row (bottom first) and column: the cell's class (an index into `classes`) and its
  /// lines of text.
  std::vector<std::vector<int>> class_of;
  std::vector<std::vector<std::vector<std::string>>> text;
};

/// Draws the cell chart and writes a PNG; throws std::runtime_error when the file cannot be written.
void WriteCellPng(const CellChart& chart, const std::string& path);

/// Tick positions for [lo, hi]: a 1-2-5 step giving about `target` ticks.
std::vector<double> NiceTicks(double lo, double hi, int target = 6);

}  // namespace heli::report

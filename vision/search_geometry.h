#pragma once
// Boxes around sub-pixel points, as the vision sensor's stages place their windows and patches.
#include <Eigen/Core>
#include <cmath>
#include <opencv2/core/types.hpp>

#include "core/field_pixels.h"
#include "vision/ncc.h"

namespace heli::vision {

// Integer top-left of a w x h box centred on a sub-pixel point (the centre of an even-sized
// box lies between pixels: top-left + (w - 1) / 2).
inline cv::Point TopLeftOf(const Eigen::Vector2d& centre_px, int w, int h) {
  return {static_cast<int>(std::lround(centre_px.x() - 0.5 * (w - 1))),
          static_cast<int>(std::lround(centre_px.y() - 0.5 * (h - 1)))};
}

inline Eigen::Vector2d CentreOf(const cv::Point& top_left, int w, int h) {
  return {top_left.x + 0.5 * (w - 1), top_left.y + 0.5 * (h - 1)};
}

inline bool Inside(const cv::Rect& box, const cv::Size& image) {
  return box.x >= 0 && box.y >= 0 && box.x + box.width <= image.width && box.y + box.height <= image.height;
}

inline PixelRect AsPixelRect(const cv::Rect& r) { return {r.x, r.y, r.width, r.height}; }

// The image pixel of the matched template's centre.
inline Eigen::Vector2d MatchedCentre(const cv::Rect& window, const NccMatch& m, const NccParams& ncc) {
  return Eigen::Vector2d(window.x, window.y) + m.offset_px +
         Eigen::Vector2d(0.5 * (ncc.template_width_px - 1), 0.5 * (ncc.template_height_px - 1));
}

}  // namespace heli::vision

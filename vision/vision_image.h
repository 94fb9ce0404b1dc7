#pragma once
// OpenCV views of the core image signal, for the vision stage's OpenCV calls.
#include <opencv2/core/mat.hpp>

#include "core/check.h"
#include "core/signals.h"

namespace heli::vision {

/// A CV_8UC1 header over the image's pixels (no copy); valid while `image` lives, read only.
inline cv::Mat AsMat(const Image& image) {
  HELI_CHECK(image.width > 0 && image.height > 0 && image.stride >= image.width,
             "image " << image.width << "x" << image.height << " stride " << image.stride);
  HELI_CHECK(
      image.pixels.size() >= static_cast<size_t>(image.stride) * (image.height - 1) + image.width,
      "image holds " << image.pixels.size() << " bytes, too few for its size");
  // cv::Mat has no const view; nothing here writes through it.
  return cv::Mat(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()),
                 static_cast<size_t>(image.stride));
}

}  // namespace heli::vision

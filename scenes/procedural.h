#pragma once
// Seeded building blocks of the procedural ground: tileable value noise and sharp-edged shapes
// drawn with wrap-around, so every texture repeats without a seam. Deterministic: our Rng,
// fixed summation order, OpenCV drawing (single-threaded) only.
#include <opencv2/core.hpp>

#include "core/rng.h"

namespace heli::scenes {

/// Multi-octave value noise on a size_px square that tiles seamlessly: the coarsest lattice
/// has base_cells cells per side, each octave doubles it (amplitude times persistence) until a
/// cell is two texels. Normalized to zero mean and unit standard deviation.
cv::Mat1f TileableFbm(int size_px, int base_cells, double persistence, Rng& rng);

/// Quantizes normalized noise into `levels` equally spaced gray bands in 0..1: contours of
/// every orientation with sharp edges.
cv::Mat1f Posterize(const cv::Mat1f& noise_z, int levels);

/// Sizes of the shapes drawn by DrawShapes.
struct ShapeSpec {
  int count{0};
  double min_diameter_px{1};
  double max_diameter_px{2};
};

/// Draws `spec.count` filled, anti-aliased shapes of random gray (irregular polygons of 3..7
/// corners and ellipses) at uniform random places on an 8-bit square, wrapped at its edges.
void DrawShapes(cv::Mat1b& image, const ShapeSpec& spec, Rng& rng);

}  // namespace heli::scenes

#pragma once
// Image-space occluders: a shade in front of the lens (the paper's piece of paper held over
// part of the lens), out of focus, sliding in from one side of the image over a time window.
// It replaces the scene's radiance where it covers the image, before the CCD's effects: the
// field program does (field_shader.h), with the coverage computed here.
#include <string>
#include <vector>

#include "core/signals.h"

namespace heli::scenes {

/// One scripted shade.
struct ImageOccluderParams {
  std::string side{"left"};      ///< edge of the image it comes in from: left, right, top or bottom
  double start_s{0.0};           ///< when it starts to slide in [s]
  double end_s{1e9};             ///< when it has slid out again [s]
  double ramp_s{2.0};            ///< time to slide in to `fraction` (and out before end_s) [s]
  double fraction{0.5};          ///< share of the image width (height for top/bottom) covered once in
  double edge_softness_px{30.0}; ///< width of its blurred edge across the field [field px]: it is defocused
  double radiance{0.05};         ///< what it shows: dark paper in shadow (fraction of full scale)

  template <class V>
  void Visit(V& v) {
    v("side", side); v("start_s", start_s); v("end_s", end_s); v("ramp_s", ramp_s);
    v("fraction", fraction); v("edge_softness_px", edge_softness_px); v("radiance", radiance);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid

  /// The share of the image it covers at time t_s (0 before start, ramps, 0 after end).
  double FractionAt(double t_s) const;
  /// 0..1: how much it covers field pixel (u, v) of a width x height field at t_s.
  double Coverage(double t_s, double u_px, double v_px, int width_px, int height_px) const;
};

/// A scene holds at most this many.
constexpr int kMaxImageOccluders = 8;

/// The share of a width x height field left open at t_s by all the shades together: pixels
/// (sampled every 4th column and row) that each shade covers less than half. 0: a total cover.
double OpenShare(const std::vector<ImageOccluderParams>& occluders, double t_s, int width_px, int height_px);

}  // namespace heli::scenes

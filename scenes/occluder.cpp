#include "scenes/occluder.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"

namespace heli::scenes {
namespace {

double Smoothstep(double x) {
  const double t = std::clamp(x, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

bool Horizontal(const std::string& side) { return side == "left" || side == "right"; }

}  // namespace

std::vector<std::string> ImageOccluderParams::Validate() const {
  config::Problems p;
  p.Require(side == "left" || side == "right" || side == "top" || side == "bottom", "side",
            "must be one of: left, right, top, bottom (got \"" + side + "\")");
  p.Require(std::isfinite(start_s) && start_s >= 0, "start_s", "must be >= 0");
  p.Require(std::isfinite(ramp_s) && ramp_s >= 0, "ramp_s", "must be >= 0");
  p.Require(std::isfinite(end_s) && end_s >= start_s + 2 * ramp_s, "end_s", "must be at least start_s + 2 ramp_s");
  p.Require(std::isfinite(fraction) && fraction >= 0 && fraction <= 1, "fraction", "must be in 0..1");
  p.Require(std::isfinite(edge_softness_px) && edge_softness_px >= 0, "edge_softness_px", "must be >= 0");
  p.Require(std::isfinite(radiance) && radiance >= 0 && radiance <= 1, "radiance", "must be in 0..1");
  return p.Take();
}

double ImageOccluderParams::FractionAt(double t_s) const {
  if (t_s <= start_s || t_s >= end_s) return 0.0;
  if (ramp_s == 0.0) return fraction;
  const double in = std::min((t_s - start_s) / ramp_s, 1.0), out = std::min((end_s - t_s) / ramp_s, 1.0);
  return fraction * std::min(in, out);
}

double ImageOccluderParams::Coverage(double t_s, double u_px, double v_px, int width_px, int height_px) const {
  const double f = FractionAt(t_s);
  if (f == 0.0) return 0.0;
  // Distance of the pixel centre from the side it comes in from, and the edge's position; the
  // image spans [-0.5, size - 0.5] in pixel coordinates.
  const bool horizontal = Horizontal(side);
  const double size = horizontal ? width_px : height_px;
  const double x = horizontal ? u_px : v_px;
  const double depth = (side == "left" || side == "top") ? x + 0.5 : size - 0.5 - x;
  const double edge = f * size;
  if (edge_softness_px == 0.0) return depth < edge ? 1.0 : 0.0;
  return 1.0 - Smoothstep((depth - edge) / edge_softness_px + 0.5);
}

double OpenShare(const std::vector<ImageOccluderParams>& occluders, double t_s, int width_px, int height_px) {
  if (occluders.empty()) return 1.0;
  constexpr int kStepPx = 4;
  long open = 0, sampled = 0;
  for (int v = kStepPx / 2; v < height_px; v += kStepPx) {
    for (int u = kStepPx / 2; u < width_px; u += kStepPx) {
      ++sampled;
      open += std::all_of(occluders.begin(), occluders.end(), [&](const ImageOccluderParams& o) {
        return o.Coverage(t_s, u, v, width_px, height_px) < 0.5;
      });
    }
  }
  return sampled ? static_cast<double>(open) / static_cast<double>(sampled) : 1.0;
}

}  // namespace heli::scenes

#include "scenes/scene_params.h"

#include <cmath>

#include "core/config.h"

namespace heli::scenes {
namespace {

bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

bool Finite(double x) { return std::isfinite(x); }

}  // namespace

std::vector<std::string> GroundLayerParams::Validate() const {
  config::Problems p;
  p.Require(Finite(tile_m) && tile_m > 0, "tile_m", "must be > 0");
  p.Require(IsPowerOfTwo(texture_px) && texture_px >= 16 && texture_px <= 4096, "texture_px",
            "must be a power of two in 16..4096");
  p.Require(Finite(contrast) && contrast >= 0 && contrast <= 1, "contrast", "must be in 0..1");
  const double texel_m = tile_m / texture_px;
  p.Require(Finite(noise_cell_m) && noise_cell_m >= 2 * texel_m && noise_cell_m <= tile_m,
            "noise_cell_m", "must be between two texels (tile_m / texture_px * 2) and tile_m");
  p.Require(Finite(noise_persistence) && noise_persistence > 0 && noise_persistence <= 1,
            "noise_persistence", "must be in (0, 1]");
  p.Require(Finite(patch_weight) && patch_weight >= 0 && patch_weight <= 1, "patch_weight",
            "must be in 0..1");
  p.Require(patch_levels >= 2 && patch_levels <= 16, "patch_levels", "must be in 2..16");
  p.Require(Finite(shapes_per_m2) && shapes_per_m2 >= 0 &&
                shapes_per_m2 * tile_m * tile_m <= 1e6,
            "shapes_per_m2", "must be >= 0, at most 1e6 shapes per tile");
  p.Require(Finite(shape_min_m) && shape_min_m > 0, "shape_min_m", "must be > 0");
  p.Require(Finite(shape_max_m) && shape_max_m >= shape_min_m && shape_max_m <= tile_m / 2,
            "shape_max_m", "must be in shape_min_m..tile_m/2");
  p.Require(Finite(max_anisotropy) && max_anisotropy >= 1 && max_anisotropy <= 16,
            "max_anisotropy", "must be in 1..16");
  return p.Take();
}

std::vector<std::string> GroundParams::Validate() const {
  config::Problems p;
  p.Require(style == "grass", "style", "must be one of: grass (got \"" + style + "\")");
  p.Require(Finite(extent_m) && extent_m >= 10 && extent_m <= 1e5, "extent_m",
            "must be in 10..1e5 m");
  p.Require(Finite(mean_albedo) && mean_albedo >= 0 && mean_albedo <= 1, "mean_albedo",
            "must be in 0..1");
  p.Nest("fine", fine.Validate());
  p.Nest("mid", mid.Validate());
  p.Nest("large", large.Validate());
  return p.Take();
}

std::vector<std::string> SceneParams::Validate() const {
  config::Problems p;
  p.Nest("ground", ground.Validate());
  p.Require(Finite(brightness) && brightness >= 0 && brightness <= 10, "brightness",
            "must be in 0..10");
  p.Require(Finite(contrast) && contrast >= 0 && contrast <= 10, "contrast", "must be in 0..10");
  p.Require(Finite(sky_radiance) && sky_radiance >= 0 && sky_radiance <= 1, "sky_radiance",
            "must be in 0..1");
  p.Require(Finite(near_m) && near_m > 0, "near_m", "must be > 0");
  // The ratio only where near_m is valid: a bad near_m is reported once, above.
  p.Require(Finite(far_m) && far_m > near_m && (near_m <= 0 || far_m / near_m <= 1e7), "far_m",
            "must be > near_m and at most 1e7 * near_m (depth precision)");
  for (size_t i = 0; i < image_occluders.size(); ++i) {
    p.Nest("image_occluders." + std::to_string(i), image_occluders[i].Validate());
  }
  for (size_t i = 0; i < objects.size(); ++i) p.Nest("objects." + std::to_string(i), objects[i].Validate());
  for (size_t i = 0; i < boxes.size(); ++i) p.Nest("boxes." + std::to_string(i), boxes[i].Validate());
  p.Nest("lighting", lighting.Validate());
  return p.Take();
}

}  // namespace heli::scenes

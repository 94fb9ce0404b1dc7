#include "scenes/scene_params.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/config.h"
#include "scenes/ground_style.h"

namespace heli::scenes {
namespace {

bool IsPowerOfTwo(int n) { return n > 0 && (n & (n - 1)) == 0; }

bool Finite(double x) { return std::isfinite(x); }

bool InRange(double x, double lo, double hi) { return Finite(x) && x >= lo && x <= hi; }
bool Positive(double x) { return Finite(x) && x > 0; }
bool OnTheGround(const Eigen::Vector3d& p_ned) { return p_ned.allFinite() && p_ned.z() == 0; }
bool Albedo(double x) { return InRange(x, 0, 1); }
constexpr double kMaxGroundM = 1e5;  // the ground quad's largest extent: nothing lies further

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
  p.Require(anisotropic_taps >= 1 && anisotropic_taps <= 4, "anisotropic_taps", "must be in 1..4");
  return p.Take();
}

std::vector<std::string> AirfieldParams::Validate() const {
  config::Problems p;
  p.Require(OnTheGround(threshold_ned_m), "threshold_ned_m", "must be finite with down = 0 (the ground)");
  p.Require(InRange(heading_deg, -360, 360), "heading_deg", "must be in -360..360 deg");
  p.Require(InRange(length_m, 100, kMaxGroundM), "length_m", "must be in 100..1e5 m");
  p.Require(InRange(width_m, 10, 200), "width_m", "must be in 10..200 m");
  p.Require(Albedo(paved_albedo), "paved_albedo", "must be in 0..1");
  p.Require(Albedo(marking_albedo), "marking_albedo", "must be in 0..1");
  p.Require(InRange(threshold_setback_m, 0, 0.25 * length_m), "threshold_setback_m", "must be in 0..length_m/4");
  p.Require(InRange(threshold_stripe_length_m, 0, 0.25 * length_m), "threshold_stripe_length_m",
            "must be in 0..length_m/4");
  p.Require(Positive(threshold_stripe_width_m), "threshold_stripe_width_m", "must be > 0");
  // Stripes and spaces alternate; the centre space is double: 2n - 1 + 1 widths in all.
  p.Require(threshold_stripes >= 0 && threshold_stripes % 2 == 0 &&
                (!Positive(threshold_stripe_width_m) || 2 * threshold_stripes * threshold_stripe_width_m <= width_m),
            "threshold_stripes", "must be even and >= 0, the stripes and their spaces within width_m");
  p.Require(InRange(centreline_start_m, 0, 0.5 * length_m), "centreline_start_m", "must be in 0..length_m/2");
  p.Require(Positive(centreline_stripe_m), "centreline_stripe_m", "must be > 0");
  p.Require(InRange(centreline_gap_m, 0, kMaxGroundM), "centreline_gap_m", "must be >= 0");
  p.Require(InRange(centreline_width_m, 0, 0.5 * width_m), "centreline_width_m", "must be in 0..width_m/2");
  p.Require(InRange(side_stripe_width_m, 0, 0.25 * width_m), "side_stripe_width_m", "must be in 0..width_m/4");
  p.Require(InRange(aiming_point_distance_m, 0, 0.5 * length_m), "aiming_point_distance_m",
            "must be in 0..length_m/2");
  p.Require(InRange(aiming_point_length_m, 0, 0.25 * length_m), "aiming_point_length_m", "must be in 0..length_m/4");
  p.Require(InRange(aiming_point_width_m, 0, 0.25 * width_m), "aiming_point_width_m", "must be in 0..width_m/4");
  p.Require(InRange(aiming_point_spacing_m, 0, width_m - 2 * std::max(aiming_point_width_m, 0.0)),
            "aiming_point_spacing_m", "must be in 0..width_m - 2 aiming_point_width_m");
  p.Require(Finite(taxiway_offset_m) && std::abs(taxiway_offset_m) <= kMaxGroundM &&
                (taxiway_offset_m == 0 || std::abs(taxiway_offset_m) >= 0.5 * (width_m + taxiway_width_m)),
            "taxiway_offset_m", "must be 0 (no taxiway) or clear of the runway: |offset| >= (width_m + taxiway_width_m)/2");
  p.Require(InRange(taxiway_width_m, 0, 200), "taxiway_width_m", "must be in 0..200 m");
  p.Require(InRange(taxiway_line_width_m, 0, taxiway_width_m / 8), "taxiway_line_width_m",
            "must be in 0..taxiway_width_m/8");
  p.Require(Albedo(taxiway_marking_albedo), "taxiway_marking_albedo", "must be in 0..1");
  return p.Take();
}

GroundLayerParams PavementParams::OnTileOf(const GroundLayerParams& fine) const {
  GroundLayerParams layer = fine;
  layer.contrast = contrast;
  layer.noise_cell_m = noise_cell_m;
  layer.noise_persistence = noise_persistence;
  layer.patch_weight = patch_weight;
  layer.patch_levels = patch_levels;
  layer.shapes_per_m2 = shapes_per_m2;
  layer.shape_min_m = shape_min_m;
  layer.shape_max_m = shape_max_m;
  return layer;
}

std::vector<std::string> WaveMotion::Validate() const {
  config::Problems p;
  p.Require(InRange(speed_mps, 0, 50), "speed_mps", "must be in 0..50 m/s");
  p.Require(InRange(direction_deg, -360, 360), "direction_deg", "must be in -360..360 deg");
  return p.Take();
}

std::vector<std::string> SeaParams::Validate() const {
  config::Problems p;
  p.Nest("fine", fine.Validate());
  p.Nest("mid", mid.Validate());
  p.Nest("large", large.Validate());
  p.Require(InRange(whitecap_threshold, 0, 1), "whitecap_threshold", "must be in 0..1");
  p.Require(InRange(whitecap_band, 1e-3, 1), "whitecap_band", "must be in 0.001..1");
  p.Require(Albedo(whitecap_albedo), "whitecap_albedo", "must be in 0..1");
  p.Require(InRange(glint_threshold, 0, 2), "glint_threshold", "must be in 0..2");
  p.Require(InRange(glint_band, 1e-3, 1), "glint_band", "must be in 0.001..1");
  p.Require(InRange(glint_radiance, 0, 1), "glint_radiance", "must be in 0..1");
  return p.Take();
}

std::vector<std::string> UrbanParams::Validate() const {
  config::Problems p;
  p.Require(InRange(grid_heading_deg, -360, 360), "grid_heading_deg", "must be in -360..360 deg");
  p.Require(InRange(block_length_m, 10, 10000), "block_length_m", "must be in 10..10000 m");
  p.Require(InRange(block_width_m, 10, 10000), "block_width_m", "must be in 10..10000 m");
  p.Require(InRange(street_width_m, 1, 0.5 * std::min(block_length_m, block_width_m)), "street_width_m",
            "must be in 1 m..half the smaller block spacing");
  // Streets keep their order and every block keeps some building: jitter below half of
  // what is left of the smaller spacing once a street is taken off.
  const double room = std::min(block_length_m, block_width_m) - street_width_m;
  p.Require(InRange(street_jitter_m, 0, 0.5 * room - 1), "street_jitter_m",
            "must be in 0..(min(block_length_m, block_width_m) - street_width_m)/2 - 1 m");
  p.Require(InRange(carriageway_width_m, 0, street_width_m - 2 * std::max(kerb_width_m, 0.0)),
            "carriageway_width_m", "must be in 0..street_width_m - 2 kerb_width_m");
  p.Require(InRange(kerb_width_m, 0, 1), "kerb_width_m", "must be in 0..1 m");
  p.Require(InRange(lane_line_width_m, 0, 0.5 * carriageway_width_m), "lane_line_width_m",
            "must be in 0..carriageway_width_m/2");
  p.Require(Positive(lane_dash_m), "lane_dash_m", "must be > 0");
  p.Require(InRange(lane_gap_m, 0, 1000), "lane_gap_m", "must be in 0..1000 m");
  p.Require(InRange(building_split_min, 0.05, 0.5), "building_split_min", "must be in 0.05..0.5");
  p.Require(Albedo(roof_albedo_min), "roof_albedo_min", "must be in 0..1");
  p.Require(Albedo(roof_albedo_max) && roof_albedo_max >= roof_albedo_min, "roof_albedo_max",
            "must be in roof_albedo_min..1");
  p.Require(InRange(parapet_width_m, 0, 5), "parapet_width_m", "must be in 0..5 m");
  p.Require(Albedo(parapet_albedo), "parapet_albedo", "must be in 0..1");
  p.Require(Albedo(sidewalk_albedo), "sidewalk_albedo", "must be in 0..1");
  p.Require(Albedo(asphalt_albedo), "asphalt_albedo", "must be in 0..1");
  p.Require(Albedo(kerb_albedo), "kerb_albedo", "must be in 0..1");
  p.Require(Albedo(marking_albedo), "marking_albedo", "must be in 0..1");
  return p.Take();
}

std::vector<std::string> GroundImageParams::Validate() const {
  config::Problems p;
  p.Require(!image_path.empty(), "image_path", "must name an image file (relative to the scene file)");
  p.Require(InRange(metres_per_pixel, 1e-4, 1e3), "metres_per_pixel", "must be in 1e-4..1e3 m");
  p.Require(OnTheGround(origin_ned_m), "origin_ned_m", "must be finite with down = 0 (the ground)");
  p.Require(InRange(heading_deg, -360, 360), "heading_deg", "must be in -360..360 deg");
  p.Require(Albedo(fill_albedo), "fill_albedo", "must be in 0..1");
  return p.Take();
}

std::vector<std::string> GroundParams::Validate() const {
  config::Problems p;
  const std::optional<GroundStyle> parsed = ParseGroundStyle(style);
  p.Require(parsed.has_value(), "style", std::string("must be one of: ") + GroundStyleNames() + " (got \"" + style + "\")");
  p.Require(Finite(extent_m) && extent_m >= 10 && extent_m <= 1e5, "extent_m",
            "must be in 10..1e5 m");
  p.Require(Finite(mean_albedo) && mean_albedo >= 0 && mean_albedo <= 1, "mean_albedo",
            "must be in 0..1");
  const GroundStyle checked = parsed.value_or(GroundStyle::kGrass);  // an unknown style: as grass
  if (UsesLayers(checked)) {
    p.Nest("fine", fine.Validate());
    p.Nest("mid", mid.Validate());
    p.Nest("large", large.Validate());
  }
  if (BakesCoarseLayers(checked) && mid.Validate().empty() && large.Validate().empty()) {
    // One texture of the large tile at the mid layer's texels (BakeCoarseLayers).
    const double repeats = large.tile_m / mid.tile_m;
    p.Require(std::abs(repeats - std::round(repeats)) <= 1e-6 * repeats, "large.tile_m",
              "must be a whole number of mid.tile_m (the two layers are baked into one texture; " +
                  std::to_string(large.tile_m) + " / " + std::to_string(mid.tile_m) + " = " +
                  std::to_string(repeats) + ")");
    p.Require(std::round(repeats) * mid.texture_px <= 8192, "large.tile_m",
              "at most 8192 / mid.texture_px mid tiles (the baked texture's side)");
    p.Require(large.tile_m / large.texture_px >= mid.tile_m / mid.texture_px, "large.texture_px",
              "its texels must not be finer than mid's (the baked texture has mid's)");
  }
  switch (checked) {
    case GroundStyle::kGrass: break;
    case GroundStyle::kAirfield:
      p.Nest("airfield", airfield.Validate());
      // The pavement's keys as a layer on the fine layer's tile (its own problems are fine's).
      if (fine.Validate().empty()) p.Nest("airfield.asphalt", airfield.asphalt.OnTileOf(fine).Validate());
      break;
    case GroundStyle::kSea: p.Nest("sea", sea.Validate()); break;
    case GroundStyle::kUrban: p.Nest("urban", urban.Validate()); break;
    case GroundStyle::kImage: p.Nest("image", image.Validate()); break;
  }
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
  p.Require(InRange(far_m, 1, 1e6), "far_m", "must be in 1..1e6 m");
  p.Require(image_occluders.size() <= static_cast<size_t>(kMaxImageOccluders), "image_occluders",
            "at most " + std::to_string(kMaxImageOccluders) + " (the field program's uniforms)");
  for (size_t i = 0; i < image_occluders.size(); ++i) {
    p.Nest("image_occluders." + std::to_string(i), image_occluders[i].Validate());
  }
  for (size_t i = 0; i < objects.size(); ++i) p.Nest("objects." + std::to_string(i), objects[i].Validate());
  for (size_t i = 0; i < boxes.size(); ++i) p.Nest("boxes." + std::to_string(i), boxes[i].Validate());
  p.Nest("lighting", lighting.Validate());
  p.Nest("waves", waves.Validate());
  p.Require(waves.calm() || ground.style == "sea", "waves", "are the sea's: the ground style must be sea (got \"" + ground.style + "\")");
  return p.Take();
}

std::vector<std::string> ResolveWorld(SceneParams& scene, const std::string& world_dir) {
  config::Problems p;
  if (!scene.waves.calm()) {
    p.Nest("waves", world::ResolveWaves(scene.waves, world::LoadSeaStateTable(world_dir + "/sea.yaml")));
  }
  std::optional<world::BoatTable> boats;
  const auto resolve = [&](const std::string& key, world::TrajectoryParams& trajectory) {
    if (trajectory.boat.empty() || trajectory.seakeeping) return;
    if (!boats) boats = world::LoadBoatTable(world_dir + "/boats.yaml");
    p.Nest(key + ".trajectory", world::ResolveBoat(trajectory, *boats));
  };
  for (size_t i = 0; i < scene.objects.size(); ++i) resolve("objects." + std::to_string(i), scene.objects[i].trajectory);
  for (size_t i = 0; i < scene.boxes.size(); ++i) resolve("boxes." + std::to_string(i), scene.boxes[i].trajectory);
  return p.Take();
}

}  // namespace heli::scenes

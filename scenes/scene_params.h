#pragma once
// What a scene file (scenes/grass.yaml) holds: the ground and its lighting, plus the render's
// clip planes. Keys are the field names; every default is documented here and in grass.yaml.
#include <string>
#include <vector>

#include "scenes/lighting.h"
#include "scenes/objects.h"
#include "scenes/occluder.h"

namespace heli::scenes {

/// One scale of the procedural ground texture: a seeded, seamlessly tiling square of texels.
struct GroundLayerParams {
  double tile_m{20.0};              ///< side of the square the texture repeats over [m]
  int texture_px{1024};             ///< texels along a side (a power of two, 16..4096)
  double contrast{0.6};             ///< weight of the layer's deviation from mid-gray in the albedo
  double noise_cell_m{0.5};         ///< coarsest value-noise cell; octaves halve it to 2 texels [m]
  double noise_persistence{0.6};    ///< amplitude ratio from one noise octave to the next
  double patch_weight{0.5};         ///< share of sharp-edged patches (posterized noise) vs smooth noise
  int patch_levels{4};              ///< gray bands of the posterized noise
  double shapes_per_m2{8.0};        ///< sharp-edged stones/polygons/ellipses per square metre
  double shape_min_m{0.06};         ///< smallest shape's diameter [m]
  double shape_max_m{0.4};          ///< largest shape's diameter [m]
  bool field_integration{true};     ///< sample both frame rows of a field line (the CCD sums them)
  double max_anisotropy{1.0};       ///< anisotropic filtering limit (1 = off): for tilted views

  template <class V>
  void Visit(V& v) {
    v("tile_m", tile_m);
    v("texture_px", texture_px);
    v("contrast", contrast);
    v("noise_cell_m", noise_cell_m);
    v("noise_persistence", noise_persistence);
    v("patch_weight", patch_weight);
    v("patch_levels", patch_levels);
    v("shapes_per_m2", shapes_per_m2);
    v("shape_min_m", shape_min_m);
    v("shape_max_m", shape_max_m);
    v("field_integration", field_integration);
    v("max_anisotropy", max_anisotropy);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// The flat ground at down = 0: a large quad re-centred under the camera, textured with three
/// layers whose tile sizes share no simple ratio, so that no repeat is visible.
struct GroundParams {
  std::string style{"grass"};  ///< texture generator; "grass" is the one there is so far
  double extent_m{600.0};      ///< side of the ground quad around the camera's nadir [m]
  double mean_albedo{0.5};     ///< albedo of the ground where every layer is mid-gray
  /// ~2 cm texels: stones, clods and grass tufts, the corners a 30x28 template locks onto.
  /// The one layer minified at working heights, so the one whose filtering shows: field
  /// integration gives the field pixel's 1:2 footprint exactly (llvmpipe pays ~1.6x for it).
  GroundLayerParams fine{};
  /// ~0.2 m texels: worn patches, clover, molehills. Magnified below ~70 m: filtered plainly.
  GroundLayerParams mid{.tile_m = 111.7, .texture_px = 512, .contrast = 0.25, .noise_cell_m = 8.0,
                        .noise_persistence = 0.55, .patch_weight = 0.5, .patch_levels = 4,
                        .shapes_per_m2 = 0.02, .shape_min_m = 0.5, .shape_max_m = 2.5,
                        .field_integration = false};
  /// ~1.4 m texels: fields, tracks and large-scale shading over hundreds of metres.
  GroundLayerParams large{.tile_m = 733.3, .texture_px = 512, .contrast = 0.2,
                          .noise_cell_m = 120.0, .noise_persistence = 0.5, .patch_weight = 0.4,
                          .patch_levels = 3, .shapes_per_m2 = 2e-4, .shape_min_m = 10.0,
                          .shape_max_m = 60.0, .field_integration = false};

  template <class V>
  void Visit(V& v) {
    v("style", style);
    v("extent_m", extent_m);
    v("mean_albedo", mean_albedo);
    v("fine", fine);
    v("mid", mid);
    v("large", large);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// A scene: the ground, its lighting and the render's depth range. Radiance is a fraction of
/// the camera's full scale (1 = 255 DN at unit gain, before sensor effects).
struct SceneParams {
  GroundParams ground;
  double brightness{1.0};    ///< radiance of an albedo-1 surface in sun and sky (shadows keep lighting.ambient_fraction)
  double contrast{1.0};      ///< scales the albedo's deviation from its mean (haze < 1 < sharp sun)
  double sky_radiance{0.9};  ///< radiance where no ground is seen (above the horizon)
  double near_m{0.05};       ///< near clip plane [m]: closest a surface may come to the lens
  double far_m{5000.0};      ///< far clip plane [m]
  std::vector<ImageOccluderParams> image_occluders;  ///< scripted shades in front of the lens
  std::vector<FlatObjectParams> objects;             ///< targets, roofs, markings, fixed or moving
  std::vector<BoxObjectParams> boxes;                ///< car bodies, buildings: 3-D, fixed or moving
  LightingParams lighting;                           ///< sun, sky, cloud shadows, brightness over time

  template <class V>
  void Visit(V& v) {
    v("ground", ground);
    v("brightness", brightness);
    v("contrast", contrast);
    v("sky_radiance", sky_radiance);
    v("near_m", near_m);
    v("far_m", far_m);
    v("image_occluders", image_occluders);
    v("objects", objects);
    v("boxes", boxes);
    v("lighting", lighting);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

}  // namespace heli::scenes

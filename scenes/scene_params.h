#pragma once
// What a scene file (scenes/grass.yaml) holds: the ground and its lighting, plus the render's
// clip planes. Keys are the field names; every default is documented here and in grass.yaml
// (the other styles' defaults in scenes/<style>.yaml).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "scenes/lighting.h"
#include "scenes/objects.h"
#include "scenes/occluder.h"
#include "world/sea_state.h"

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
  /// Filter taps along the pixel footprint's long axis (1..4), each filtered for its share:
  /// 2 gives a field pixel's 1:2 footprint (two frame rows) exactly at nadir; 1 takes the
  /// footprint's area (sharper across, a little aliasing along). Each tap costs ~0.85 ms
  /// of llvmpipe per 756x288 field.
  int anisotropic_taps{1};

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
    v("anisotropic_taps", anisotropic_taps);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// The pavement's texture: the procedural generator's pattern keys (as GroundLayerParams),
/// on the fine layer's tile and texels: the two share one two-channel texture, so one
/// (field-integrated) sample gives both.
struct PavementParams {
  double contrast{0.3};           ///< weight of the pavement's deviation from mid-gray
  double noise_cell_m{0.4};       ///< coarsest value-noise cell [m]
  double noise_persistence{0.7};  ///< amplitude ratio from one noise octave to the next
  double patch_weight{0.3};       ///< share of sharp-edged patches vs smooth noise
  int patch_levels{3};            ///< gray bands of the posterized noise
  double shapes_per_m2{12.0};     ///< stones and repairs per square metre
  double shape_min_m{0.04};       ///< smallest shape's diameter [m]
  double shape_max_m{0.2};        ///< largest shape's diameter [m]

  template <class V>
  void Visit(V& v) {
    v("contrast", contrast);
    v("noise_cell_m", noise_cell_m);
    v("noise_persistence", noise_persistence);
    v("patch_weight", patch_weight);
    v("patch_levels", patch_levels);
    v("shapes_per_m2", shapes_per_m2);
    v("shape_min_m", shape_min_m);
    v("shape_max_m", shape_max_m);
  }
  /// The layer it makes on `fine`'s tile and texels.
  GroundLayerParams OnTileOf(const GroundLayerParams& fine) const;
};

/// style "airfield": a runway with ICAO Annex 14 markings (precision approach, code 4), a
/// parallel taxiway, and the ground's layers (grass) around them. The markings are drawn in
/// world coordinates by the shader, so they never repeat; the pavement is a tiling texture.
struct AirfieldParams {
  Eigen::Vector3d threshold_ned_m{-200.0, -15.0, 0.0};  ///< centre of the threshold line (down 0) [m]
  double heading_deg{0.0};         ///< direction from the threshold along the runway [deg]
  double length_m{2000.0};         ///< threshold to threshold [m]
  double width_m{45.0};            ///< paved width [m]
  double paved_albedo{0.28};       ///< albedo of the asphalt where its texture is mid-gray
  PavementParams asphalt;          ///< aggregate, cracks and repairs (on the fine layer's texels)
  double marking_albedo{0.85};              ///< white paint
  double threshold_setback_m{6.0};          ///< threshold line to the threshold stripes [m]
  double threshold_stripe_length_m{30.0};   ///< [m]
  double threshold_stripe_width_m{1.8};     ///< stripes and the spaces between them [m]
  int threshold_stripes{12};                ///< both sides together, double space at the centre
  double centreline_start_m{80.0};          ///< threshold to the first centreline stripe [m]
  double centreline_stripe_m{30.0};         ///< [m]
  double centreline_gap_m{20.0};            ///< [m]
  double centreline_width_m{0.9};           ///< [m]
  double side_stripe_width_m{0.9};          ///< at either edge [m]
  double aiming_point_distance_m{300.0};    ///< threshold to the aiming-point markings [m]
  double aiming_point_length_m{45.0};       ///< [m]
  double aiming_point_width_m{6.0};         ///< [m]
  double aiming_point_spacing_m{18.0};      ///< between their inner edges [m]
  double taxiway_offset_m{180.0};           ///< runway to taxiway centreline, to the right (< 0 left) [m]
  double taxiway_width_m{23.0};             ///< [m]
  double taxiway_line_width_m{0.15};        ///< centreline and the edges' double lines [m]
  double taxiway_marking_albedo{0.7};       ///< yellow paint, as the gray camera sees it

  template <class V>
  void Visit(V& v) {
    v("threshold_ned_m", threshold_ned_m);
    v("heading_deg", heading_deg);
    v("length_m", length_m);
    v("width_m", width_m);
    v("paved_albedo", paved_albedo);
    v("asphalt", asphalt);
    v("marking_albedo", marking_albedo);
    v("threshold_setback_m", threshold_setback_m);
    v("threshold_stripe_length_m", threshold_stripe_length_m);
    v("threshold_stripe_width_m", threshold_stripe_width_m);
    v("threshold_stripes", threshold_stripes);
    v("centreline_start_m", centreline_start_m);
    v("centreline_stripe_m", centreline_stripe_m);
    v("centreline_gap_m", centreline_gap_m);
    v("centreline_width_m", centreline_width_m);
    v("side_stripe_width_m", side_stripe_width_m);
    v("aiming_point_distance_m", aiming_point_distance_m);
    v("aiming_point_length_m", aiming_point_length_m);
    v("aiming_point_width_m", aiming_point_width_m);
    v("aiming_point_spacing_m", aiming_point_spacing_m);
    v("taxiway_offset_m", taxiway_offset_m);
    v("taxiway_width_m", taxiway_width_m);
    v("taxiway_line_width_m", taxiway_line_width_m);
    v("taxiway_marking_albedo", taxiway_marking_albedo);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// How one wave layer's texture moves over the ground.
struct WaveMotion {
  double speed_mps{1.0};      ///< [m/s]
  double direction_deg{0.0};  ///< direction it travels towards [deg from north]

  template <class V>
  void Visit(V& v) {
    v("speed_mps", speed_mps);
    v("direction_deg", direction_deg);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// style "sea": the ground's three layers are wave textures, each moving with its own
/// velocity; whitecaps where the two long-wave layers crest together, sun glints on the
/// ripples. Everything a tracker could lock onto moves with the water.
struct SeaParams {
  WaveMotion fine{.speed_mps = 1.25, .direction_deg = 70.0};  ///< ripples (~1 m)
  WaveMotion mid{.speed_mps = 3.9, .direction_deg = 45.0};    ///< wind sea (~10 m)
  WaveMotion large{.speed_mps = 9.7, .direction_deg = 30.0};  ///< swell (~60 m)
  double whitecap_threshold{0.8};  ///< mean of the mid and large samples (0..1) where foam starts
  double whitecap_band{0.03};      ///< ...over which it fades in (soft foam edge)
  double whitecap_albedo{0.85};    ///< foam
  double glint_threshold{1.02};    ///< fine sample plus the mid's deviation (0..2) where the sun glints
  double glint_band{0.04};         ///< ...over which the glint fades in
  double glint_radiance{0.6};      ///< added radiance of a full glint (fraction of full scale)

  template <class V>
  void Visit(V& v) {
    v("fine", fine);
    v("mid", mid);
    v("large", large);
    v("whitecap_threshold", whitecap_threshold);
    v("whitecap_band", whitecap_band);
    v("whitecap_albedo", whitecap_albedo);
    v("glint_threshold", glint_threshold);
    v("glint_band", glint_band);
    v("glint_radiance", glint_radiance);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// style "urban": a grid of streets, each offset from the regular grid by a seeded random
/// amount (stream "scenes.ground.urban"), so no short period repeats; blocks of four
/// buildings whose roofs differ in gray; streets with a dashed centre line, kerbs and
/// sidewalks. Drawn analytically in world coordinates; the layers add texture to all of it.
struct UrbanParams {
  double grid_heading_deg{15.0};     ///< direction of the streets along block_length_m [deg]
  double block_length_m{90.0};       ///< street spacing along grid_heading_deg (centre to centre) [m]
  double block_width_m{70.0};        ///< street spacing across it [m]
  double street_jitter_m{8.0};       ///< each street's offset from the regular grid: uniform in +- [m]
  double street_width_m{16.0};       ///< building line to building line [m]
  double carriageway_width_m{7.0};   ///< kerb to kerb: two 3.5 m lanes [m]
  double kerb_width_m{0.15};         ///< [m]
  double lane_line_width_m{0.12};    ///< dashed centre line [m]
  double lane_dash_m{3.0};           ///< [m]
  double lane_gap_m{6.0};            ///< [m]
  double building_split_min{0.3};    ///< each block splits into 2x2 buildings at fractions in min..1-min
  double roof_albedo_min{0.25};      ///< roofs' albedo: uniform in min..max per building
  double roof_albedo_max{0.65};
  double parapet_width_m{0.4};       ///< dark rim along every building's edge [m]
  double parapet_albedo{0.15};
  double sidewalk_albedo{0.5};
  double asphalt_albedo{0.22};
  double kerb_albedo{0.7};
  double marking_albedo{0.85};

  template <class V>
  void Visit(V& v) {
    v("grid_heading_deg", grid_heading_deg);
    v("block_length_m", block_length_m);
    v("block_width_m", block_width_m);
    v("street_jitter_m", street_jitter_m);
    v("street_width_m", street_width_m);
    v("carriageway_width_m", carriageway_width_m);
    v("kerb_width_m", kerb_width_m);
    v("lane_line_width_m", lane_line_width_m);
    v("lane_dash_m", lane_dash_m);
    v("lane_gap_m", lane_gap_m);
    v("building_split_min", building_split_min);
    v("roof_albedo_min", roof_albedo_min);
    v("roof_albedo_max", roof_albedo_max);
    v("parapet_width_m", parapet_width_m);
    v("parapet_albedo", parapet_albedo);
    v("sidewalk_albedo", sidewalk_albedo);
    v("asphalt_albedo", asphalt_albedo);
    v("kerb_albedo", kerb_albedo);
    v("marking_albedo", marking_albedo);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// style "image": the ground is an image file (read as 8-bit gray: 0..255 is albedo 0..1),
/// laid flat like a map; outside it a flat fill.
struct GroundImageParams {
  std::string image_path;                     ///< relative to the scene file (absolute once loaded)
  double metres_per_pixel{0.05};              ///< ground size of one image pixel [m]
  Eigen::Vector3d origin_ned_m{0.0, 0.0, 0.0};  ///< centre of the top-left pixel (down 0) [m]
  double heading_deg{0.0};                    ///< direction of the image's top (row 0) [deg from north]
  double fill_albedo{0.5};                    ///< albedo outside the image

  template <class V>
  void Visit(V& v) {
    v("image_path", image_path);
    v("metres_per_pixel", metres_per_pixel);
    v("origin_ned_m", origin_ned_m);
    v("heading_deg", heading_deg);
    v("fill_albedo", fill_albedo);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// The flat ground at down = 0: a large quad re-centred under the camera, textured with three
/// layers whose tile sizes share no simple ratio, so that no repeat is visible.
struct GroundParams {
  /// grass, airfield, sea, urban or image (scenes/<style>.yaml; ground_style.h). Only the
  /// style's own section is a key: a section of another style is an unknown key.
  std::string style{"grass"};
  double extent_m{600.0};      ///< side of the ground quad around the camera's nadir [m]
  double mean_albedo{0.5};     ///< albedo of the ground where every layer is mid-gray
  /// ~2 cm texels: stones, clods and grass tufts, the corners a 30x28 template locks onto.
  /// The one layer minified at working heights, so the one whose filtering shows: two taps
  /// give the field pixel's 1:2 footprint exactly at nadir (~1 DN rms from a supersampled
  /// pixel; one tap ~2.5 DN, for ~1 ms less of llvmpipe per field).
  GroundLayerParams fine{.anisotropic_taps = 2};
  /// ~0.2 m texels: worn patches, clover, molehills. Magnified below ~70 m: filtered plainly.
  GroundLayerParams mid{.tile_m = 111.7, .texture_px = 512, .contrast = 0.25, .noise_cell_m = 8.0,
                        .noise_persistence = 0.55, .patch_weight = 0.5, .patch_levels = 4,
                        .shapes_per_m2 = 0.02, .shape_min_m = 0.5, .shape_max_m = 2.5};
  /// ~1.4 m texels: fields, tracks and large-scale shading over hundreds of metres.
  /// Baked with mid into one texture (BakeCoarseLayers; filtered with mid's taps) but the
  /// sea's: its tile a whole number of mid tiles (7: the two repeat together only every 782 m).
  GroundLayerParams large{.tile_m = 781.9, .texture_px = 512, .contrast = 0.2,
                          .noise_cell_m = 120.0, .noise_persistence = 0.5, .patch_weight = 0.4,
                          .patch_levels = 3, .shapes_per_m2 = 2e-4, .shape_min_m = 10.0,
                          .shape_max_m = 60.0};
  AirfieldParams airfield;    ///< style "airfield" only
  SeaParams sea;              ///< style "sea" only
  UrbanParams urban;          ///< style "urban" only
  GroundImageParams image;    ///< style "image" only (which has no layers)

  // `style` comes first: it decides which sections are keys (when reading, too).
  template <class V>
  void Visit(V& v) {
    v("style", style);
    v("extent_m", extent_m);
    v("mean_albedo", mean_albedo);
    if (style != "image") {
      v("fine", fine);
      v("mid", mid);
      v("large", large);
    }
    if (style == "airfield") v("airfield", airfield);
    if (style == "sea") v("sea", sea);
    if (style == "urban") v("urban", urban);
    if (style == "image") v("image", image);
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
  double far_m{5000.0};      ///< ground deeper than this along the optical axis is sky [m]
  std::vector<ImageOccluderParams> image_occluders;  ///< scripted shades in front of the lens
  std::vector<FlatObjectParams> objects;             ///< targets, roofs, markings, fixed or moving
  std::vector<BoxObjectParams> boxes;                ///< car bodies, buildings: 3-D, fixed or moving
  LightingParams lighting;                           ///< sun, sky, cloud shadows, brightness over time
  world::SeaWavesParams waves;                       ///< the sea's waves (world/sea.yaml's states): boats ride them

  template <class V>
  void Visit(V& v) {
    v("ground", ground);
    v("brightness", brightness);
    v("contrast", contrast);
    v("sky_radiance", sky_radiance);
    v("far_m", far_m);
    v("image_occluders", image_occluders);
    v("objects", objects);
    v("boxes", boxes);
    v("lighting", lighting);
    v("waves", waves);
  }
  std::vector<std::string> Validate() const;  ///< every problem, empty when valid
};

/// Resolves the scene's sea state (world_dir/sea.yaml) and its riding boats' seakeeping
/// (world_dir/boats.yaml), each table read only when the scene names one; the problems are keyed
/// as in the scene ("waves.sea_state: ...").
std::vector<std::string> ResolveWorld(SceneParams& scene, const std::string& world_dir);

}  // namespace heli::scenes

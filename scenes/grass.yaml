# A grass field: the default scene. Every value here is the code's default
# (scenes/scene_params.h); tests/scenes/scene_files_test.cpp keeps the two in step.
# Radiance is a fraction of the camera's full scale (1 = 255 DN at unit gain).
ground:
  style: grass           # grass, airfield, sea, urban or image (scenes/<style>.yaml)
  extent_m: 600.0        # ground square around the camera's nadir [m]: covers the view up to ~150 m high and +-60 deg tilt at 20 m
  mean_albedo: 0.5       # albedo where every layer is mid-gray: mid-scale radiance
  # Three layers: fine (20 m tile) shares no simple ratio with mid (111.7 m); large (781.9 m = 7 mid
  # tiles) is baked with mid into one texture (one fetch), so the two repeat together every 782 m.
  fine:                  # ~2 cm texels: stones, clods and tufts, the corners a 30x28 template locks onto at 20 m
    tile_m: 20.0
    texture_px: 1024
    contrast: 0.6        # weight of the layer's deviation from mid-gray in the albedo
    noise_cell_m: 0.5    # coarsest value-noise cell [m]; octaves halve it down to 2 texels
    noise_persistence: 0.6  # amplitude ratio from one octave to the next
    patch_weight: 0.5    # share of sharp-edged patches (posterized noise) vs smooth noise
    patch_levels: 4      # gray bands of the posterized noise
    shapes_per_m2: 8.0   # sharp-edged polygons/ellipses: ~12 in every 0.9 m x 1.7 m template at 20 m
    shape_min_m: 0.06    # two pixels across at 20 m
    shape_max_m: 0.4
    anisotropic_taps: 2  # filter taps along the pixel footprint's long axis (1..4): 2 is a field pixel's 1:2 footprint exactly at nadir; llvmpipe pays ~1 ms a tap
  mid:                   # ~0.2 m texels: worn patches, clover, molehills
    tile_m: 111.7
    texture_px: 512
    contrast: 0.25
    noise_cell_m: 8.0
    noise_persistence: 0.55
    patch_weight: 0.5
    patch_levels: 4
    shapes_per_m2: 0.02
    shape_min_m: 0.5
    shape_max_m: 2.5
    anisotropic_taps: 1  # filter taps along the footprint's long axis (1..4): magnified, one is exact
  large:                 # ~1.5 m texels: fields, tracks and shading over hundreds of metres; a whole number of mid tiles
    tile_m: 781.9
    texture_px: 512
    contrast: 0.2
    noise_cell_m: 120.0
    noise_persistence: 0.5
    patch_weight: 0.4
    patch_levels: 3
    shapes_per_m2: 0.0002
    shape_min_m: 10.0
    shape_max_m: 60.0
    anisotropic_taps: 1  # filter taps along the footprint's long axis (1..4): magnified, one is exact
brightness: 1.0          # radiance of an albedo-1 surface (the sun's strength)
contrast: 1.0            # scales the albedo's deviation from its mean (< 1: haze, overcast)
sky_radiance: 0.9        # radiance where no ground is seen (above the horizon)
far_m: 5000.0            # ground deeper than this along the optical axis is sky [m]
lighting:
  sun_elevation_deg: 55.0   # above the horizon: sets the length of the objects' shadows
  sun_azimuth_deg: 135.0    # from north through east: the sun in the south-east, shadows to the north-west
  ambient_fraction: 0.3     # the sky's share of the light: what a shadow keeps (clear day)
  clouds:
    cover: 0.0              # share of the ground in cloud shadow (0: clear sky)
    scale_m: 300.0          # typical cloud size [m]
    velocity_ne_mps: [4.0, 2.0]  # drift with the wind aloft [m/s]
    edge_width: 0.3         # penumbra width, as a share of the pattern's contrast
  brightness_changes: []    # [{at_s, factor <= 1}, ...]: linear between, held outside
image_occluders: []         # shades in front of the lens: [{side, start_s, end_s, ramp_s, fraction, edge_softness_px, radiance}]
objects: []                 # flat objects (targets, markings): see scenes/moving_target.yaml
boxes: []                   # 3-D boxes standing on the ground (cars, buildings): see scenes/moving_target.yaml

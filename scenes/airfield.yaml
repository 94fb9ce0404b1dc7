# An airfield: a 45 m x 2000 m runway with ICAO Annex 14 markings (precision approach
# runway, aerodrome code 4), a parallel taxiway, grass around. The markings are drawn in
# world coordinates by the shader (exact box-filtered rectangles), so they never tile; the
# pavement and grass are tiling textures. The airfield section here is the code's default
# (scenes/scene_params.h, AirfieldParams); tests/scenes/scene_files_test.cpp keeps them in step.
# Radiance is a fraction of the camera's full scale (1 = 255 DN at unit gain).
ground:
  style: airfield        # grass, airfield, sea, urban or image
  extent_m: 600.0        # ground square around the camera's nadir [m]
  mean_albedo: 0.5       # albedo of the grass where every layer is mid-gray
  # The grass: the default scene's three layers (scenes/grass.yaml explains each key).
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
  airfield:
    threshold_ned_m: [-200.0, -15.0, 0.0]  # centre of the threshold line [m], down 0: the scenario's origin lies 200 m down the runway, 7.5 m inside its right edge
    heading_deg: 0.0       # direction from the threshold along the runway [deg from north]
    length_m: 2000.0       # threshold to threshold [m]: a regional code 4 runway
    width_m: 45.0          # [m]: ICAO's width for code letters D-F
    paved_albedo: 0.28     # weathered asphalt, darker than the grass
    asphalt:               # the pavement's texture: the generator's pattern keys, on the fine layer's tile and texels (one two-channel texture: one sample for grass and asphalt)
      contrast: 0.3        # weight of its deviation from mid-gray: asphalt is smoother than grass, a harder scene for templates
      noise_cell_m: 0.4    # coarsest value-noise cell [m]: aggregate and worn patches
      noise_persistence: 0.7  # grainy: much energy in the fine octaves
      patch_weight: 0.3    # share of sharp-edged patches (repairs, stains) vs smooth noise
      patch_levels: 3      # gray bands of the posterized noise
      shapes_per_m2: 12.0  # stones and repairs per square metre
      shape_min_m: 0.04    # two texels [m]
      shape_max_m: 0.2     # [m]
    marking_albedo: 0.85   # white paint
    threshold_setback_m: 6.0         # threshold line to the threshold stripes [m] (ICAO: 6 m)
    threshold_stripe_length_m: 30.0  # [m] (ICAO: at least 30 m)
    threshold_stripe_width_m: 1.8    # stripes and their spaces [m] (ICAO: about 1.8 m)
    threshold_stripes: 12            # both sides together (ICAO: 12 for a 45 m runway), double space at the centre
    centreline_start_m: 80.0         # threshold to the first centreline stripe [m]: beyond the stripes and the designation number
    centreline_stripe_m: 30.0        # [m] (ICAO: at least 30 m ...)
    centreline_gap_m: 20.0           # [m] (... stripe plus gap 50-75 m)
    centreline_width_m: 0.9          # [m] (ICAO: 0.9 m on category II/III runways)
    side_stripe_width_m: 0.9         # at either edge [m] (ICAO: 0.9 m on runways 30 m wide or more)
    aiming_point_distance_m: 300.0   # threshold to the aiming-point markings [m] (ICAO: 300 m for 1200-2400 m landing distance)
    aiming_point_length_m: 45.0      # [m] (ICAO: 45-60 m)
    aiming_point_width_m: 6.0        # [m] (ICAO: 6-10 m)
    aiming_point_spacing_m: 18.0     # between their inner edges [m] (ICAO: 18-22.5 m)
    taxiway_offset_m: 180.0          # runway to taxiway centreline, to the right (< 0: left; 0: none) [m] (ICAO: 180 m, code E)
    taxiway_width_m: 23.0            # [m] (ICAO: 23 m, code E)
    taxiway_line_width_m: 0.15       # taxiway centreline and the edges' double lines, 0.15 m apart [m]
    taxiway_marking_albedo: 0.7      # yellow paint as the gray camera sees it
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

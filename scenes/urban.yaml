# A city: a grid of streets, each offset from the regular grid by a seeded random amount
# (stream "scenes.ground.urban": no short period repeats), blocks of four buildings with
# roofs of varied gray and dark parapets, streets with a dashed centre line, kerbs and
# sidewalks. Drawn analytically in world coordinates (box-filtered edges); the three layers
# add texture to all of it. The urban section is the code's default (UrbanParams,
# scenes/scene_params.h); tests/scenes/scene_files_test.cpp keeps them in step.
# Radiance is a fraction of the camera's full scale (1 = 255 DN at unit gain).
ground:
  style: urban           # grass, airfield, sea, urban or image
  extent_m: 600.0        # ground square around the camera's nadir [m]
  mean_albedo: 0.4       # the pivot of contrast below: about the city's mean albedo
  # Texture on roofs and streets (keys explained in scenes/grass.yaml).
  fine:                  # ~2 cm texels: gravel, vents, tar seams
    tile_m: 20.0            # side of the square the texture repeats over [m]
    texture_px: 1024        # texels along a side (power of two)
    contrast: 0.2           # roof gravel and road grain: texture for templates on every surface
    noise_cell_m: 0.5       # coarsest value-noise cell [m]; octaves halve it down to 2 texels
    noise_persistence: 0.6  # amplitude ratio from one octave to the next
    patch_weight: 0.4       # share of sharp-edged patches (posterized noise) vs smooth noise
    patch_levels: 4         # gray bands of the posterized noise
    shapes_per_m2: 3.0      # vents, patches, tar seams: corners on every roof
    shape_min_m: 0.05       # smallest shape's diameter [m]
    shape_max_m: 0.6        # largest shape's diameter [m]
    anisotropic_taps: 2  # filter taps along the pixel footprint's long axis (1..4): 2 is a field pixel's 1:2 footprint exactly at nadir; llvmpipe pays ~1 ms a tap
  mid:                   # ~0.2 m texels: stains, patches, roof fittings
    tile_m: 111.7           # side of the square the texture repeats over [m]
    texture_px: 512         # texels along a side (power of two)
    contrast: 0.12          # stains and repairs
    noise_cell_m: 8.0       # coarsest value-noise cell [m]; octaves halve it down to 2 texels
    noise_persistence: 0.55 # amplitude ratio from one octave to the next
    patch_weight: 0.5       # share of sharp-edged patches (posterized noise) vs smooth noise
    patch_levels: 4         # gray bands of the posterized noise
    shapes_per_m2: 0.02     # sharp-edged polygons/ellipses per square metre
    shape_min_m: 0.5        # smallest shape's diameter [m]
    shape_max_m: 2.5        # largest shape's diameter [m]
    anisotropic_taps: 1  # filter taps along the footprint's long axis (1..4): magnified, one is exact
  large:                 # ~1.4 m texels: weathering over whole blocks
    tile_m: 781.9           # side of the square the texture repeats over [m]
    texture_px: 512         # texels along a side (power of two)
    contrast: 0.08          # weathering from block to block
    noise_cell_m: 120.0     # coarsest value-noise cell [m]; octaves halve it down to 2 texels
    noise_persistence: 0.5  # amplitude ratio from one octave to the next
    patch_weight: 0.4       # share of sharp-edged patches (posterized noise) vs smooth noise
    patch_levels: 3         # gray bands of the posterized noise
    shapes_per_m2: 0.0002   # sharp-edged polygons/ellipses per square metre
    shape_min_m: 10.0       # smallest shape's diameter [m]
    shape_max_m: 60.0       # largest shape's diameter [m]
    anisotropic_taps: 1  # filter taps along the footprint's long axis (1..4): magnified, one is exact
  urban:
    grid_heading_deg: 15.0     # direction of the streets along block_length_m [deg]: not parallel to a north-up image
    block_length_m: 90.0       # street spacing along the grid heading, centre to centre [m]: a European city block
    block_width_m: 70.0        # street spacing across it [m]
    street_jitter_m: 8.0       # each street's offset from the regular grid, uniform in +- [m]: no two blocks alike
    street_width_m: 16.0       # building line to building line [m]: the carriageway plus two 4.5 m sidewalks
    carriageway_width_m: 7.0   # kerb to kerb [m]: two 3.5 m lanes
    kerb_width_m: 0.15         # kerbstone [m]
    lane_line_width_m: 0.12    # dashed centre line [m] (German RMS: 0.12 m in towns)
    lane_dash_m: 3.0           # [m] (RMS in towns: 3 m dash ...)
    lane_gap_m: 6.0            # [m] (... 6 m gap)
    building_split_min: 0.3    # each block splits into 2x2 buildings at fractions in 0.3..0.7 of its span
    roof_albedo_min: 0.25      # roofs: uniform in min..max per building (tar, gravel, concrete, tiles)
    roof_albedo_max: 0.65
    parapet_width_m: 0.4       # dark rim along every building's edge [m]: parapets and their shadows
    parapet_albedo: 0.15
    sidewalk_albedo: 0.5       # concrete slabs
    asphalt_albedo: 0.22
    kerb_albedo: 0.7
    marking_albedo: 0.85       # white paint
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

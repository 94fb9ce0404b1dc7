# A lifeboat adrift on the open sea (the moving-target case at sea): the sea style of
# scenes/sea.yaml with a boat drifting at 0.4 m/s, riding the waves of sea state 3 (heave, roll
# and pitch: world/boat_motion.h), passing under the start point at t = 0. Only `waves`, `boxes`
# and `objects` differ from scenes/sea.yaml.
ground:
  style: sea             # grass, airfield, sea, urban or image
  extent_m: 600.0        # ground square around the camera's nadir [m]
  mean_albedo: 0.15      # deep water reflects little: ~38 DN at full brightness
  # Smooth noise only (no sharp patches, no shapes): water has no edges. The tiles share no
  # simple ratio, as grass's (keys explained in scenes/grass.yaml).
  fine:                  # ripples ~1 m: they carry the glints
    tile_m: 23.3            # shares no simple ratio with the other tiles
    texture_px: 1024        # ~2.3 cm texels
    contrast: 0.25          # ripples: faint shading
    noise_cell_m: 1.0       # ripples about 1 m long
    noise_persistence: 0.55 # amplitude ratio from one octave to the next
    patch_weight: 0.0       # water has no sharp edges
    patch_levels: 2         # unused (patch_weight 0); the smallest valid value
    shapes_per_m2: 0.0      # no stones on water
    shape_min_m: 0.1        # unused (no shapes); valid values
    shape_max_m: 0.2        # unused (no shapes)
    anisotropic_taps: 2  # filter taps along the pixel footprint's long axis (1..4): 2 is a field pixel's 1:2 footprint exactly at nadir; llvmpipe pays ~1 ms a tap
  mid:                   # wind sea ~10 m
    tile_m: 111.7           # side of the square the texture repeats over [m]
    texture_px: 512         # texels along a side (power of two)
    contrast: 0.2           # wind-sea shading
    noise_cell_m: 10.0      # wind waves about 10 m long
    noise_persistence: 0.5  # amplitude ratio from one octave to the next
    patch_weight: 0.0       # share of sharp-edged patches (posterized noise) vs smooth noise
    patch_levels: 2         # gray bands of the posterized noise
    shapes_per_m2: 0.0      # sharp-edged polygons/ellipses per square metre
    shape_min_m: 1.0        # smallest shape's diameter [m]
    shape_max_m: 2.0        # largest shape's diameter [m]
    anisotropic_taps: 1  # filter taps along the footprint's long axis (1..4): magnified, one is exact
  large:                 # swell ~60 m
    tile_m: 733.3           # side of the square the texture repeats over [m]
    texture_px: 512         # texels along a side (power of two)
    contrast: 0.15          # swell shading
    noise_cell_m: 60.0      # swell about 60 m long
    noise_persistence: 0.5  # amplitude ratio from one octave to the next
    patch_weight: 0.0       # share of sharp-edged patches (posterized noise) vs smooth noise
    patch_levels: 2         # gray bands of the posterized noise
    shapes_per_m2: 0.0      # sharp-edged polygons/ellipses per square metre
    shape_min_m: 10.0       # smallest shape's diameter [m]
    shape_max_m: 20.0       # largest shape's diameter [m]
    anisotropic_taps: 1  # filter taps along the footprint's long axis (1..4): magnified, one is exact
  sea:
    fine:                  # each layer's texture moves over the ground with this velocity
      speed_mps: 1.25      # c for L = 1 m [m/s]
      direction_deg: 70.0  # direction it travels towards [deg from north]: short waves spread around the wind
    mid:
      speed_mps: 3.9       # c for L = 10 m [m/s]
      direction_deg: 45.0  # the wind's direction
    large:
      speed_mps: 9.7       # c for L = 60 m [m/s]
      direction_deg: 30.0  # swell from a distant storm, off the wind
    whitecap_threshold: 0.8  # mean of the mid and large samples (0..1; mean 0.5, sd ~0.14) where foam starts: ~2 % of the surface
    whitecap_band: 0.03      # ...over which it fades in: soft foam edges
    whitecap_albedo: 0.85    # foam
    glint_threshold: 1.02    # fine sample plus the mid sample's deviation (0..2; mean 0.5, sd ~0.28) where a ripple mirrors the sun: ~3 % of the surface
    glint_band: 0.04         # ...over which a glint fades in
    glint_radiance: 0.6      # added radiance of a full glint (fraction of full scale, times brightness)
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
objects:
  - name: target                   # a dark canopy hatch the helicopter can follow
    length_m: 1.2
    width_m: 1.2
    height_m: 0.91
    albedo: 0.05
    trajectory: &drift             # the boat's (the hatch moves with it)
      kind: drift
      centre_ne_m: [0.0, 0.0]      # where it is at t = 0
      heading_deg: 60.0
      velocity_ne_mps: [0.2, 0.35] # wind and current: ~0.4 m/s
      boat: lifeboat               # rides the waves as world/boats.yaml's lifeboat
boxes:
  - name: lifeboat                 # the hull above the water line; length along its heading
    length_m: 7.5
    width_m: 2.6
    height_m: 0.9                  # freeboard [m]
    albedo: 0.6                    # orange canopy and hull, in gray
    trajectory: *drift
waves:                             # the sea's waves (world/sea.yaml): the boat rides them, the radar altimeter sees them
  sea_state: SS3                   # Bales' North Atlantic mean: Hs 0.88 m, Tp 7.5 s
  direction_deg: 30.0              # travelling towards the north-north-east, as the swell layer

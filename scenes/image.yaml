# The ground from an image file, laid flat like a map: read as 8-bit gray, 0..255 is albedo
# 0..1 (brightness 1 and contrast 1 give back the image's gray levels as radiance); a flat
# fill outside it. This scene shows scenes/images/test_pattern.png (made by
# make_test_pattern.py there): 320 x 240 px = 16 m x 12 m, centred on the scenario's
# origin, top to the north. Radiance is a fraction of the camera's full scale.
ground:
  style: image           # grass, airfield, sea, urban or image
  extent_m: 600.0        # ground square around the camera's nadir [m]
  mean_albedo: 0.5       # the pivot of contrast below (the image's mid-gray)
  image:
    image_path: images/test_pattern.png  # relative to this file; a missing or unreadable file is an error naming this file and key
    metres_per_pixel: 0.05               # ground size of one image pixel [m]: a field pixel's width at ~40 m
    origin_ned_m: [5.975, -7.975, 0.0]   # centre of the top-left pixel [m], down 0: puts the image's centre on the origin
    heading_deg: 0.0                     # direction of the image's top (row 0) [deg from north]; columns run 90 deg to its right
    fill_albedo: 0.5                     # albedo outside the image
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

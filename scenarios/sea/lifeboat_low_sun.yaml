# The lifeboat adrift in sea state 3 under a low sun: 15 deg above the horizon in the
# west-south-west (250 deg), so the boat's shadow lies 3.4 m long across the water beside it,
# and more of the ripples mirror the sun (glint_threshold 0.95 against the scene's 1.02: 1.6
# rather than 1.9 standard deviations above the mean, about 5 % of the surface glinting
# instead of 3 %). Otherwise scenarios/sea/lifeboat_ss3.yaml: 15 kt
# westerly with Dryden turbulence, the hatch followed from t = 0, the extended observer told the
# sea state. The glints are the water texture's (a threshold on its ripples), not yet the sun's
# reflection by the waves' slopes.
seed: 11
duration_s: 30
scene: ../../scenes/lifeboat.yaml
scene_params:
  lighting: {sun_elevation_deg: 15.0, sun_azimuth_deg: 250.0}
  ground: {sea: {glint_threshold: 0.95}}
vision:
  observer: {mode: extended, sea_elevation_sigma_m: 0.22, sea_peak_period_s: 7.5}  # SS3 as reported
  target: {enabled: true, side_m: 1.2, height_m: 0.91}
plant:
  environment:
    wind_ned: [0.0, 7.717, 0.0]   # 15 kt from the west
    turbulence: {w20_kt: 15}
initial: {altitude_m: 20, heading_deg: 270, north_m: 3, east_m: -2}
events:
  - {at_s: 0, follow_target: true, offset_from_target_ne_m: [0.0, 0.0]}  # straight above the hatch
metrics: {settle_s: 5}
criteria:
  - {metric: target_hold_error_rms_m, max: 0.5}      # true position relative to the hatch, after capture
  - {metric: target_hold_error_max_m, max: 0.91}     # ADS-33E's desired +-3 ft, relative
  - {metric: target_relative_error_rms_m, max: 0.2}  # the relative estimate vs. the truth
  - {metric: target_tracked_share, min: 0.95}
  - {metric: hold_height_error_max_m, max: 0.61}     # ADS-33E's desired +-2 ft, above the mean sea
  - {metric: target_integrity_misleading, max: 0}    # relative: no estimate offered past its HPL
  - {metric: integrity_misleading, max: 0}           # ground: the same
  - {metric: fault_false_alarms, max: 0}             # the waves and the boat raise no sensor fault
  - {metric: diverged, max: 0}

# Hovering over a lifeboat adrift in sea state 3 (scenes/lifeboat.yaml: Hs 0.88 m, Tp 7.5 s; the
# boat heaving, rolling and pitching on the waves, drifting at 0.4 m/s) in a 15 kt westerly with
# Dryden turbulence. The helicopter starts 20 m up, 3 m north and 2 m west of the boat, and
# follows the dark hatch on its canopy (the marker designation: vision.target's square, here
# 1.2 m at 0.91 m above the water line) from t = 0. The ground estimate is over water and
# unusable: the hold flies on the relative estimate alone, its velocity relative to the boat
# (control/position_hold.h). The height is held above the mean sea: the extended observer (the
# accelerometers with the radio altimeter) told the sea state (Hs / 4, Tp), the water's
# elevation under the beam two states of its own (vision/observer.h).
seed: 3
duration_s: 30
scene: ../../scenes/lifeboat.yaml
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

# Hovering over a lifeboat under way in sea state 3: 4 m/s (7.8 kt) on 060, then a 90 deg turn
# to starboard at 3 deg/s from t = 8 s (30 s long), then on 150 (world/trajectory.h, kind
# under_way; its heave, roll and pitch the boat's response at its heading and speed). 15 kt
# westerly with Dryden turbulence. The helicopter starts at rest 20 m up, 6 m ahead of the boat
# on its course (as moving_target: accelerating nose down, the camera looks back at the boat
# coming; from straight above, the hatch leaves the field's top edge within 0.8 s), heading
# 060, and follows the hatch from t = 0: it takes up the boat's 4 m/s, then keeps up through the
# turn on the relative estimate (the boat's velocity taken steady over the smoothing's 0.5 s: a
# turn at 3 deg/s accelerates it by 0.21 m/s^2).
seed: 7
duration_s: 45
scene: ../../scenes/lifeboat.yaml
scene_params:
  objects:
    - name: target
      length_m: 1.2
      width_m: 1.2
      height_m: 0.91
      albedo: 0.05
      trajectory: &under_way
        kind: under_way
        centre_ne_m: [0.0, 0.0]
        heading_deg: 60.0
        speed_mps: 4.0
        turn_start_s: 8.0
        turn_deg: 90.0
        turn_rate_dps: 3.0
        boat: lifeboat
  boxes:
    - name: lifeboat
      length_m: 7.5
      width_m: 2.6
      height_m: 0.9
      albedo: 0.6
      trajectory: *under_way
vision:
  observer: {mode: extended, sea_elevation_sigma_m: 0.22, sea_peak_period_s: 7.5}  # SS3 as reported
  target: {enabled: true, side_m: 1.2, height_m: 0.91}
plant:
  environment:
    wind_ned: [0.0, 7.717, 0.0]   # 15 kt from the west
    turbulence: {w20_kt: 15}
initial: {altitude_m: 20, heading_deg: 60, north_m: 3.0, east_m: 5.196}  # 6 m along 060
events:
  - {at_s: 0, follow_target: true, offset_from_target_ne_m: [0.0, 0.0]}  # straight above the hatch
metrics: {settle_s: 8}   # caught up with the boat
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

# A 90 deg pedal turn in hover at 20 m above the grass, calm air: the features' templates must
# turn with the view (warped from their stored patches, refreshed every 15 deg) for the
# estimate to hold through it.
seed: 1
duration_s: 30
scene: ../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
events:
  - {at_s: 5, heading_deg: 90}   # a step of the heading command: the heading loop turns at its 15 deg/s limit
criteria:
  - {metric: horizontal_estimate_error_max_m, max: 0.3}   # measured vs. true, throughout the turn
  - {metric: heading_estimate_error_max_deg, max: 2.0}
  - {metric: min_features_tracked, min: 4}
  - {metric: heading_settling_time_s, max: 10.0}          # the turn completed (within 2 deg) inside 10 s
  - {metric: hold_horizontal_error_max_m, max: 1.0}       # true position within 1 m of the hold point throughout
  - {metric: diverged, max: 0}

# Height changes by the collective, as the paper's HIL run: hovering at 20 m over grass, the
# height command steps to 30 m, then down to 15 m. The height model climbs and descends at
# 2 m/s; the vision estimate must keep the position through the change of scale (features
# placed at one height, tracked at another) and the controller the hold point.
seed: 6
duration_s: 50
scene: ../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
events:
  - {at_s: 5, altitude_m: 30}
  - {at_s: 25, altitude_m: 15}
metrics: {settle_s: 5}
criteria:
  # measured vs. true, through both changes: 0.062 m (0.128 m when refreshed patches were
  # centred on the predicted pixel, taking on the height's error)
  - {metric: horizontal_estimate_error_max_m, max: 0.1}
  - {metric: height_estimate_error_max_m, max: 0.6}
  - {metric: hold_horizontal_error_max_m, max: 1.0}       # true position within 1 m of the hold point
  - {metric: min_features_tracked, min: 4}
  - {metric: diverged, max: 0}

# Occlusions with two total losses (the second half of the paper's Figure 5): hovering at 20 m
# over grass, shades slide in front of the lens from the left and the right; twice one covers
# the whole image for 1.5 s, so every feature is lost. The vision sensor coasts, then must find
# new features within 1 s of the image opening again and re-anchor without a jump.
seed: 3
duration_s: 40
scene: ../scenes/grass.yaml
scene_params:
  image_occluders:
    - {side: left,  start_s: 8.0,  ramp_s: 1.5, end_s: 12.0, fraction: 0.6, edge_softness_px: 40.0, radiance: 0.08}
    - {side: right, start_s: 14.0, ramp_s: 1.0, end_s: 17.5, fraction: 1.0, edge_softness_px: 40.0, radiance: 0.08}  # total 15.0-16.5 s
    - {side: right, start_s: 20.0, ramp_s: 1.5, end_s: 24.0, fraction: 0.5, edge_softness_px: 40.0, radiance: 0.08}
    - {side: left,  start_s: 26.0, ramp_s: 1.0, end_s: 29.5, fraction: 1.0, edge_softness_px: 40.0, radiance: 0.08}  # total 27.0-28.5 s
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: horizontal_estimate_error_max_m, max: 1.0}   # measured vs. true position, the estimates offered as usable
  - {metric: horizontal_estimate_error_coasting_max_m, max: 1.0}   # and through the covers: coasted ...
  - {metric: horizontal_estimate_error_lost_max_m, max: 1.0}       # ... and lost
  - {metric: hold_horizontal_error_max_m, max: 1.0}       # true position within 1 m of the hold point after 5 s
  - {metric: reacquisition_time_max_s, max: 1.0}          # features in use within 1 s of the image opening
  - {metric: total_covers, min: 2}                        # both total losses happened
  - {metric: diverged, max: 0}

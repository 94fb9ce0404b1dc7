# The paper's Figure 5, its HIL time history, over grass at 20 m: in the first 20 s a pedal
# input turns the helicopter by 90 deg (the heading command steps; the turn runs at the 15 deg/s
# limit), then a collective input changes the height (20 -> 25 m), then for 24 s the image is
# covered several times on the left or the right, twice so that all features are lost for a
# moment. Measured against true position throughout.
seed: 11
duration_s: 66
scene: ../scenes/grass.yaml
scene_params:
  image_occluders:
    - {side: left,  start_s: 38.0, ramp_s: 1.5, end_s: 42.0, fraction: 0.6, edge_softness_px: 40.0, radiance: 0.08}
    - {side: right, start_s: 43.0, ramp_s: 1.0, end_s: 46.5, fraction: 1.0, edge_softness_px: 40.0, radiance: 0.08}  # total 44.0-45.5 s
    - {side: right, start_s: 48.0, ramp_s: 1.5, end_s: 52.0, fraction: 0.5, edge_softness_px: 40.0, radiance: 0.08}
    - {side: left,  start_s: 54.0, ramp_s: 1.0, end_s: 57.5, fraction: 1.0, edge_softness_px: 40.0, radiance: 0.08}  # total 55.0-56.5 s
    - {side: left,  start_s: 58.5, ramp_s: 1.0, end_s: 61.5, fraction: 0.4, edge_softness_px: 40.0, radiance: 0.08}
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
events:
  - {at_s: 3, heading_deg: 90}    # the pedal input
  - {at_s: 22, altitude_m: 25}    # the collective input
metrics: {settle_s: 2}
criteria:
  - {metric: horizontal_estimate_error_max_not_lost_m, max: 1.0}  # measured vs. true, covers included
  - {metric: horizontal_estimate_error_rms_m, max: 0.15}
  - {metric: heading_estimate_error_max_deg, max: 2.0}
  - {metric: heading_settling_time_s, max: 10.0}
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  - {metric: reacquisition_time_max_s, max: 1.0}
  - {metric: total_covers, min: 2}
  - {metric: diverged, max: 0}

# The camera drops fields in hover at 20 m over the grass: a third of them from 15 s to 30 s
# (each field's lot drawn from the seed and its time), then all of them from 35 s to 37 s. A
# vision cycle whose field did not come coasts on the aiding sensors; the monitor reports the
# camera silent once 5 of the last 25 cycles had none. Through the share the features carry the
# estimate between the gaps; through the blackout it coasts, the controller holds attitude and
# height, and the map's features re-anchor the estimate when the fields come back.
seed: 1
duration_s: 50
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 15, until_s: 30, camera_fields_dropped: 0.33}
  - {at_s: 35, until_s: 37, camera_fields_dropped: 1}
criteria:
  - {metric: fault_detection_time_max_s, max: 1.5}        # 5 cycles without a field: 0.2 s when none comes
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: horizontal_estimate_error_max_m, max: 0.5}   # measured vs. true, the estimates offered as usable
  - {metric: horizontal_estimate_error_coasting_max_m, max: 0.5}   # and while the fields are gone: coasted ...
  - {metric: horizontal_estimate_error_lost_max_m, max: 0.5}       # ... and lost
  - {metric: horizontal_estimate_error_final_m, max: 0.1}
  - {metric: hold_horizontal_error_max_m, max: 0.91}      # true position: ADS-33E desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: diverged, max: 0}

# The camera freezes in hover at 20 m over the grass: from 20 s to 23 s the frame grabber hands
# over its last field again and again, its old time stamp too. Not told, the vision sensor sees
# a field no newer than the one before and will not look at it (features found again where they
# were would hold the estimate still while the helicopter moves): the estimate coasts on the
# aiding sensors, its velocity's uncertainty grows, and the controller falls back to holding
# attitude and height. Then the fields come again and the map's features re-anchor it.
seed: 1
duration_s: 45
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 23, camera_frozen: true}
criteria:
  - {metric: fault_detection_time_max_s, max: 0.1}        # the first repeated field is refused
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  # Measured vs. true: the estimates offered as usable (tracking), and apart those coasted and
  # lost: 3 s coasted at the constant velocity the seed observer had (0.14 m/s, within its noise
  # in hover) give 0.81 m, lost after the first second; its covariance says so and the
  # controller no longer holds position on it.
  - {metric: horizontal_estimate_error_max_m, max: 1.0}
  - {metric: horizontal_estimate_error_coasting_max_m, max: 1.0}
  - {metric: horizontal_estimate_error_lost_max_m, max: 1.0}
  - {metric: horizontal_estimate_error_final_m, max: 0.1}
  - {metric: hold_horizontal_error_max_m, max: 0.91}      # true position: ADS-33E desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: diverged, max: 0}

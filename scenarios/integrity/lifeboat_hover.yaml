# 60 s hover at 20 m over a lifeboat adrift on the open sea (scenes/lifeboat.yaml): features on
# the water, which moves, and on the boat, which drifts at 0.4 m/s riding SS3's waves, so the
# scene is neither still nor rigid. The integrity monitor finds it moving and the estimate stays
# unusable (vision/integrity.h); the sensors' monitors do not take the scene's motion for a
# sensor's fault. Judged against the truth: no misleading estimate, no false alarm, and not
# flown after the water.
seed: 1
duration_s: 60
scene: ../../scenes/lifeboat.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: integrity_hazardous, max: 0}             # no estimate beyond the 0.91 m alert limit offered as usable
  - {metric: integrity_misleading, max: 0}            # none beyond its protection level
  - {metric: integrity_time_to_alert_max_s, max: 0}   # unusable before the error reached the alert limit
  - {metric: hold_horizontal_error_max_m, max: 30}    # attitude hold's drift (following the water: 220 m)
  - {metric: fault_false_alarms, max: 0}              # no sensor blamed for the scene's moving
  - {metric: diverged, max: 0}

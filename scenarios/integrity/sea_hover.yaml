# 60 s hover at 20 m over the open sea (scenes/sea.yaml), calm air: every feature the tracker
# can find is on the water and moves with it (the ripples at 1.25 m/s), so the features agree
# with one another and the estimate follows the water. Only the inertial solution, which does
# not see the scene, can tell (vision/integrity.h). Judged against the truth: the estimate is
# called unusable before its error reaches the alert limit, no estimate offered as usable is
# misleading, and the helicopter is not flown after the water (attitude and height hold: the
# drift of an unaided hover, not the water's 75 m).
seed: 1
duration_s: 60
scene: ../../scenes/sea.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: integrity_hazardous, max: 0}             # no estimate beyond the 0.91 m alert limit offered as usable
  - {metric: integrity_misleading, max: 0}            # none beyond its protection level
  - {metric: integrity_time_to_alert_max_s, max: 0}   # unusable before the error reached the alert limit
  - {metric: hold_horizontal_error_max_m, max: 30}    # attitude hold's drift (following the water: 75 m)
  - {metric: fault_false_alarms, max: 0}              # no sensor blamed for the scene's moving
  - {metric: diverged, max: 0}

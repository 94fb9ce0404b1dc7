# From the skids to a 20 m hover and back, vision only: the collective is raised from flat
# pitch, the helicopter lifts off and climbs at 2 m/s, the vision estimate takes over position
# hold once its features are tracked; then it descends at 0.5 m/s onto the same spot, the
# touchdown is detected (the descent stops near the ground) and the collective lowered.
seed: 3
duration_s: 90
scene: ../scenes/grass.yaml
initial: {on_ground: true, heading_deg: 0, north_m: 0, east_m: 0}
events:
  - {at_s: 2, takeoff: true, altitude_m: 20}
  - {at_s: 40, land: true}
metrics: {settle_s: 10}
criteria:
  - {metric: landed, min: 1}
  - {metric: touchdown_speed_mps, max: 0.6}        # a gentle touchdown (the descent is 0.5 m/s)
  - {metric: touchdown_hold_error_m, max: 1.0}     # back on the spot it took off from
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  - {metric: horizontal_estimate_error_max_not_lost_m, max: 0.3}   # on the skids the camera is nearer than its lens is sharp: not looked at
  - {metric: diverged, max: 0}

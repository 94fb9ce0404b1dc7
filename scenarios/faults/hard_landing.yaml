# A hard landing: from a hover at 10 m over the grass the helicopter is landed with no slow
# final metres, commanded down at 2 m/s (the inner loop's climb-rate limit; the ground effect's
# cushion and the heave loop's lag leave 1.77 m/s at the skids, the strike at the contact's first
# step: nearly six times the normal landing's 0.31 m/s, near the edge of what skids take
# undamaged). The skids' contact and the rotor system's integrator must carry the strike
# without a solver failure; the controller finds the touchdown and lowers the collective.
seed: 1
duration_s: 30
scene: ../../scenes/grass.yaml
initial: {altitude_m: 10, heading_deg: 0, north_m: 0, east_m: 0}
control: {landing_rate_mps: 2.0, final_descent_rate_mps: 2.0}
metrics: {settle_s: 5}
events:
  - {at_s: 8, land: true}
criteria:
  - {metric: landed, min: 1}
  - {metric: touchdown_speed_mps, min: 1.5, max: 2.0}   # true sink rate at the first skid contact
  - {metric: touchdown_hold_error_m, max: 1.0}
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  # The features are followed down to the lens's near limit (the camera 0.7 m over the grass)
  # and the estimate coasts from there through the strike (0.25 m here, against 0.08 m in the
  # slow landing of takeoff_landing).
  - {metric: horizontal_estimate_error_max_not_lost_m, max: 0.5}
  - {metric: diverged, max: 0}

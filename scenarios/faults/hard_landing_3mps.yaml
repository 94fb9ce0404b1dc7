# A harder landing: from a hover at 10 m over the grass the helicopter is landed with no slow
# final metres, commanded down at 3.3 m/s (3.0 m/s at the skids, the strike at the contact's
# first step: ten times the normal landing's touchdown, beyond what real skids take undamaged,
# flown for the plant's sake). The
# skids' contact and the rotor system's integrator must carry it without a solver failure; the
# controller finds the touchdown and lowers the collective.
seed: 1
duration_s: 30
scene: ../../scenes/grass.yaml
initial: {altitude_m: 10, heading_deg: 0, north_m: 0, east_m: 0}
control: {landing_rate_mps: 3.3, final_descent_rate_mps: 3.3, inner: {max_climb_rate_mps: 3.3}}
metrics: {settle_s: 5}
events:
  - {at_s: 6, land: true}
criteria:
  - {metric: landed, min: 1}
  - {metric: touchdown_speed_mps, min: 2.6, max: 3.4}   # true sink rate at the first skid contact
  - {metric: touchdown_hold_error_m, max: 1.0}
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  # The features are followed down to the lens's near limit (the camera 0.7 m over the grass)
  # and the estimate coasts from there through the strike and its rebound (0.49 m here,
  # against 0.08 m in the slow landing of takeoff_landing).
  - {metric: horizontal_estimate_error_max_not_lost_m, max: 1.0}
  - {metric: diverged, max: 0}

# Moving-target mode, the vision sensor's half (following the car is the controller's): hovering
# at 20 m, the helicopter watches the car of scenes/moving_target.yaml drive slowly north under
# it, the black square on its roof. The square is found by ternary masks, tracked, and the
# helicopter's position relative to it estimated; judged against the true relative position.
seed: 4
duration_s: 20
scene: ../scenes/moving_target.yaml
scene_params:
  boxes:
    - name: car
      length_m: 4.3
      width_m: 1.8
      height_m: 1.45
      albedo: 0.55
      trajectory: &straight {kind: drift, centre_ne_m: [-5.0, 1.5], heading_deg: 0.0, velocity_ne_mps: [0.5, 0.0]}
  objects:
    - {name: target, length_m: 1.0, width_m: 1.0, height_m: 1.46, albedo: 0.04, trajectory: *straight}
vision:
  target: {enabled: true}
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: target_relative_error_rms_m, max: 0.1}    # helicopter relative to the square, vs. the truth
  - {metric: target_relative_error_max_m, max: 0.3}
  - {metric: target_tracked_share, min: 0.95}          # found in (nearly) every vision cycle
  - {metric: horizontal_estimate_error_rms_m, max: 0.3}  # the ground features still hold the position
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  - {metric: diverged, max: 0}

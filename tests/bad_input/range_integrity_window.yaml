# expect: vision.integrity.inertial_reference_max_s: must be in inertial_window_s..60 s
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision:
  integrity: {inertial_window_s: 2.0, inertial_reference_max_s: 1.0}

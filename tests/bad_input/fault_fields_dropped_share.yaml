# expect: faults.0.camera_fields_dropped: must be a share in (0, 1]
seed: 1
duration_s: 10
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
faults:
  - {at_s: 2, camera_fields_dropped: 1.5}

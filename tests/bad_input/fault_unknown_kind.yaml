# expect: faults.0.altimeter_drop: unknown key
seed: 1
duration_s: 10
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
faults:
  - {at_s: 5, altimeter_drop: true}

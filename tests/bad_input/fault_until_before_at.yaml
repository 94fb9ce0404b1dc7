# expect: faults.0.until_s: must be after at_s
seed: 1
duration_s: 10
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
faults:
  - {at_s: 5, until_s: 3, altimeter_dropout: true}

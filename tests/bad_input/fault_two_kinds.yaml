# expect: faults.0.(fault): must set exactly one of
seed: 1
duration_s: 10
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
faults:
  - {at_s: 2, altimeter_dropout: true, ahrs_heading_freeze: true}

# expect: events.0.at_s: must be >= 0
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
events:
  - {at_s: -1, altitude_m: 25}

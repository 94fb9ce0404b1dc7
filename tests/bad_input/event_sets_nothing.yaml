# expect: events.0.(event): must set at least one of
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
events:
  - {at_s: 0.5}

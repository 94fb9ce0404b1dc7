# expect: events.0.north_m: must be finite
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
events:
  - {at_s: 0.5, north_m: .nan}

# expect: events.0.altitude: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
events:
  - {at_s: 0.5, altitude: 25}

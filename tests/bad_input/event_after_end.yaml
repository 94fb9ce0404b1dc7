# expect: events.0.at_s: is after the run's end
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
events:
  - {at_s: 5, altitude_m: 25}

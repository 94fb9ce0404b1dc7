# expect: events.0.follow_target: needs vision.target.enabled
seed: 1
duration_s: 1
scene: ../../scenes/moving_target.yaml
initial: {altitude_m: 20}
events:
  - {at_s: 0, follow_target: true}

# expect: events.0.follow_target: the scene has no object named 'target'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision:
  target: {enabled: true}
events:
  - {at_s: 0, follow_target: true}

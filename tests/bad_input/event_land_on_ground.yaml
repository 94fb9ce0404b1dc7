# expect: events.0.land: the helicopter is already on the ground
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {on_ground: true}
events:
  - {at_s: 0.5, land: true}

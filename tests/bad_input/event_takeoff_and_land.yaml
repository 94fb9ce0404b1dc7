# expect: events.0.land: cannot be in the same event as takeoff
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {on_ground: true}
events:
  - {at_s: 0.5, takeoff: true, land: true}

# Listed in order of intent, but by time the landing comes first, on the skids.
# expect: events.1.land: the helicopter is already on the ground
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {on_ground: true}
events:
  - {at_s: 0.8, takeoff: true, altitude_m: 10}
  - {at_s: 0.4, land: true}

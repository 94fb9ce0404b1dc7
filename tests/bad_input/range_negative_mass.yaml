# expect: plant.mass.mass: must be > 0
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
plant:
  mass: {mass: -5}

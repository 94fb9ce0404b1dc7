# expect: plant.main_rotor.radus: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
plant:
  main_rotor: {radus: 5.0}

# expect: scene_params.ground.fine.tile: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
scene_params:
  ground:
    fine: {tile: 20}

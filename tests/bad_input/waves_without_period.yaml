# expect: scene_params.waves.peak_period_s: a sea given by its significant_height_m needs its peak_period_s
seed: 1
duration_s: 1
scene_params:
  ground: {style: sea}
  waves: {significant_height_m: 1.5}
initial: {altitude_m: 20}

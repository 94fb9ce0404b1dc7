# file: scenes/waves_over_grass.yaml
# expect: waves: are the sea's: the ground style must be sea (got "grass")
seed: 1
duration_s: 1
scene: scenes/waves_over_grass.yaml
initial: {altitude_m: 20}

# The scenario is good; its --set override is not.
# set: vision.tracking.min_peek=0.7
# expect: (with --set): vision.tracking.min_peek: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}

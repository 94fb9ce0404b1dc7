# expect: criteria.0.min: must not exceed max
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
criteria:
  - {metric: min_features_tracked, min: 8, max: 4}

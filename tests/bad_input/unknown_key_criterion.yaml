# expect: criteria.0.maximum: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
criteria:
  - {metric: diverged, max: 0, maximum: 0}

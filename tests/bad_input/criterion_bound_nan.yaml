# expect: criteria.0.max: must be a finite number
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
criteria:
  - {metric: diverged, max: .nan}

# expect: criteria.0.(criterion): must set max or min
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
criteria:
  - {metric: diverged}

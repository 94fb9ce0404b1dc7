# expect: 6: YAML syntax error
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0
criteria:
  - {metric: diverged, max: 0}

# expect: criteria.0.metric: unknown metric 'horizontal_eror'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
criteria:
  - {metric: horizontal_eror, max: 1}

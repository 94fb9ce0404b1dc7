# expect: rates.dynamics_hz: must divide 1000000
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
rates: {dynamics_hz: 3000}

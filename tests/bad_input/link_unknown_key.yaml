# expect: link.faults.los_percent: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
link: {faults: {los_percent: 10}}

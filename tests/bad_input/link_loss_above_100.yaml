# expect: link.faults.loss_percent: must be 0..100
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
link: {faults: {loss_percent: 150}}

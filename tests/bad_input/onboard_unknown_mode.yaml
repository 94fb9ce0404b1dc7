# expect: onboard: must be 'in_process', 'lockstep' or 'realtime'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
onboard: remote

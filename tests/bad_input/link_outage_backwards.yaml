# expect: link.faults.outages.0.to_s: must be after from_s
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
link: {faults: {outages: [{from_s: 5, to_s: 4}]}}

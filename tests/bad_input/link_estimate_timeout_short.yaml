# expect: link.estimate_timeout_ms: must be at least twice the vision period plus the latency
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
link: {estimate_timeout_ms: 50}

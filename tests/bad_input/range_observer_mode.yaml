# expect: vision.observer.mode: must be seed or extended
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision:
  observer: {mode: magic}

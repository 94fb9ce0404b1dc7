# expect: vision.integrity.integrity_risk: must be in (0, 1)
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision:
  integrity: {integrity_risk: 0}

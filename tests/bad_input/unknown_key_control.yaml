# expect: control.inner.roll.gian: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
control:
  inner:
    roll: {gian: 50}

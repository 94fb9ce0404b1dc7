# expect: control.inner.roll.gain: must be >= 0
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
control:
  inner:
    roll: {gain: -60}

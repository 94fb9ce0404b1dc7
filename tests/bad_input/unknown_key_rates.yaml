# expect: rates.camera_hz: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
rates: {camera_hz: 50}

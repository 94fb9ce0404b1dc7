# expect: faults.0.servo: must be one of collective, lon_cyclic, lat_cyclic, pedal
seed: 1
duration_s: 10
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
faults:
  - {at_s: 2, servo_stuck: true, servo: swashplate}

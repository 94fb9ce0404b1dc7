# expect: plant.environment.wind_ned: expected a list of 3 numbers
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
plant:
  environment: {wind_ned: [1.0, 2.0]}

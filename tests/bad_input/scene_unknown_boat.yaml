# file: scenes/unknown_boat.yaml
# expect: boxes.0.trajectory.boat: 'frigate' is not a boat of world/boats.yaml (lifeboat)
seed: 1
duration_s: 1
scene: scenes/unknown_boat.yaml
initial: {altitude_m: 20}

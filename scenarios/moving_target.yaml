# The paper's moving-target experiment: a car drives a 40 m circle at 15 km/h with a black
# square on its roof; the helicopter, 20 m up in a 15 kt westerly with Dryden turbulence,
# finds the square (ternary masks), then holds itself over it, the car's velocity fed forward,
# through three 1-cosine gusts that each bring the wind to 30 kt (4, 8 and 12 s long, from the
# west, south-west and north-west). It starts 6 m ahead of the car, which passes under its
# start point at t = 0 heading north.
seed: 5
duration_s: 60
scene: ../scenes/moving_target.yaml
vision:
  target: {enabled: true}
plant:
  environment:
    wind_ned: [0.0, 7.717, 0.0]   # 15 kt from the west
    turbulence: {w20_kt: 15}
    gusts:
      - {start_s: 12, duration_s: 4, amplitude_mps: 7.717, from_deg: 270}
      - {start_s: 25, duration_s: 8, amplitude_mps: 7.717, from_deg: 240}
      - {start_s: 40, duration_s: 12, amplitude_mps: 7.717, from_deg: 300}
initial: {altitude_m: 20, heading_deg: 0, north_m: 6, east_m: 0}
events:
  - {at_s: 0, follow_target: true, offset_from_target_ne_m: [0.0, 0.0]}  # straight above the square
metrics: {settle_s: 5}
criteria:
  - {metric: target_hold_error_rms_m, max: 1.0}      # true position relative to the square, after capture
  - {metric: target_hold_error_max_m, max: 0.91}     # within ADS-33E's +-3 ft of it throughout
  - {metric: target_tracked_share, min: 0.95}
  - {metric: target_relative_error_rms_m, max: 0.2}  # the estimate of it, vs. the truth
  - {metric: diverged, max: 0}

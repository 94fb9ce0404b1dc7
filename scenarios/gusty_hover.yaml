# ADS-33E hover in gusty air, vision only: 20 m above the grass in a 15 kt wind from the east
# (on the helicopter's right), Dryden turbulence for 15 kt at 20 ft, and three 1-cosine gusts
# that each bring the wind to 30 kt. MIL-F-8785C asks for discrete gusts of several lengths,
# tuned to the aircraft's frequencies: these last 4, 8 and 12 s, spanning the hold loops'
# bandwidths, from three directions. The true position must stay within the ADS-33E hover
# "desired" box: +-3 ft horizontally, +-2 ft in height and +-5 deg in heading.
seed: 7
duration_s: 60
scene: ../scenes/grass.yaml
plant:
  environment:
    wind_ned: [0.0, -7.717, 0.0]   # 15 kt from the east
    turbulence: {w20_kt: 15}
    gusts:
      - {start_s: 10, duration_s: 4, amplitude_mps: 7.717, from_deg: 90}
      - {start_s: 25, duration_s: 8, amplitude_mps: 7.717, from_deg: 45}
      - {start_s: 42, duration_s: 12, amplitude_mps: 7.717, from_deg: 135}
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: hold_horizontal_error_max_m, max: 0.91}   # ADS-33E hover, desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: hold_heading_error_max_deg, max: 5.0}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}
  - {metric: diverged, max: 0}

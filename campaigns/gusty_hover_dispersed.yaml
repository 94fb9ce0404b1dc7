# The gusty hover (ADS-33E desired box, vision only) cleared over its uncertainties: the wind's
# speed and direction, the turbulence, the first gust's size, direction and timing, the take-off
# mass, the camera's mounting, where and how high the hold starts, and the sun. Each run's seed
# is drawn too, so the sensors' own errors (IMU turn-on biases, AHRS, noise) differ run to run.
# `heli-hil campaign campaigns/gusty_hover_dispersed.yaml [--runs N] [--jobs N] [--out DIR]`
scenario: ../scenarios/gusty_hover.yaml
runs: 200
seed: 1
dispersions:
  - key: plant.environment.wind_ned              # 0-25 kt from any direction
    wind: {speed_mps: {uniform: {low: 0, high: 12.861}}, from_deg: {uniform: {low: 0, high: 360}}}
  - key: plant.environment.turbulence.w20_kt     # Dryden intensity for 0-25 kt at 20 ft
    uniform: {low: 0, high: 25}
  - key: plant.environment.gusts.0.amplitude_mps # the first 1-cosine gust: up to 15 kt more
    uniform: {low: 0, high: 7.717}
  - key: plant.environment.gusts.0.from_deg
    uniform: {low: 0, high: 360}
  - key: plant.environment.gusts.0.start_s
    uniform: {low: 8, high: 14}
  - key: plant.mass.mass                         # take-off mass [kg]: fuel and crew
    normal: {mean: 2200, sigma: 60, low: 2020, high: 2380}
  - key: camera.geometry.mount_roll_deg          # the camera's mounting, not calibrated out
    normal: {mean: 0, sigma: 0.2, low: -0.6, high: 0.6}
  - key: camera.geometry.mount_pitch_deg
    normal: {mean: 0, sigma: 0.2, low: -0.6, high: 0.6}
  - key: initial.north_m                         # where the hold starts
    uniform: {low: -3, high: 3}
  - key: initial.east_m
    uniform: {low: -3, high: 3}
  - key: initial.altitude_m
    uniform: {low: 15, high: 30}
  - key: initial.heading_deg
    uniform: {low: 0, high: 360}
  - key: scene_params.lighting.sun_elevation_deg
    uniform: {low: 30, high: 70}

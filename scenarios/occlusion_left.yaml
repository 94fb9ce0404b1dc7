# The paper's occlusion experiment: hovering at 20 m over grass, a piece of paper is slid in
# front of the lens from the left until it covers 60 % of the image, held, and taken away.
# The tracked features under it are lost; the vision sensor must find new ones in the part of
# the image still open and keep the position.
seed: 4
duration_s: 50
scene: ../scenes/grass.yaml
scene_params:
  image_occluders:
    - side: left
      start_s: 10.0          # starts to slide in
      ramp_s: 4.0            # 4 s to cover its share
      end_s: 40.0            # gone again
      fraction: 0.6          # of the image width
      edge_softness_px: 40.0 # close to the lens: far out of focus
      radiance: 0.08         # dark paper in the helicopter's shadow
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: horizontal_estimate_error_rms_m, max: 0.3}   # measured vs. true position
  - {metric: hold_horizontal_error_max_m, max: 1.0}       # true position within 1 m after 5 s
  - {metric: min_features_tracked, min: 4}                # at least 4 features at all times
  - {metric: diverged, max: 0}

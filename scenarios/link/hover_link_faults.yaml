# The hover scenario in real time over a bad link: 10 % of the messages lost each way, 50 ms of
# jitter (messages overtake each other), a 1 s outage of everything, and later one of the
# camera alone. The on-board
# computer coasts through: frames repeat their samples, late and stale data are dropped,
# and without an estimate fresh enough it holds attitude and height on the AHRS and the radio
# altimeter; the simulation runs on. The criteria are the hover's, and that the faults were
# there and seen at both ends.
seed: 1
duration_s: 40
scene: ../../scenes/grass.yaml
onboard: realtime
link:
  faults:
    loss_percent: 10
    jitter_ms: 50
    outages: [{from_s: 20, to_s: 21}, {from_s: 30, to_s: 31, fields_only: true}]
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: horizontal_estimate_error_rms_m, max: 0.3}
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  - {metric: min_features_tracked, min: 4}
  - {metric: diverged, max: 0}
  - {metric: onboard_exit_status, max: 0}
  # The faults, as each side saw them.
  - {metric: link_faults_lost, min: 1}             # the injector dropped messages ...
  - {metric: link_faults_in_outage, min: 1}        # ... and held them in the outage
  - {metric: onboard_frames_lost, min: 1}          # the on-board computer missed frames ...
  - {metric: onboard_frames_stale, min: 1}         # ... and got some after later ones (jitter)
  - {metric: link_commands_missing, min: 1}        # controller cycles never answered
  - {metric: onboard_estimate_timeouts, min: 20}   # cycles on the aiding sensors: the camera outage's
  - {metric: attitude_hold_s, min: 0.4}            # ... in attitude and height hold (0.75 s of it)

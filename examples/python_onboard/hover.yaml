# A 20 s hover at 20 m over grass flown by examples/python_onboard/onboard.py, an on-board
# computer written from docs/protocol.md alone (no vision: attitude, heading and height hold on
# the AHRS, gyros, accelerometers and radio altimeter), in lockstep over a link that loses 10 %
# of its datagrams each way (the retries mask it):
#
#   heli-hil run examples/python_onboard/hover.yaml --onboard-program examples/python_onboard/onboard.py
seed: 1
duration_s: 20
scene: ../../scenes/grass.yaml
onboard: lockstep
link:
  lockstep_timeout_ms: 20  # a lost frame or answer is sent again after 20 ms (not 200): a quick test
  lockstep_retries: 250
  faults: {loss_percent: 10}
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: diverged, max: 0}
  - {metric: hold_height_error_max_m, max: 0.3}    # the radio altimeter's height held
  - {metric: hold_heading_error_max_deg, max: 1}   # the AHRS heading held
  - {metric: hold_horizontal_error_max_m, max: 5}  # attitude hold, no position: a slow drift
  - {metric: link_rejected, max: 0}                # nothing it sent was refused ...
  - {metric: onboard_rejected, max: 0}             # ... nor anything it was sent
  - {metric: link_faults_lost, min: 1}             # the losses were there, and retried
  - {metric: onboard_exit_status, max: 0}
  - {metric: estimate_lost_share, min: 1}          # it says it has no position, and it has none

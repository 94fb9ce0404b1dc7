# The hover scenario with the on-board computer (heli-hil-onboard) behind the link in real
# time: the loop paced to the wall clock, nobody waiting for anybody. It must hold as the
# in-process run does, and keep its deadlines.
seed: 1
duration_s: 60
scene: ../../scenes/grass.yaml
onboard: realtime
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: horizontal_estimate_error_rms_m, max: 0.3}   # measured vs. true position
  - {metric: hold_horizontal_error_max_m, max: 1.0}       # true position within 1 m after 5 s
  - {metric: min_features_tracked, min: 4}
  - {metric: diverged, max: 0}
  # Real time on 2 cores beside the software renderer: ticks may start late (the loop catches
  # up), but the controller's answers come in time and none goes missing. (With the loop thread
  # in SCHED_FIFO, as root: 0.6 % of the ticks late, p99 0.13 ms; without: 6 %, 3 ms.)
  - {metric: realtime_lateness_p99_ms, max: 10}
  - {metric: realtime_deadline_miss_percent, max: 20}
  - {metric: link_commands_missing, max: 0}
  - {metric: link_latency_p95_ms, max: 20}
  - {metric: onboard_exit_status, max: 0}

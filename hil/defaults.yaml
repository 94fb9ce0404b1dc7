# Run defaults every scenario starts from (a scenario overrides any of them).
render_backend: software   # "software": Mesa's surfaceless EGL (any Linux, CI); "device": an EGL GPU
# What of each field the camera's renderer draws: windowed (the pixels the vision sensor reads:
# its search windows, the whole field only when it extracts new features; every result the same
# bits as full) or full (every field whole). --video and --onboard lockstep|realtime draw whole
# fields whatever this says. heli-hil run --render overrides.
render: windowed
# Where the on-board computer (vision sensor, controller) runs: in_process (fast, deterministic),
# or heli-hil-onboard behind the link (docs/protocol.md): lockstep (the same results as
# in_process) or realtime (paced to the wall clock; nobody waits). heli-hil run --onboard overrides.
onboard: in_process
link:
  connect_timeout_s: 20    # for heli-hil-onboard to connect and answer the hello
  lockstep_timeout_ms: 200 # lockstep: a frame unanswered this long is sent again ...
  lockstep_retries: 25     # ... this often before the link is given up (the run stops, exit 5)
  estimate_timeout_ms: 250 # on board: an estimate this old is not flown on; attitude and height hold,
  aiding_height_rate_smoothing_s: 0.3  # the height rate then the radio height's change, smoothed so
  field_wait_ms: 100       # on board, real time: a field waits this long at most for the samples of its time
  # Faults injected on the simulation's side, each direction on its own seeded stream. Lockstep
  # masks loss, duplication, corruption and delay (the retries) and leaves out the stream's
  # faults and the outages; real time has them all.
  faults:
    loss_percent: 0        # messages dropped (datagrams; and fields, vision cycles in real time)
    duplicate_percent: 0   # sent twice
    corrupt_percent: 0     # datagrams with a byte changed (the checksum catches them)
    delay_ms: 0            # added to every message
    jitter_ms: 0           # a further delay, uniform in [0, jitter]: messages overtake each other
    outages: []            # [{from_s, to_s}] of simulated time: nothing passes (real time);
                           # with fields_only: true, only the camera's fields are out
rates:
  dynamics_hz: 1000        # base tick: every other period is a whole number of ticks
  imu_hz: 200
  ahrs_hz: 50
  altimeter_hz: 25
  camera_fields_hz: 50     # interlaced PAL: 50 fields (half-images) per second
  vision_hz: 25            # the paper's 40 ms vision cycle, one field each
  control_hz: 50
  vision_latency_ms: 40    # modelled processing latency: an estimate reaches control this late
  exposure_ms: 2.0         # each field's exposure time, ending at its frame tick
metrics:
  settle_s: 5.0            # hold errors are judged from this time on
  # ADS-33E-PRF hover mission task element (3.11.1): the true position against the hold point
  # (longitudinal and lateral each, in the held heading's axes), height and heading, from
  # stabilize_s after each change of the reference; metrics ads33_hover_desired/_adequate.
  ads33_hover:
    min_hover_s: 30        # "maintain a stabilized hover for at least 30 s": a shorter one is not judged
    model_at_rest_m: 0.01  # the controller's command models this near the commanded position and height ...
    model_at_rest_deg: 0.1 # ... and heading: the manoeuvre is over, the clock runs
    desired: {position_m: 0.9144, height_m: 0.6096, heading_deg: 5, stabilize_s: 3}     # +-3 ft, +-2 ft
    adequate: {position_m: 1.8288, height_m: 1.2192, heading_deg: 10, stabilize_s: 8}   # +-6 ft, +-4 ft

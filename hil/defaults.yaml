# Run defaults every scenario starts from (a scenario overrides any of them).
render_backend: software   # "software": Mesa's surfaceless EGL (any Linux, CI); "device": an EGL GPU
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

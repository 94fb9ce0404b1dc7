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

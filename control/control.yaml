# Hover position-hold gains (control/position_hold.h, control/model_following.h). Sticks are
# normalized (-1..1). The outer loops' gains are per unit of the error named; the inner loops'
# (model following) are accelerations per unit of error: they act through the inverse of the
# plant's control response, so they mean the same on every axis.
position_model_gain: 0.8      # a new hold point is flown to by a command model: speed per metre [1/s]
position_model_time_constant_s: 0.6   # and its speed response [s]
position_gain: 0.6            # ground-speed demand per metre [1/s]
max_speed_mps: 3.0            # the model's speed limit, and the feedback correction's
velocity_gain: 1.5            # acceleration demand per m/s [1/s]
velocity_integral_gain: 0.6   # [1/s^2]
max_tilt_deg: 12.0            # attitude command about the trim attitude
max_integral_tilt_deg: 8.0    # the velocity integrals' authority, as a tilt
max_velocity_sigma_mps: 0.3   # coasting, position hold needs the estimate's velocity this good (1-sigma); else attitude hold
hold_alert_limit_m: 1.83      # position hold flies on an estimate whose HPL is within this (ADS-33E's adequate box); else attitude hold
velocity_smoothing_s: 0.5     # the estimate's velocity below 1/tau, the accelerometers' above (0: the estimate's alone)
inner:
  # Each axis: a command model x'' = (min(max rate, model_gain (x_c - x)) - x') / model_time_constant_s
  # and feedback on the model-following errors: rate_gain [1/s], gain [1/s^2], integral_gain [1/s^3].
  # Roll and pitch apart: the roll axis has four times the pitch axis's natural rate damping.
  # Chosen with heli-hil tune margins (every loop >= 6.6 dB both ways, >= 45 deg, up to 30 kt).
  roll: {model_gain: 4.0, model_time_constant_s: 0.08, rate_gain: 6.0, gain: 60.0, integral_gain: 30.0}
  pitch: {model_gain: 3.0, model_time_constant_s: 0.12, rate_gain: 5.0, gain: 20.0, integral_gain: 10.0}
  heading: {model_gain: 1.5, model_time_constant_s: 0.3, rate_gain: 4.0, gain: 10.0, integral_gain: 4.0}
  # Height: the design point's (20 m), stiffer against the gusts than the soft gains the schedule
  # flies near the ground and high up (35 kt crosswind with its Dryden turbulence at 20 m: 0.42 m
  # of height error, against 0.66 m). Stiffer still (rate 4.5, gain 8, integral 3: 0.38 m) the
  # loop hammers the collective on the estimate's height transients when the features come back
  # after a total cover (figure5's heading then leaves its 2 deg for 44 s; camera_frozen: 0.89 m).
  # Collective loop 8.6 dB / 63 deg.
  height: {model_gain: 0.6, model_time_constant_s: 0.5, rate_gain: 4.0, gain: 6.0, integral_gain: 2.0}
  max_tilt_rate_deg_s: 30.0
  max_yaw_rate_deg_s: 15.0    # the pedal turn's rate
  max_climb_rate_mps: 2.0
  integrator_limit: 0.3       # each integral's authority on its own stick [stick units]
# Gains that follow the height over the ground (the estimate's): linear between points, held
# below the first and above the last; a point names only what it changes, the rest is the
# gains above. `heli-hil tune margins --schedule` gives the margins at each point.
schedule:
  # Near the ground the height loop is soft: below ~2 m the camera loses its features and the
  # estimate's height rate, which rate_gain feeds back, turns rough (over seeds 3..10 of a
  # takeoff called off at 2 m, touchdown at 0.13..0.51 m/s with rate_gain 2.5, 0.24..0.77 with
  # 3.0); collective loop 12.9 dB / 64 deg.
  - {height_m: 3, height_rate_gain: 2.5, height_gain: 3.0, height_integral_gain: 1.0}
  - {height_m: 6}
  - {height_m: 30}
  # High up the radio height's noise (0.5 % of the range: 0.6 m at 120 m) is what a stiff loop
  # would follow: at 120 m in calm air stiff gains (rate 4.5, gain 8, integral 3) gave 2.8 m of
  # height error, the touchdown's 0.28 m, these 0.17 m, with half the collective's activity.
  - {height_m: 100, height_rate_gain: 1.5, height_gain: 1.0, height_integral_gain: 0.3}
# Takeoff and landing (events takeoff / land).
collective_rate_per_s: 0.8    # the collective's ramp from flat pitch for the pick-up, and back after touchdown
liftoff_height_m: 0.5         # airborne once this far above where it stood
landing_rate_mps: 0.5         # the descent
touchdown_height_m: 3.0       # below it the final descent, and touchdown looked for
final_descent_rate_mps: 0.25
touchdown_rate_mps: 0.1       # a descent under way that slows below this (up or down) ...
touchdown_confirm_s: 0.3      # ... for this long: on the skids, the collective lowered ...
touchdown_stand_margin_m: 0.3 # ... if it took off from the ground, only this near the height it stood at
# The servos' positions (their transducers) against a nominal servo driven by the commands sent
# (onboard/controller.h): one that falls behind is reported (servo_tracking).
servo_monitor:
  natural_frequency_rad_s: 40.0   # the nominal servo (the actuators' design data, as sim/bo105.yaml's) ...
  damping_ratio: 0.7
  rate_limit_per_s: 2.0       # ... its piston's rate limit
  residual_limit: 0.03        # 1.5 % of travel from the nominal servo's position ...
  samples: 5                  # ... 5 samples in a row (0.1 s at 50 Hz): not tracking, latched ...
  degraded_gain_share: 0.3    # ... and its loop flies 0.3 times as fast from then on (its integrator held)

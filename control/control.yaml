# Hover position-hold gains (control/position_hold.h). Controls are normalized sticks (-1..1);
# gains are per unit of the error named.
position_gain: 0.35           # ground-speed demand per metre [1/s]
max_speed_mps: 3.0
velocity_gain: 0.9            # acceleration demand per m/s [1/s]
velocity_integral_gain: 0.12  # [1/s^2]
max_tilt_deg: 12.0            # attitude demand about the trim attitude
attitude_gain: 4.0            # rate demand per rad of attitude error [1/s]
pitch_rate_gain: 0.45         # longitudinal stick per rad/s of pitch-rate error
roll_rate_gain: 0.4           # lateral stick per rad/s of roll-rate error (0.25 left the lateral loop 15 deg of phase margin)
height_gain: 0.6              # climb-rate demand per metre [1/s]
max_climb_rate_mps: 2.0
climb_rate_gain: 0.12         # collective per m/s of climb-rate error
height_integral_gain: 0.04    # collective per metre-second
heading_gain: 1.5             # yaw-rate demand per rad [1/s]
max_yaw_rate_deg_s: 15.0
yaw_rate_gain: 0.6            # pedal per rad/s of yaw-rate error
heading_integral_gain: 0.1    # pedal per rad-second
integrator_limit: 0.3         # each integrator's authority [stick units]

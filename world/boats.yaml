# Boats' seakeeping: how each rides the waves (world/boat_motion.h: each mode a linear oscillator
# driven by the sea over its waterplane). Natural periods from hydrostatics, damping ratios
# typical of such hulls; derivations beside each.
deck_limits:                    # helicopter operations on a moving deck
  source: "STANAG 4154, helicopter operation limits (RMS); as significant single amplitudes (2 x RMS): 5 deg, 3 deg, 2 m/s"  # where the limits come from
  roll_rms_deg: 2.5               # of the deck's roll
  pitch_rms_deg: 1.5              # of its pitch
  vertical_velocity_rms_mps: 1.0  # of the deck
boats:
  - name: lifeboat              # what a scene's boat names
    description: "7.5 m enclosed lifeboat (SOLAS type, ~7 t loaded with 40 persons), 2.6 m beam, 0.9 m freeboard"  # for people
    seakeeping:
      waterline_length_m: 7.0   # of 7.5 m overall
      waterline_beam_m: 2.5     # of 2.6 m overall
      heave:
        natural_period_s: 2.1   # 2 pi sqrt((m + added m) / (rho g A_wp)): m 7 t, added mass ~m, A_wp = 0.75 L B = 13 m^2
        damping_ratio: 0.25     # wave radiation of a short, beamy hull
      roll:
        natural_period_s: 3.0   # 2 pi k / sqrt(g GM): k ~0.4 B = 1.0 m with added inertia ~15 %, GM ~0.5 m (a self-righting hull)
        damping_ratio: 0.08     # lightly damped: radiation is small in roll; keel and bilge friction
      pitch:
        natural_period_s: 1.9   # 2 pi sqrt((I + added I) / (rho g I_L)): I = m (L/4)^2 doubled by added inertia, I_L = 0.7 L^3 B / 12
        damping_ratio: 0.25     # as heave's

# BO 105 plant parameters. Source: Padfield, Helicopter Flight Dynamics (2nd ed.), Helisim
# BO 105 (Appendix 4B), via ../shared/reference/bo105.md, unless a line says otherwise.
# Units in the key names or in the comment; SI otherwise.
mass:
  mass: 2200          # [kg]
  ixx: 1433           # [kg m^2]
  iyy: 4973
  izz: 4099
  ixz: 660            # product of inertia (Padfield's sign; ODE gets -ixz as the tensor element)
  # Where the CG is, from the reference point every position in this file (and the camera's)
  # is given from, the nominal CG; body axes [m], x forward. Moving it moves no part of the
  # airframe; the inertias above stay about the CG.
  cg_offset_m: [0.0, 0.0, 0.0]
main_rotor:
  radius: 4.91        # [m]
  omega: 44.4         # [rad/s] (424 rpm), nominal: the governor's reference
  blades: 4
  chord: 0.27         # [m], rectangular; solidity 0.070
  twist_rad: -0.14    # linear, tip minus root (-8 deg)
  lift_slope: 6.113   # a0 [1/rad]
  delta0: 0.0074      # profile drag delta = delta0 + delta2 C_T^2
  delta2: 38.66
  flap_inertia: 231.7     # I_beta [kg m^2]
  hub_stiffness: 113330   # K_beta [N m/rad]: flap frequency ratio 1.117
  shaft_tilt_deg: 3.0     # forward
  p_hub_in_body: [-0.08, 0.0, -1.48]  # hub from CG, body axes [m]: CG 0.08 m ahead, hub 1.48 m above
  induced_power_factor: 1.15  # kappa on induced torque (non-uniform inflow, tip loss): assumption
  ground_effect: true         # Cheeseman-Bennett: inflow times 1 - (R / 4 z)^2 / (1 + (mu / lambda)^2)
  ground_effect_min_height_ratio: 0.5  # the factor is held below hub height 0.5 R (singular at 0.25 R)
  # Induced inflow (sim/params.h): wake_skew is momentum theory's uniform part (Pitt-Peters's
  # apparent mass) with Coleman's fore-aft gradient lambda1c = tan(chi / 2) lambda0 of the skewed
  # wake, the assumption Padfield's Helisim derivatives hold: its hover cross/direct cyclic ratio
  # is S_beta = 0.390 at gamma = 5.087 exactly (no Lock-number reduction by the disc moments' inflow),
  # and its hover speed derivatives Lu, Mu, Mv need a wake-skew gradient of slope 0.5 (Coleman),
  # not 0 (uniform) or 0.74 (Pitt-Peters). pitt_peters adds the disc moments' first-harmonic
  # inflow (roll and pitch damping 25-35 % higher, docs/validation); uniform drops the gradient.
  inflow: wake_skew
  # false: the body's roll and pitch rates drive the flapping as if the shaft were upright, as in
  # Helisim (its hover L_r holds the tail rotor's share only). true adds the yaw rate's component
  # across the 3-deg tilted shaft, r sin(tilt), as a roll rate of the disc (L_r -0.6 1/s in hover).
  shaft_axis_rates: false
tail_rotor:
  radius: 0.95        # [m]
  omega: 232.5        # [rad/s] (2220 rpm)
  blades: 2
  chord: 0.18         # [m]
  lift_slope: 5.7     # [1/rad]
  delta0: 0.008
  delta2: 9.5
  # 6.08 m aft of, 1.72 m above the CG [m]: Padfield's 6.0 m is from the point below the hub
  # (0.08 m aft of the CG); Helisim's tail-rotor control derivatives fit this arm to 4 digits
  # (docs/validation/helisim_reference.md, section 1.3).
  p_hub_in_body: [-6.08, 0.0, -1.72]
fuselage:
  # Below blend_start_mps: equivalent flat-plate areas per body axis [m^2] (well defined in hover
  # and for any flow direction). x from the reference X_f at alpha = 0 (580.6 N at
  # 1/2 rho 30.48^2); y and z are assumptions (cabin and boom side and plan areas).
  drag_area_m2: [1.02, 7.0, 10.0]
  # Above blend_end_mps: bo105.md polynomials (Padfield-style, HEROES PadBo105Fus.m), body axes,
  # moments about the CG (assumption: the transcription names no other reference point), values
  # at 1/2 rho 30.48^2 scaled by the dynamic pressure; alpha = atan2(w, u), beta = asin(v / V) [rad].
  x_coefficients: [-580.6, -454.0, 6.2, 4648.9]     # X_f(alpha) [N]
  z_coefficients: [-51.1, -1202.0, 1515.7, -604.2]  # Z_f(alpha) [N]
  m_coefficients: [-1191.8, 12752.0, 8201.3, -5796.7]  # M_f(alpha) [N m]
  y_coefficients: [-6.9, -2399.0, -1.7, 12.7]       # Y_f(beta) [N]
  n_coefficients: [0.0, -10028.0, 0.0, 0.0]         # N_f(beta) [N m]
  # The moments M_f, N_f above times this. Helisim's own derivative tables imply the fuselage's
  # moment derivatives at about a quarter of these polynomials': from 40 to 120 kt its N_v is
  # matched, with the tail rotor's, fin's and main rotor's shares as modelled (its Y_v and its
  # unprimed L_v are matched to 0.1 % at 100 kt, so the side forces are the same), only with the
  # fuselage's N_beta at 0.242..0.265 of -10028; its M_w likewise needs 0.255..0.31 of the
  # fuselage's M_alpha at 60..100 kt. We hold the transcription's moment coefficients (bo105.md,
  # HEROES PadBo105Fus.m) too large by that factor, not Helisim's fuselage different: with 1.0
  # the phugoid turns into two real divergences above 100 kt and the Dutch roll is 30 % slow.
  moment_factor: 0.26
  reference_speed_mps: 30.48
  reference_density: 1.225
  # Smoothstep from flat plate to polynomials over 10..30 kt of airspeed: below it alpha is
  # ill-defined and the rotor wash (on the flat plate) dominates the fuselage flow. Assumption.
  blend_start_mps: 5.0
  blend_end_mps: 15.0
  # The polynomials hold for abs(alpha), abs(beta) < 20 deg: evaluated at the clamped angle and
  # faded to the flat plate over the next 10 deg (assumption).
  max_angle_deg: 20.0
  angle_fade_deg: 10.0
  # Where the flat plate's force acts and the polynomials' moments are taken about (assumption:
  # the CG, as the transcription names no other point).
  p_reference_in_body: [0.0, 0.0, 0.0]
  # Main-rotor wash (rotor_wake below). The flat plate's immersed part of the plan area sees the
  # air moving down the shaft at wash_factor v_i; in hover that is the download
  # immersed fraction x 1/2 rho (wash_factor v_i)^2 A_z. The polynomials keep the free stream
  # (the body's own airspeed and flow angles, no wash): they are the isolated fuselage's
  # wind-tunnel loads in a uniform stream, and between 10 and 30 kt, where they take over, the
  # wash would give the immersed cabin alpha -20..-30 deg (the polynomials' limit) while the
  # skewed wake already leaves its front; a uniform wash-induced incidence over the whole body
  # gave a spurious Mw (+0.08 1/(m s) at 40 kt against +0.02 without wash). Assumption: the
  # wash's effect on the fuselage fades with the flat plate, 10..30 kt.
  # wash_factor 1.2: the axial velocity of a uniformly loaded actuator disc's wake (vortex
  # cylinder) is v_i (1 + d / sqrt(d^2 + R^2)) at depth d below the disc, 1.12..1.29 from the
  # cabin roof (d ~ 0.6 m) to the CG's depth (1.48 m); assumption.
  wash_factor: 1.2
  # The plan area's stations (assumption: BO 105-like, a 4.2 m cabin 1.5 m wide with its nose
  # tapered, ~5.6 m^2, and a 4.3 m tail boom 0.5 m wide, ~2.2 m^2), each at CG height,
  # sampling the wake at its centre; the immersed fraction is their area fractions times their
  # immersion. In hover the boom's rear station (4.7 m aft of the hub axis) sits in the wake's
  # edge: 0.98 immersed, a download of about 1060 N, 4.9 % of the 2200 kg weight, inside the
  # 3..5 % of thrust usually quoted for conventional single-rotor helicopters (e.g. Leishman,
  # Principles of Helicopter Aerodynamics; Prouty): a literature range, not a BO 105
  # measurement. Geometrically the skewed wake leaves the cabin's front first (~30 kt) and the
  # boom's rear last (~60 kt) (it matters in sideways and rearward flight and in wind; forward,
  # the blend to the polynomials retires the wash first). The download acts at the CG (the
  # flat plate has no moment).
  wash_stations:
    - {p_in_body: [1.6, 0.0, 0.0], area_fraction: 0.36}    # cabin, front half
    - {p_in_body: [-0.6, 0.0, 0.0], area_fraction: 0.36}   # cabin, rear half and engine deck
    - {p_in_body: [-2.7, 0.0, 0.0], area_fraction: 0.14}   # tail boom, front half
    - {p_in_body: [-4.8, 0.0, 0.0], area_fraction: 0.14}   # tail boom, rear half
empennage:
  # Padfield (bo105.md; HEROES HTPBo105Padf.m, vfBo105Padf.m). Angles are the local flow angle
  # plus incidence. Past stall (the tailplane's C_L reaches its cap of 2 at 35 deg) the force
  # turns into a flat plate's normal force over 45..70 deg, C_N = 1.2 sin(angle) (Hoerner: plates
  # of aspect ratio 2..5 across the flow): assumption. It matters in the rotor wash, where the
  # flow comes from above: a lift-only surface would turn the download into a forward force.
  horizontal:
    area_m2: 0.803
    # 4.64 m aft of the CG (Padfield's 4.56 m from the point below the hub, as the tail rotor's);
    # height not in bo105.md: at CG level (assumption)
    p_in_body: [-4.64, 0.0, 0.0]
    incidence_deg: 4.0             # lift up at positive incidence
    lift_slope: 3.262              # [1/rad]
    max_lift_coefficient: 2.0
    post_stall_start_deg: 45.0
    post_stall_end_deg: 70.0
    normal_force_coefficient: 1.2
  vertical:
    area_m2: 0.805
    p_in_body: [-5.496, 0.0, -0.86]  # 5.496 m aft of (Padfield's 5.416 from below the hub), 0.86 m above the CG
    incidence_deg: 4.65              # sign: side force toward +y (with the tail rotor's) in forward flight
    lift_slope: 2.704
    max_lift_coefficient: 2.0
    post_stall_start_deg: 45.0
    post_stall_end_deg: 70.0
    normal_force_coefficient: 1.2
  # The tailplane's local flow adds the wash, this factor times v_i where its aerodynamic centre
  # is in the wake. 1.5 (assumption): 1.33 in hover at its depth (1.71 m below the hub along the
  # shaft, vortex cylinder as for the fuselage), more at low forward speed, where the rear of the
  # skewed wake carries the most (Coleman/Drees: inflow lambda0 (1 + tan(chi / 2)) at the
  # disc's rear edge, 1.5..1.7 lambda0 for chi 45..70 deg). The tailplane sits 4.40 m aft of the
  # hub axis in shaft axes (4.48 m with the tail arms from the CG), inside R = 4.91 m: in the wake
  # from hover until the wash fades (rotor_wake below, 42..55 kt). The fin (above the boom, 5.4 m aft) is taken as out of
  # the wake: no wash on it.
  tailplane_wash_factor: 1.5
rotor_wake:
  # The main rotor's wake as the fuselage and tailplane see it: a straight cylinder of radius R
  # (no contraction, no swirl, no tip vortices), uniform velocity v_i = lambda0 Omega R along the
  # shaft times each surface's factor, its axis leaving the hub skewed downstream by
  # chi = atan(mu / (lambda0 - mu_z)) (shaft axes). A point at depth d below the disc is in the
  # wake when its in-plane distance from the displaced axis (d tan chi downstream) is below R;
  # nothing above the disc; no wake when the air goes up through the disc (lambda0 - mu_z <= 0).
  enabled: true             # false: no wash on any surface
  edge_width_ratio: 0.2     # the edge (shear layer) blends wash to free air over R +- 0.1 R, C1 (assumption)
  # The wash fades out from mu 0.10 to 0.13 (42..55 kt; the fuselage's has faded by 30 kt): the
  # speeds at which the skewed wake's front edge passes the tailplane (55 kt). A straight
  # cylinder stands for the wake while it is a tube, but its sharp edge, with tan(chi) ~ 4,
  # moves 0.6 m per m/s of w: the wash switching across the tailplane there gave M_w
  # -0.46 1/(m s) at 55 kt (Helisim +0.016 at 60 kt); the fade spreads that passage over 13 kt
  # of airspeed instead. Past mu ~0.27, with the disc tilted 8 deg nose down, the edge would
  # sweep back over the tailplane (M_w -0.34 at 124 kt, Helisim +0.04): there the wake is a
  # sheet rolling up into tip vortices, which no cylinder stands for. An earlier fade (from mu
  # 0.05 or 0.08) draws M_u down at 40 kt (0.014 against Helisim's 0.038) and turns the 40 kt
  # spiral divergent (+0.02 against -0.001).
  fade_start_advance_ratio: 0.10
  fade_end_advance_ratio: 0.13
mixing:
  # Normalized controls (-1..1) to blade pitch; ranges after the FlightGear BO 105 (indicative).
  # theta_0 -0.2..18.2 deg; +1 = full up. FlightGear's top, 15.8 deg, is below what level flight
  # at 140 kt needs (16.5 deg in this model; the flight test already needs 14.5 deg at 100 kt),
  # and the BO 105 flies to 145 kt: the top here is an assumption.
  collective_centre_deg: 9.0
  collective_half_range_deg: 9.2
  lon_centre_deg: 2.9              # forward disc tilt -4.7..10.5 deg (theta_1s = -tilt); +1 = stick forward
  lon_half_range_deg: 7.6
  lat_centre_deg: 0.71             # right disc tilt -4.23..5.65 deg (theta_1c = -tilt); +1 = stick right
  lat_half_range_deg: 4.94
  pedal_centre_deg: 8.0            # tail-rotor collective -4..20 deg; +1 = right pedal (nose right) lowers it
  pedal_half_range_deg: 12.0
actuators:
  # Assumption (no public BO 105 servo data): second-order hydraulic boosters, one per channel,
  # ~35 ms equivalent delay, full travel (-1..1) in 1 s at the rate limit; position limits at +-1.
  natural_frequency_rad_s: 40.0
  damping_ratio: 0.7
  rate_limit_per_s: 2.0
  position_noise: 0.002       # each piston's position transducer (LVDT), 1-sigma (0.1 % of travel)
engine:
  # Two turboshafts (Allison 250-C20B, 2 x 313 kW take-off rating) through the main gearbox,
  # governed to the nominal rotor speed. No public governor data: assumptions.
  hold_rotor_speed: false          # true: Omega stays nominal (no rotor-speed degree of freedom)
  # 4 blades x I_beta 231.7 kg m^2 (a rigid blade's polar moment about the shaft equals its flap
  # inertia about the hub) plus ~10 % for the hub and the drivetrain referred to the rotor.
  rotor_polar_inertia_kg_m2: 1020
  engine_time_constant_s: 0.3      # gas-generator spool-up lag, typical of turboshafts (0.2..0.5 s)
  # Isochronous PI governor: ~2 rad/s crossover with ~50 deg phase margin against the rotor's
  # inertia, its torque-speed damping (~2 Q / Omega) and the engine lag.
  governor_gain: 2400              # [N m per rad/s]
  governor_integral_gain: 1600     # [N m per rad]
  max_power_kw: 626                # both engines' take-off rating, at the main-rotor shaft
environment:
  gravity: 9.80665            # [m/s^2]
  ground_elevation_m: 0.0     # ISA density from the ground elevation plus height
  wind_ned: [0.0, 0.0, 0.0]   # steady wind, the air's velocity [m/s]
  turbulence:                 # Dryden, MIL-F-8785C low-altitude form
    w20_kt: 0.0               # wind speed at 20 ft setting the intensity (sigma_w = 0.1 W20); 0: off
    min_advection_mps: 2.0    # frozen turbulence passes the body at least this fast (hover in calm air)
    min_height_m: 3.0         # scale lengths are evaluated no lower than this
  gusts: []                   # 1-cosine gusts: {start_s, duration_s, amplitude_mps, from_deg, vertical_mps}
imu:
  # A tactical-grade MEMS IMU.
  gyro_noise_density: 4.4e-5     # [rad/s/sqrt(Hz)]: angle random walk 0.15 deg/sqrt(h)
  gyro_turn_on_bias: 1.5e-4      # 1-sigma [rad/s]: 30 deg/h
  gyro_bias_random_walk: 2.0e-6  # [rad/s^2/sqrt(Hz)]
  accel_noise_density: 8.3e-4    # [m/s^2/sqrt(Hz)]: velocity random walk 0.05 m/s/sqrt(h)
  accel_turn_on_bias: 0.01       # 1-sigma [m/s^2]: 1 mg
  accel_bias_random_walk: 1.0e-4 # [m/s^3/sqrt(Hz)]
  gyro_scale_factor_ppm: 300     # 1-sigma turn-on scale-factor error per axis
  accel_scale_factor_ppm: 300
  gyro_quantization: 1.0e-5      # output resolution [rad/s]
  accel_quantization: 1.0e-3     # [m/s^2]
  p_imu_in_body: [0.0, 0.0, 0.0] # lever arm from the CG [m]
  gyro_bias_rad_s: [0.0, 0.0, 0.0]  # known turn-on biases, added to the drawn ones
  accel_bias_mps2: [0.0, 0.0, 0.0]
ahrs:
  roll_pitch_noise_deg: 0.05  # 1-sigma per sample
  heading_noise_deg: 0.2
  roll_pitch_bias_deg: 0.1    # 1-sigma turn-on offset, constant over a run
  heading_bias_deg: 0.3
  lag_s: 0.0                  # output filter time constant [s] (0: none; a slaved AHRS lags some ms)
  bias_deg: [0.0, 0.0, 0.0]   # known roll, pitch, heading offsets, added to the drawn ones
altimeter:
  noise_floor_m: 0.03         # 1-sigma
  noise_fraction: 0.005       # 1-sigma per metre of range (0.5 %)
  max_range_m: 750            # beyond: invalid (a scenario hovering higher is refused)
  dropout_probability: 0.0    # chance per sample of a lost return (invalid sample)
  bias_m: 0.0                 # constant range offset (a zero not calibrated out)
skids:
  # Skid gear as ODE collision geometry. BO 105-like dimensions (assumption: no public data here).
  track_m: 2.4                # lateral distance between the skid tubes
  length_m: 2.6               # tube length on the ground
  x_offset_m: 0.0             # skid centre ahead of the CG
  y_offset_m: 0.0             # centre between the tubes right of the CG
  height_below_cg_m: 1.45     # tube axis below the CG
  tube_radius_m: 0.04
  friction: 0.8               # Coulomb coefficient, skids on grass
  stiffness_n_per_m: 1.0e6    # ground + gear stiffness per contact point: ~5 mm static deflection
  damping_ratio: 1.0          # of one contact carrying a quarter of the mass: no bounce
max_speed_mps: 80             # flight envelope: the run stops beyond it
max_angle_deg: 60             # roll or pitch beyond it stops the run

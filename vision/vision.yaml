# Vision sensor parameters: the paper's values where it gives them.
ncc:
  template_width_px: 30      # the paper's 30 x 28 templates
  template_height_px: 28
  window_width_px: 80        # over 80 x 52 search windows at the predicted position
  window_height_px: 52
  standardization: euclidean # Pearson correlation; "linear" divides by the gray range instead
  peak_exclusion_px: 3       # second peak: the best other local maximum farther than this from the best
extraction:
  median_ksize: 3            # median filter before Sobel
  edge_threshold: 100        # initial threshold on the 3x3 Sobel magnitude (a d-gray step gives 4 d)
  edge_threshold_min: 40     # the threshold adapts within these bounds ...
  edge_threshold_max: 400
  edge_threshold_step: 1.25  # ... by this factor per cycle
  features_few: 8            # lowered while fewer features are tracked
  features_many: 16          # raised while more are
  meet_sigma_px: 2.5         # scale at which edge orientations are compared
  min_score: 0.05            # weakest meeting of orientations accepted (0..0.5; a clean right angle ~0.12)
  windows_across: 8          # the paper's 24 overlapping extraction windows of 90 x 75
  windows_down: 3
  window_width_px: 90
  window_height_px: 75
  candidate_width_px: 30
  candidate_height_px: 28
  patch_size_px: 48          # the stored patch must fit around a candidate ...
  search_width_px: 80        # ... and so must the search window
  search_height_px: 52
  min_separation_px: 20
  max_clipped_share: 0.2     # candidates with more clipped pixels (0 or 255: glints, saturation) are passed over
observer:
  horizontal_accel_noise: 0.6   # white-acceleration process noise [m/s^2/sqrt(Hz)]: hover manoeuvring
  vertical_accel_noise: 0.4
  yaw_accel_noise: 0.2          # [rad/s^2/sqrt(Hz)]
  pixel_noise_px: 0.35          # 1-sigma of a matched feature position (sub-pixel NCC, 45 gray levels)
  height_noise_m: 0.15          # 1-sigma of the attitude-corrected radio height
  heading_noise_deg: 0.3        # 1-sigma of the AHRS heading as a measurement
  gate_chi2: 13.8               # per-feature innovation gate, chi-square 2 dof at 99.9 %
  initial_position_sigma_m: 0.05
  initial_velocity_sigma_mps: 0.3
  mode: seed                    # seed: the paper's constant-velocity prediction; extended: the IMU drives it, its bias estimated
  imu_accel_noise: 0.05         # extended: accelerometer white noise [m/s^2/sqrt(Hz)], the AHRS tilt error's share included
  imu_bias_walk: 0.002          # extended: accelerometer bias random walk [m/s^2/sqrt(s)]
  initial_bias_sigma: 0.1       # extended: 1-sigma of each bias component at the start [m/s^2]
  imu_yaw_rate_noise_dps: 0.2   # extended: 1-sigma of the gyros' heading rate averaged over a cycle [deg/s]
  sea_elevation_sigma_m: 0.0    # the sea under the radar altimeter as the crew reports it, Hs / 4 [m] (0: over land); the water's elevation under the beam becomes two states, the height is above the mean surface
  sea_peak_period_s: 7.5        # ... its spectrum's peak period Tp [s]: the resonator's natural period
  sea_damping: 0.25             # ... the resonator's damping ratio (JONSWAP's peak ~0.5 wp wide at half power)
tracking:
  target_features: 8         # features placed while fewer are tracked
  min_peak: 0.8              # a match below this correlation is a miss
  max_second_peak_ratio: 0.95  # ... and so is one whose second peak (beyond ncc.peak_exclusion_px) reaches this share of it: ambiguous
  max_misses: 2              # consecutive misses before a feature is dropped
  new_feature_spacing_px: 60 # new features keep this far from tracked ones
  lost_after_s: 1.0          # status "lost" after this long without a used feature
  placement_height_sigma_m: 0.08  # features are placed only while the height is known this well (1-sigma)
  patch_refresh_rotation_deg: 15.0  # a feature's 48x48 patch is captured anew once the view turned this much ...
  patch_refresh_scale: 0.1          # ... or its scale changed this share (templates are warped from the patch in between)
  patch_refresh_min_peak: 0.9       # ... on a match at least this good, centred where its first patch is found (drift-corrected)
  reference_check_s: 1.0            # a used feature's first patch is sought this often (and at each refresh): not found where predicted, its matches are suspect
  reference_max_magnification: 2.0  # ... until the view magnifies it more than this: then the patch in use takes its place
  quality_memory_cycles: 10  # a feature's quality: mean NIS of its used matches, exponential over about this many cycles
  quality_max_mean_nis: 6.0  # dropped above this (2 dof: 2 when consistent): it moves, or was placed wrong (on a raised object)
  quality_min_matches: 5     # ... once it has been matched this often
  recall_s: 10.0             # a feature lost to misses stays in the map this long, sought again where predicted in view ...
  recall_max_search_px: 60   # ... over its prediction's 3-sigma ellipse (at least the paper's window), at most this far each way
  placement_position_sigma_m: 0.1  # while coasting worse than this (1-sigma) with lost features in the map, no new ones are placed ...
  recall_wait_s: 0.5               # ... for up to this long once the image offers candidates again (they would inherit the coasted error)
photometric:                 # each match's correlation against its feature's own history (vision/photometric.h): unlike it, unstable (used, bounded as likelier wrong)
  memory_cycles: 20          # the history's memory (exponentially weighted) [matches] ...
  min_matches: 5             # ... judged once it holds this many
  peak_drop_sigmas: 5.0      # a peak below the history's mean by this many of its standard deviations ...
  peak_drop_min: 0.04        # ... and by at least this much (partly covered, a shadow, a glint)
  margin_drop_sigmas: 8.0    # the margin over the second peak below its mean by this many ...
  margin_drop_min: 0.08      # ... and this much (a repeated texture coming into the window)
target:                      # moving-target mode (the paper's feasibility study): a dark square found by ternary masks
  enabled: false             # on: every field is searched for it, the helicopter's position relative to it estimated
  side_m: 1.0                # the square's side, known a priori
  height_m: 1.46             # its plane above the ground (on a car's roof)
  guard_m: 0.06              # half-width of the masks' zero band along its edges (blur, perspective)
  surround_m: 0.25           # width of the +1 ring outside it (stays on the roof)
  orientations: 12           # mask orientations over 90 deg when acquiring (7.5 deg apart; refined between)
  candidates: 4              # best spots examined when acquiring (the masks' response on a grid over the field)
  min_score: 4.0             # accepted at (mean ring - mean square) / pooled std-dev at least this ...
  min_contrast_dn: 20.0      # ... and a gray-value difference at least this
  track_search_m: 0.4        # tracking: sought this far around its prediction (on its plane)
  lost_after_s: 1.0          # not found this long: acquired afresh over the whole field
  measurement_sigma_m: 0.04  # 1-sigma of one relative-position fix
  accel_noise: 1.5           # relative white-acceleration noise of the filter [m/s^2/sqrt(Hz)]
  fault_probability: 1.0e-4  # the fix's integrity: prior per fix of a wrong detection (another dark spot in the search window)
  tilt_bias_sigma_deg: 0.1   # ... errors common to every fix, not averaged down: the AHRS's roll and pitch offset (1-sigma) ...
  height_sigma_m: 0.05       # ... and the square's height above the ground, as known a priori
monitor:                     # the aiding sensors' plausibility: never told of a fault, the sensor finds it
  altimeter_timeout_s: 0.5   # no valid radio height this long: silent (the height coasts on the features)
  stuck_samples: 8           # this many samples equal to the bit in a row: stuck (a live sensor's noise never repeats)
  gate_chi2: 10.83           # an AHRS heading outside its innovation gate (1 dof, 99.9 %) is left out ...
  inconsistent_samples: 5    # ... and this many in a row make the sensor inconsistent ...
  consistent_samples: 25     # ... until this many in a row are inside again
  gyro_window_s: 2.0         # the gyros' mean rates against the attitude's and the estimate's heading's change
  gyro_bias_limit_dps: 1.0   # a difference beyond this on any axis: the gyros are biased (judged while the
                             # estimate's heading turns at one rate through the window: its two halves within this)
  accel_window_s: 5.0        # the accelerometers (turned to NED, integrated) against the estimate's velocity while it
  accel_bias_limit_mps2: 0.15  # tracks, over 5 s: their difference's slope beyond this on any axis: biased
  imu_gap_ms: 20.0           # IMU samples further apart (lost on the link): that window of the gyros or accelerometers not judged
  camera_window_cycles: 25   # over the last 25 vision cycles (1 s): ...
  camera_missing_cycles: 5   # ... this many without a field: the camera is silent (until none is); one no newer than the last: frozen
  brightness_ratio_limit: 1.3  # the features' mean brightness against their templates' beyond x1.3 either way ...
  brightness_cycles: 2       # ... this many cycles in a row: a brightness step (templates captured anew)
  brightness_min_matches: 3  # a cycle with fewer matches gives no ratio
  brightness_darkest_template_dn: 10  # a darker template's ratio is not counted
integrity:                   # the estimate's horizontal protection level and status (vision/integrity.h: solution separation)
  alert_limit_m: 0.91        # horizontal alert limit: ADS-33E's desired hover box; an HPL beyond it makes the estimate unusable
  integrity_risk: 1.0e-7     # per estimate: the error beyond the HPL, undetected; shared by the fault-free case and 3 kinds of fault
  false_alarm_probability: 1.0e-5  # of each separation test per estimate
  feature_fault_probability: 1.0e-4  # prior per estimate: one feature wrongly matched, past the gate and the correlation tests
  region_fault_probability: 1.0e-4   # ... an image half's features moving together (a vehicle, a shadow)
  unstable_feature_fault_probability: 1.0e-2  # ... one wrongly matched whose match the photometric monitor found unstable (used, bounded as likelier)
  scene_fault_probability: 1.0e-3    # ... the whole scene moving (water)
  region_min_features: 2     # an image half with fewer features is left to the single-feature tests
  inertial_window_s: 1.0     # the accelerometers' solution starts from the newest tracked estimate this old ...
  inertial_reference_max_s: 3.0  # ... and none older (after a long outage the check starts again)
  rigid_window_s: 3.0        # no feature or image half excluded for this long: the scene is rigid (a lasting disagreement with the accelerometers is theirs)
  engage_velocity_sigma_mps: 0.05  # the hover the hold is engaged in (a scenario's trimmed hover, at rest): its velocity known this well
  accel_bias_sigma_mps2: 0.03     # the accelerometers' horizontal error, constant over a window: bias and AHRS tilt bias x g (1-sigma)
  accel_noise: 0.01          # ... and white [m/s^2/sqrt(Hz)]

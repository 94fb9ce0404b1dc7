# The downward camera (the paper's): lens, CCD, mounting and sensor effects.
# Every value here is the code's default (core/camera_model.h, scenes/camera_sensor.h);
# tests/scenes/scene_files_test.cpp keeps the two in step.
geometry:
  focal_length_mm: 8.0        # the paper's 8 mm wide-angle lens
  sensor_width_mm: 8.8        # 2/3-inch CCD active area
  sensor_height_mm: 6.6
  frame_width_px: 756         # PAL CCD frame; each interlaced field has 288 of the 576 lines
  frame_height_px: 576
  principal_offset_x_px: 0.0  # principal point from the frame centre [frame px]
  principal_offset_y_px: 0.0
  # Brown-Conrady distortion (OpenCV's convention, normalized coordinates; the same for both
  # fields). Assumption: a 1990s 8 mm C-mount lens on a 2/3-inch CCD has mild barrel distortion,
  # ~1.6 % of the radius at the corners (~10 px); no public data for the paper's lens. The
  # vision sensor knows these values (a calibrated camera).
  distortion_k1: -0.05
  distortion_k2: 0.0
  distortion_k3: 0.0
  distortion_p1: 0.0
  distortion_p2: 0.0
  p_cam_in_body: [0.0, 0.0, 1.0]  # camera 1 m below the CG (under the fuselage) [m]
  mount_roll_deg: 0.0         # mount angles from straight down, image top to the nose
  mount_pitch_deg: 0.0
  mount_yaw_deg: 0.0
  # Depth of field: a fixed-focus lens set at its hyperfocal distance H = f^2 / (N c) + f is
  # sharp from H / 2 to infinity. Assumption (no public data for the paper's lens): f/4 and a
  # circle of confusion of one pixel (8.8 mm / 756 = 11.6 um) give H = 1.38 m, sharp from 0.7 m.
  # The renderer does not blur; the vision sensor does not look at fields taken nearer than this
  # (on the skids the camera is 0.49 m over the ground: it looks once the skids are 0.2 m up).
  near_limit_m: 0.7
  # The highest the camera may hover for the vision-aided hold; a scenario asking for more is
  # refused before it runs. A pixel's footprint grows with the height (at 120 m a field pixel
  # covers 0.17 x 0.34 m), and with it every error the estimate's protection level (HPL) bounds:
  # the AHRS's tilt noise on the map, the features' pixel noise, the velocity the inertial check
  # starts from. Calm over grass the HPL is 0.55 m at 20 m, 1.68 m at 120 m (at most 1.72 m),
  # 1.74 m at 130 m (at most 1.82 m) and 1.91 m at 150 m: past the hold's 1.83 m alert limit
  # (control/control.yaml hold_alert_limit_m), where the hold would give up to attitude hold.
  far_limit_m: 120.0
# What the CCD and frame grabber do to the rendered radiance, in this order: vignetting,
# gain, shot + read noise, rounding to 8 bits, the gray-level lookup table.
effects:
  gain: 1.0                   # video amplifier gain [-]; 1 maps radiance 1 to 255 DN
  full_well_electrons: 20000  # electrons at 255 DN, unit gain: a 1990s interline CCD; shot noise ~1.3 DN rms at mid-gray
  read_noise_dn: 0.8          # readout and amplifier noise [DN rms]: ~50 dB SNR of analogue PAL video
  vignetting: 0.3             # share of the lens' natural cos^4 falloff left after the lens design (0 none, 1 all): corners ~15 % darker
  gray_levels: 45             # outputs of the frame grabber's lookup table, spread over 0..255 (the paper's 45 gray levels)

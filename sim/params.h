#pragma once
// Parameters of the BO 105 plant (sim/bo105.yaml). Defaults are Padfield's Helisim BO 105
// (../shared/reference/bo105.md); assumptions that have no public source say so.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/servo_model.h"
#include "sim/skids.h"
#include "sim/wind.h"

namespace heli::sim {

/// Rigid-body mass properties about the CG, body axes.
struct MassParams {
  double mass{2200};  ///< [kg]
  double ixx{1433};   ///< [kg m^2]
  double iyy{4973};
  double izz{4099};
  double ixz{660};    ///< product of inertia, Padfield's sign (tensor element is -ixz)
  /// The CG's position from the reference point that every position in the plant's file (and
  /// the camera's) is given from, the nominal CG; body axes [m] (x forward). Loading moves the
  /// CG, not the airframe: ReferredToCg turns the positions into the dynamics' "from the CG".
  Eigen::Vector3d cg_offset_m{0, 0, 0};

  template <class V>
  void Visit(V& v) {
    v("mass", mass); v("ixx", ixx); v("iyy", iyy); v("izz", izz); v("ixz", ixz);
    v("cg_offset_m", cg_offset_m);
  }
  std::vector<std::string> Validate() const;
  Eigen::Matrix3d InertiaTensor() const;  ///< about the CG, body axes (xz element -ixz)
};

/// Hingeless main rotor: centre-spring equivalent, blade element, Pitt-Peters inflow.
struct MainRotorParams {
  double radius{4.91};             ///< [m]
  double omega{44.4};              ///< nominal rotor speed, the governor's reference [rad/s]
  int blades{4};
  double chord{0.27};              ///< [m]
  double twist_rad{-0.14};         ///< linear, tip minus root
  double lift_slope{6.113};        ///< a0 [1/rad]
  double delta0{0.0074};           ///< profile drag delta = delta0 + delta2 C_T^2
  double delta2{38.66};
  double flap_inertia{231.7};      ///< I_beta [kg m^2]
  double hub_stiffness{113330};    ///< K_beta [N m/rad]
  double shaft_tilt_deg{3.0};      ///< forward
  Eigen::Vector3d p_hub_in_body{-0.08, 0.0, -1.48};  ///< from CG, body axes [m]
  double induced_power_factor{1.15};  ///< kappa on induced torque (non-uniform inflow, tip loss)
  bool ground_effect{true};           ///< Cheeseman-Bennett reduction of the inflow near the ground
  double ground_effect_min_height_ratio{0.5};  ///< hub height / R below which the effect stops growing
  /// The induced inflow's model: "pitt_peters" (uniform and first harmonic, each driven by the
  /// thrust and the disc's moments, with the skewed wake's coupling), "wake_skew" (the first
  /// harmonic only as the skewed wake's fore-aft gradient of the uniform part, Pitt-Peters's
  /// quasi-steady value without the moments' share: the Helisim derivatives' assumption) or
  /// "uniform" (momentum theory only).
  std::string inflow{"wake_skew"};
  /// The flapping feels the hub's angular velocity in shaft axes (true: a yaw rate r reaches the
  /// disc as a roll rate r sin(shaft tilt)) or the body's roll and pitch rates as they are
  /// (false: the shaft taken as upright for the rates, the Helisim derivatives' assumption).
  bool shaft_axis_rates{false};
  bool PittPeters() const { return inflow == "pitt_peters"; }
  bool WakeSkew() const { return inflow == "wake_skew"; }

  template <class V>
  void Visit(V& v) {
    v("radius", radius); v("omega", omega); v("blades", blades); v("chord", chord);
    v("twist_rad", twist_rad); v("lift_slope", lift_slope); v("delta0", delta0);
    v("delta2", delta2); v("flap_inertia", flap_inertia); v("hub_stiffness", hub_stiffness);
    v("shaft_tilt_deg", shaft_tilt_deg); v("p_hub_in_body", p_hub_in_body);
    v("induced_power_factor", induced_power_factor); v("ground_effect", ground_effect);
    v("ground_effect_min_height_ratio", ground_effect_min_height_ratio);
    v("inflow", inflow); v("shaft_axis_rates", shaft_axis_rates);
  }
  std::vector<std::string> Validate() const;
  double Solidity() const;     ///< N c / (pi R)
  double LockNumber(double air_density) const;  ///< rho a0 c R^4 / I_beta
  double FlapFrequencyRatioSquared() const;     ///< lambda_beta^2 = 1 + K_beta / (I_beta Omega^2)
};

/// Tail rotor: thrust along body +y (pushing the tail right) at its position.
struct TailRotorParams {
  double radius{0.95};
  double omega{232.5};
  int blades{2};
  double chord{0.18};
  double lift_slope{5.7};
  double delta0{0.008};
  double delta2{9.5};
  Eigen::Vector3d p_hub_in_body{-6.08, 0.0, -1.72};

  template <class V>
  void Visit(V& v) {
    v("radius", radius); v("omega", omega); v("blades", blades); v("chord", chord);
    v("lift_slope", lift_slope); v("delta0", delta0); v("delta2", delta2);
    v("p_hub_in_body", p_hub_in_body);
  }
  std::vector<std::string> Validate() const;
  double Solidity() const;
};

/// A part of the fuselage's plan area that samples the main-rotor wake at one point.
struct WashStation {
  Eigen::Vector3d p_in_body{0.0, 0.0, 0.0};  ///< from the CG, body axes [m]
  double area_fraction{0.0};                 ///< its share of the plan area, 0..1

  template <class V>
  void Visit(V& v) { v("p_in_body", p_in_body); v("area_fraction", area_fraction); }
  std::vector<std::string> Validate() const;
};

/// Fuselage aerodynamics. Above blend_end_mps: the reference polynomials in alpha, beta
/// (bo105.md, Padfield-style, body axes, moments about the CG, at 1/2 rho 30.48^2) scaled by the
/// dynamic pressure. Below blend_start_mps: equivalent flat-plate drag per body axis, defined in
/// hover and for any flow direction. In between a smoothstep in airspeed; the polynomials also
/// fade to the flat plate between max_angle_deg and max_angle_deg + angle_fade_deg of alpha or
/// beta (they are valid for abs < 20 deg) and are evaluated at the clamped angle.
struct FuselageParams {
  /// x from the reference X_f at alpha = 0 (580.6 N at 1/2 rho 30.48^2); y and z are
  /// assumptions (side and plan areas of a BO 105-sized cabin and tail boom).
  Eigen::Vector3d drag_area_m2{1.02, 7.0, 10.0};
  std::vector<double> x_coefficients{-580.6, -454.0, 6.2, 4648.9};   ///< X_f = c0 + c1 a + c2 a^2 + c3 a^3 [N]
  std::vector<double> z_coefficients{-51.1, -1202.0, 1515.7, -604.2};
  std::vector<double> m_coefficients{-1191.8, 12752.0, 8201.3, -5796.7};  ///< [N m]
  std::vector<double> y_coefficients{-6.9, -2399.0, -1.7, 12.7};    ///< in beta [N]
  std::vector<double> n_coefficients{0.0, -10028.0, 0.0, 0.0};      ///< in beta [N m]
  /// The polynomials' moments (M_f, N_f) are multiplied by this, the forces not (sim/bo105.yaml
  /// says why it is not 1).
  double moment_factor{0.26};
  double reference_speed_mps{30.48};
  double reference_density{1.225};
  double blend_start_mps{5.0};
  double blend_end_mps{15.0};
  double max_angle_deg{20.0};
  double angle_fade_deg{10.0};
  /// Where the flat plate's force acts and the polynomials' moments are taken about, from the
  /// CG (the reference point: their source names no other).
  Eigen::Vector3d p_reference_in_body{0, 0, 0};

  /// Rotor wash (sim/airframe.h RotorWake) on the flat plate: the immersed fraction of the plan
  /// area, the sum of the stations' area fractions times their immersion, sees the air moving
  /// down the shaft at wash_factor times the induced velocity; the rest, and the polynomials,
  /// the free air. wash_factor 0: no wash.
  double wash_factor{1.2};
  std::vector<WashStation> wash_stations{{{1.6, 0.0, 0.0}, 0.36}, {{-0.6, 0.0, 0.0}, 0.36},
                                         {{-2.7, 0.0, 0.0}, 0.14}, {{-4.8, 0.0, 0.0}, 0.14}};

  template <class V>
  void Visit(V& v) {
    v("drag_area_m2", drag_area_m2); v("x_coefficients", x_coefficients);
    v("z_coefficients", z_coefficients); v("m_coefficients", m_coefficients);
    v("y_coefficients", y_coefficients); v("n_coefficients", n_coefficients);
    v("moment_factor", moment_factor); v("reference_speed_mps", reference_speed_mps); v("reference_density", reference_density);
    v("blend_start_mps", blend_start_mps); v("blend_end_mps", blend_end_mps);
    v("max_angle_deg", max_angle_deg); v("angle_fade_deg", angle_fade_deg);
    v("p_reference_in_body", p_reference_in_body); v("wash_factor", wash_factor); v("wash_stations", wash_stations);
  }
  std::vector<std::string> Validate() const;
};

/// A tail surface: lift linear in the local angle of attack up to abs(C_L) <= max_lift_coefficient,
/// no drag (the fuselage polynomials hold it). Past stall (flow from above or below, as in the
/// rotor wash) the force turns into a flat plate's normal force, C_N = normal_force_coefficient
/// sin(angle) along the surface's normal, by a smoothstep in abs(angle) from post_stall_start_deg
/// to post_stall_end_deg.
struct LiftingSurfaceParams {
  double area_m2{0.8};
  Eigen::Vector3d p_in_body{-4.56, 0.0, 0.0};  ///< aerodynamic centre from the CG, body axes [m]
  double incidence_deg{0.0};
  double lift_slope{3.0};          ///< [1/rad]
  double max_lift_coefficient{2.0};
  double post_stall_start_deg{45.0};
  double post_stall_end_deg{70.0};
  double normal_force_coefficient{1.2};  ///< flat plate across the flow (90 deg)

  template <class V>
  void Visit(V& v) {
    v("area_m2", area_m2); v("p_in_body", p_in_body); v("incidence_deg", incidence_deg);
    v("lift_slope", lift_slope); v("max_lift_coefficient", max_lift_coefficient);
    v("post_stall_start_deg", post_stall_start_deg); v("post_stall_end_deg", post_stall_end_deg);
    v("normal_force_coefficient", normal_force_coefficient);
  }
  std::vector<std::string> Validate() const;
};

/// Horizontal tailplane (lift up, -z, at positive local alpha + incidence) and vertical fin
/// (lift toward +y, the tail rotor's side, at positive incidence minus local sideslip). The
/// tailplane sees the main-rotor wash, tailplane_wash_factor times the induced velocity where
/// its aerodynamic centre is in the wake (0: none); the fin is above the boom and aft of the
/// disc, out of the wake.
struct EmpennageParams {
  LiftingSurfaceParams horizontal{0.803, {-4.64, 0.0, 0.0}, 4.0, 3.262, 2.0};
  LiftingSurfaceParams vertical{0.805, {-5.496, 0.0, -0.86}, 4.65, 2.704, 2.0};
  double tailplane_wash_factor{1.5};

  template <class V>
  void Visit(V& v) {
    v("horizontal", horizontal); v("vertical", vertical); v("tailplane_wash_factor", tailplane_wash_factor);
  }
  std::vector<std::string> Validate() const;
};

/// The main rotor's wake as the airframe sees it (sim/airframe.h RotorWake): a straight
/// cylinder of the disc's radius along the skewed wake axis, uniform velocity, a smooth edge.
struct RotorWakeParams {
  bool enabled{true};            ///< false: no wash on any surface
  double edge_width_ratio{0.2};  ///< width of the wake's edge (shear layer), centred on R, / R
  /// The wash fades out (smoothstep) from the first to the second in-plane advance ratio: a
  /// straight cylinder stands for the wake only while it is a tube (sim/bo105.yaml says why).
  double fade_start_advance_ratio{0.10};
  double fade_end_advance_ratio{0.13};

  template <class V>
  void Visit(V& v) {
    v("enabled", enabled); v("edge_width_ratio", edge_width_ratio);
    v("fade_start_advance_ratio", fade_start_advance_ratio); v("fade_end_advance_ratio", fade_end_advance_ratio);
  }
  std::vector<std::string> Validate() const;
};

/// From normalized controls (-1..1) to blade pitch: pitch = centre + half_range * control
/// in the sign stated per channel. Ranges after the FlightGear BO 105 (indicative).
struct MixingParams {
  double collective_centre_deg{9.0};    ///< theta_0 range -0.2..18.2 deg
  double collective_half_range_deg{9.2};
  double lon_centre_deg{2.9};           ///< forward disc tilt -4.7..10.5 deg; theta_1s = -tilt
  double lon_half_range_deg{7.6};
  double lat_centre_deg{0.71};          ///< right disc tilt -4.23..5.65 deg; theta_1c = -tilt
  double lat_half_range_deg{4.94};
  double pedal_centre_deg{8.0};         ///< tail collective -4..20 deg; right pedal lowers it
  double pedal_half_range_deg{12.0};

  template <class V>
  void Visit(V& v) {
    v("collective_centre_deg", collective_centre_deg);
    v("collective_half_range_deg", collective_half_range_deg);
    v("lon_centre_deg", lon_centre_deg); v("lon_half_range_deg", lon_half_range_deg);
    v("lat_centre_deg", lat_centre_deg); v("lat_half_range_deg", lat_half_range_deg);
    v("pedal_centre_deg", pedal_centre_deg); v("pedal_half_range_deg", pedal_half_range_deg);
  }
  std::vector<std::string> Validate() const;
};

/// Servo actuators, one per channel: the servo model (core/servo_model.h, its keys at this
/// level) with the position transducer's noise.
struct ActuatorParams : ServoModel {
  double position_noise{0.002};  ///< the position transducer's (LVDT) noise, 1-sigma, normalized

  template <class V>
  void Visit(V& v) {
    ServoModel::Visit(v);
    v("position_noise", position_noise);
  }
  std::vector<std::string> Validate() const;
};

/// Rotor speed: the rotor's polar inertia driven by the engines' torque (a first-order lag on
/// an isochronous PI governor's demand, limited by the available power) against the rotors'
/// torque. `hold_rotor_speed` keeps Omega at its nominal value instead.
struct EngineParams {
  bool hold_rotor_speed{false};
  double rotor_polar_inertia_kg_m2{1020};  ///< rotor, hub and drivetrain about the shaft
  double engine_time_constant_s{0.3};      ///< torque response to the governor's demand
  double governor_gain{2400};              ///< [N m per rad/s of rotor-speed error]
  double governor_integral_gain{1600};     ///< [N m per rad of integrated error]
  double max_power_kw{626};                ///< at the main-rotor shaft

  template <class V>
  void Visit(V& v) {
    v("hold_rotor_speed", hold_rotor_speed); v("rotor_polar_inertia_kg_m2", rotor_polar_inertia_kg_m2);
    v("engine_time_constant_s", engine_time_constant_s); v("governor_gain", governor_gain);
    v("governor_integral_gain", governor_integral_gain); v("max_power_kw", max_power_kw);
  }
  std::vector<std::string> Validate() const;
};

/// ISA atmosphere and wind: steady, Dryden turbulence and discrete gusts.
struct EnvironmentParams {
  double gravity{9.80665};           ///< [m/s^2]
  double ground_elevation_m{0.0};    ///< above mean sea level, for the ISA density
  Eigen::Vector3d wind_ned{0, 0, 0}; ///< steady wind, the air's velocity [m/s]
  TurbulenceParams turbulence;
  std::vector<GustParams> gusts;

  template <class V>
  void Visit(V& v) {
    v("gravity", gravity); v("ground_elevation_m", ground_elevation_m); v("wind_ned", wind_ned);
    v("turbulence", turbulence); v("gusts", gusts);
  }
  std::vector<std::string> Validate() const;
};

/// Strapdown IMU error model. Defaults: a tactical-grade MEMS unit.
struct ImuParams {
  double gyro_noise_density{4.4e-5};   ///< angle random walk [rad/s/sqrt(Hz)] (0.15 deg/sqrt(h))
  double gyro_turn_on_bias{1.5e-4};    ///< 1-sigma [rad/s] (30 deg/h)
  double gyro_bias_random_walk{2e-6};  ///< [rad/s^2/sqrt(Hz)]
  double accel_noise_density{8.3e-4};  ///< velocity random walk [m/s^2/sqrt(Hz)] (0.05 m/s/sqrt(h))
  double accel_turn_on_bias{0.01};     ///< 1-sigma [m/s^2]
  double accel_bias_random_walk{1e-4}; ///< [m/s^3/sqrt(Hz)]
  double gyro_scale_factor_ppm{300};   ///< 1-sigma turn-on scale-factor error per axis
  double accel_scale_factor_ppm{300};
  double gyro_quantization{1e-5};      ///< output resolution [rad/s] (0: none)
  double accel_quantization{1e-3};     ///< [m/s^2]
  Eigen::Vector3d p_imu_in_body{0, 0, 0};  ///< lever arm from the CG [m]
  /// Known turn-on biases, added to the drawn ones (a campaign disperses them per axis).
  Eigen::Vector3d gyro_bias_rad_s{0, 0, 0};
  Eigen::Vector3d accel_bias_mps2{0, 0, 0};

  template <class V>
  void Visit(V& v) {
    v("gyro_noise_density", gyro_noise_density); v("gyro_turn_on_bias", gyro_turn_on_bias);
    v("gyro_bias_random_walk", gyro_bias_random_walk);
    v("accel_noise_density", accel_noise_density); v("accel_turn_on_bias", accel_turn_on_bias);
    v("accel_bias_random_walk", accel_bias_random_walk);
    v("gyro_scale_factor_ppm", gyro_scale_factor_ppm); v("accel_scale_factor_ppm", accel_scale_factor_ppm);
    v("gyro_quantization", gyro_quantization); v("accel_quantization", accel_quantization);
    v("p_imu_in_body", p_imu_in_body); v("gyro_bias_rad_s", gyro_bias_rad_s);
    v("accel_bias_mps2", accel_bias_mps2);
  }
  std::vector<std::string> Validate() const;
};

/// Attitude and heading reference: first-order lag, white noise and a turn-on offset per angle.
struct AhrsParams {
  double roll_pitch_noise_deg{0.05};  ///< 1-sigma per sample
  double heading_noise_deg{0.2};
  double roll_pitch_bias_deg{0.1};    ///< 1-sigma turn-on offset
  double heading_bias_deg{0.3};
  double lag_s{0.0};                  ///< time constant of the output filter (0: none)
  Eigen::Vector3d bias_deg{0, 0, 0};  ///< known roll, pitch, heading offsets, added to the drawn ones

  template <class V>
  void Visit(V& v) {
    v("roll_pitch_noise_deg", roll_pitch_noise_deg); v("heading_noise_deg", heading_noise_deg);
    v("roll_pitch_bias_deg", roll_pitch_bias_deg); v("heading_bias_deg", heading_bias_deg);
    v("lag_s", lag_s); v("bias_deg", bias_deg);
  }
  std::vector<std::string> Validate() const;
};

/// Radar altimeter: slant range along the body's down axis; noise proportional plus floor.
struct AltimeterParams {
  double noise_floor_m{0.03};       ///< 1-sigma
  double noise_fraction{0.005};     ///< 1-sigma per metre of range
  double max_range_m{750};
  double dropout_probability{0.0};  ///< chance that a sample is invalid (lost return)
  double bias_m{0.0};               ///< constant range offset (a zero not calibrated out)

  template <class V>
  void Visit(V& v) {
    v("noise_floor_m", noise_floor_m); v("noise_fraction", noise_fraction);
    v("max_range_m", max_range_m); v("dropout_probability", dropout_probability); v("bias_m", bias_m);
  }
  std::vector<std::string> Validate() const;
};

/// The plant: airframe, rotors, actuators, environment and sensors.
struct PlantParams {
  MassParams mass;
  MainRotorParams main_rotor;
  TailRotorParams tail_rotor;
  FuselageParams fuselage;
  EmpennageParams empennage;
  RotorWakeParams rotor_wake;
  MixingParams mixing;
  ActuatorParams actuators;
  EngineParams engine;
  EnvironmentParams environment;
  ImuParams imu;
  AhrsParams ahrs;
  AltimeterParams altimeter;
  SkidParams skids;
  double max_speed_mps{80};    ///< flight envelope: the run stops beyond this
  double max_angle_deg{60};    ///< roll or pitch beyond this stops the run

  template <class V>
  void Visit(V& v) {
    v("mass", mass); v("main_rotor", main_rotor); v("tail_rotor", tail_rotor);
    v("fuselage", fuselage); v("empennage", empennage); v("rotor_wake", rotor_wake); v("mixing", mixing);
    v("actuators", actuators); v("engine", engine); v("environment", environment); v("imu", imu);
    v("ahrs", ahrs); v("altimeter", altimeter);
    v("skids", skids); v("max_speed_mps", max_speed_mps); v("max_angle_deg", max_angle_deg);
  }
  std::vector<std::string> Validate() const;
};

/// `params` with every position measured from the CG that mass.cg_offset_m places (rotor hubs,
/// fuselage reference, wash stations, tail surfaces, IMU, skids) and that offset then 0, so a
/// second call changes nothing. The inertias stay as given: they are about the CG already.
/// The dynamics (Plant, trim, linearization) take parameters in this form.
PlantParams ReferredToCg(PlantParams params);

}  // namespace heli::sim

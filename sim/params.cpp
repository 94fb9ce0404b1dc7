#include "sim/params.h"

#include <cmath>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::sim {
namespace {
constexpr const char* kPositive = "must be > 0";
constexpr const char* kNonNegative = "must be >= 0";
constexpr double kFractionSumSlack = 1e-9;  // fractions written to a few digits may round past 1
// The checks main and tail rotor share: geometry, speed and blade-section data.
void RequireBladeSet(config::Problems& p, double radius, double omega, int blades, double chord, double lift_slope,
                     double delta0, double delta2) {
  p.Require(radius > 0, "radius", kPositive);
  p.Require(omega > 0, "omega", kPositive);
  p.Require(blades >= 2 && blades <= 8, "blades", "must be 2..8");
  p.Require(chord > 0 && chord < radius, "chord", "must be in (0, radius)");
  p.Require(lift_slope > 0, "lift_slope", kPositive);
  p.Require(delta0 >= 0, "delta0", kNonNegative);
  p.Require(delta2 >= 0, "delta2", kNonNegative);
}

}  // namespace

std::vector<std::string> MassParams::Validate() const {
  config::Problems p;
  p.Require(mass > 0, "mass", kPositive);
  p.Require(ixx > 0, "ixx", kPositive);
  p.Require(iyy > 0, "iyy", kPositive);
  p.Require(izz > 0, "izz", kPositive);
  p.Require(ixx * izz > ixz * ixz, "ixz", "makes the inertia tensor not positive definite");
  p.Require(cg_offset_m.allFinite() && cg_offset_m.norm() < 1.0, "cg_offset_m", "must be within 1 m of the reference point");
  return p.Take();
}

std::vector<std::string> MainRotorParams::Validate() const {
  config::Problems p;
  RequireBladeSet(p, radius, omega, blades, chord, lift_slope, delta0, delta2);
  p.Require(flap_inertia > 0, "flap_inertia", kPositive);
  p.Require(hub_stiffness >= 0, "hub_stiffness", kNonNegative);
  p.Require(std::abs(shaft_tilt_deg) < 15, "shaft_tilt_deg", "must be within +-15 deg");
  p.Require(ground_effect_min_height_ratio >= 0.3 && ground_effect_min_height_ratio <= 2,
            "ground_effect_min_height_ratio", "must be in 0.3..2 (Cheeseman-Bennett is singular at 0.25)");
  p.Require(induced_power_factor >= 1 && induced_power_factor < 2, "induced_power_factor",
            "must be in [1, 2)");
  p.Require(inflow == "pitt_peters" || inflow == "wake_skew" || inflow == "uniform", "inflow",
            "must be pitt_peters, wake_skew or uniform");
  return p.Take();
}

Eigen::Matrix3d MassParams::InertiaTensor() const {
  Eigen::Matrix3d i;
  i << ixx, 0, -ixz, 0, iyy, 0, -ixz, 0, izz;
  return i;
}

double MainRotorParams::Solidity() const { return blades * chord / (kPi * radius); }

double MainRotorParams::LockNumber(double air_density) const {
  return air_density * lift_slope * chord * radius * radius * radius * radius / flap_inertia;
}

double MainRotorParams::FlapFrequencyRatioSquared() const {
  return 1.0 + hub_stiffness / (flap_inertia * omega * omega);
}

std::vector<std::string> TailRotorParams::Validate() const {
  config::Problems p;
  RequireBladeSet(p, radius, omega, blades, chord, lift_slope, delta0, delta2);
  return p.Take();
}

double TailRotorParams::Solidity() const { return blades * chord / (kPi * radius); }

std::vector<std::string> FuselageParams::Validate() const {
  config::Problems p;
  p.Require(drag_area_m2.minCoeff() >= 0, "drag_area_m2", "areas must be >= 0");
  p.Require(x_coefficients.size() == 4, "x_coefficients", "expected 4 (cubic in alpha)");
  p.Require(z_coefficients.size() == 4, "z_coefficients", "expected 4 (cubic in alpha)");
  p.Require(m_coefficients.size() == 4, "m_coefficients", "expected 4 (cubic in alpha)");
  p.Require(y_coefficients.size() == 4, "y_coefficients", "expected 4 (cubic in beta)");
  p.Require(n_coefficients.size() == 4, "n_coefficients", "expected 4 (cubic in beta)");
  p.Require(moment_factor >= 0 && moment_factor <= 2, "moment_factor", "must be in 0..2");
  p.Require(reference_speed_mps > 0, "reference_speed_mps", kPositive);
  p.Require(reference_density > 0, "reference_density", kPositive);
  p.Require(blend_start_mps >= 0, "blend_start_mps", kNonNegative);
  p.Require(blend_end_mps > blend_start_mps, "blend_end_mps", "must be > blend_start_mps");
  p.Require(max_angle_deg > 0 && max_angle_deg < 90, "max_angle_deg", "must be in (0, 90)");
  p.Require(angle_fade_deg > 0 && max_angle_deg + angle_fade_deg <= 90, "angle_fade_deg",
            "must be > 0 with max_angle_deg + angle_fade_deg <= 90");
  p.Require(wash_factor >= 0 && wash_factor <= 2, "wash_factor",
            "must be in 0..2 (momentum theory: 1 at the disc, 2 in the far wake)");
  double area_fraction_sum = 0.0;
  for (const WashStation& station : wash_stations) area_fraction_sum += station.area_fraction;
  p.Require(area_fraction_sum <= 1.0 + kFractionSumSlack, "wash_stations", "area fractions must sum to at most 1");
  for (size_t i = 0; i < wash_stations.size(); ++i) {
    p.Nest("wash_stations." + std::to_string(i), wash_stations[i].Validate());
  }
  return p.Take();
}

std::vector<std::string> WashStation::Validate() const {
  config::Problems p;
  p.Require(area_fraction >= 0 && area_fraction <= 1, "area_fraction", "must be in 0..1");
  return p.Take();
}

std::vector<std::string> LiftingSurfaceParams::Validate() const {
  config::Problems p;
  p.Require(area_m2 >= 0, "area_m2", kNonNegative);
  p.Require(std::abs(incidence_deg) < 30, "incidence_deg", "must be within +-30 deg");
  p.Require(lift_slope >= 0, "lift_slope", kNonNegative);
  p.Require(max_lift_coefficient > 0, "max_lift_coefficient", kPositive);
  p.Require(post_stall_start_deg > 0 && post_stall_start_deg < 90, "post_stall_start_deg", "must be in (0, 90)");
  p.Require(post_stall_end_deg > post_stall_start_deg && post_stall_end_deg <= 90, "post_stall_end_deg",
            "must be in (post_stall_start_deg, 90]");
  p.Require(normal_force_coefficient >= 0, "normal_force_coefficient", kNonNegative);
  return p.Take();
}

std::vector<std::string> EmpennageParams::Validate() const {
  config::Problems p;
  p.Nest("horizontal", horizontal.Validate());
  p.Nest("vertical", vertical.Validate());
  p.Require(tailplane_wash_factor >= 0 && tailplane_wash_factor <= 2, "tailplane_wash_factor",
            "must be in 0..2 (momentum theory: 1 at the disc, 2 in the far wake)");
  return p.Take();
}

std::vector<std::string> RotorWakeParams::Validate() const {
  config::Problems p;
  p.Require(edge_width_ratio > 0 && edge_width_ratio <= 1, "edge_width_ratio", "must be in (0, 1]");
  p.Require(fade_start_advance_ratio > 0, "fade_start_advance_ratio", kPositive);
  p.Require(fade_end_advance_ratio > fade_start_advance_ratio, "fade_end_advance_ratio",
            "must be > fade_start_advance_ratio");
  return p.Take();
}

std::vector<std::string> MixingParams::Validate() const {
  config::Problems p;
  p.Require(collective_half_range_deg > 0, "collective_half_range_deg", kPositive);
  p.Require(lon_half_range_deg > 0, "lon_half_range_deg", kPositive);
  p.Require(lat_half_range_deg > 0, "lat_half_range_deg", kPositive);
  p.Require(pedal_half_range_deg > 0, "pedal_half_range_deg", kPositive);
  return p.Take();
}

std::vector<std::string> ActuatorParams::Validate() const {
  config::Problems p;
  p.Include(ServoModel::Validate());
  p.Require(position_noise >= 0 && position_noise < 0.1, "position_noise", "must be in [0, 0.1)");
  return p.Take();
}

std::vector<std::string> EngineParams::Validate() const {
  config::Problems p;
  p.Require(rotor_polar_inertia_kg_m2 > 0, "rotor_polar_inertia_kg_m2", kPositive);
  p.Require(engine_time_constant_s > 0 && engine_time_constant_s < 10, "engine_time_constant_s",
            "must be in (0, 10) s");
  p.Require(governor_gain >= 0, "governor_gain", kNonNegative);
  p.Require(governor_integral_gain >= 0, "governor_integral_gain", kNonNegative);
  p.Require(governor_gain > 0 || governor_integral_gain > 0 || hold_rotor_speed, "governor_gain",
            "a governor with no gain cannot hold the rotor speed (set hold_rotor_speed or a gain)");
  p.Require(max_power_kw > 0, "max_power_kw", kPositive);
  return p.Take();
}

std::vector<std::string> EnvironmentParams::Validate() const {
  config::Problems p;
  p.Require(gravity > 0, "gravity", kPositive);
  p.Require(ground_elevation_m > -500 && ground_elevation_m < 6000, "ground_elevation_m",
            "must be in -500..6000 m");
  p.Require(wind_ned.norm() < 40, "wind_ned", "must be below 40 m/s");
  p.Nest("turbulence", turbulence.Validate());
  for (size_t i = 0; i < gusts.size(); ++i) p.Nest("gusts." + std::to_string(i), gusts[i].Validate());
  return p.Take();
}

std::vector<std::string> ImuParams::Validate() const {
  config::Problems p;
  p.Require(gyro_noise_density >= 0, "gyro_noise_density", kNonNegative);
  p.Require(gyro_turn_on_bias >= 0, "gyro_turn_on_bias", kNonNegative);
  p.Require(gyro_bias_random_walk >= 0, "gyro_bias_random_walk", kNonNegative);
  p.Require(accel_noise_density >= 0, "accel_noise_density", kNonNegative);
  p.Require(accel_turn_on_bias >= 0, "accel_turn_on_bias", kNonNegative);
  p.Require(accel_bias_random_walk >= 0, "accel_bias_random_walk", kNonNegative);
  p.Require(gyro_scale_factor_ppm >= 0, "gyro_scale_factor_ppm", kNonNegative);
  p.Require(accel_scale_factor_ppm >= 0, "accel_scale_factor_ppm", kNonNegative);
  p.Require(gyro_quantization >= 0, "gyro_quantization", kNonNegative);
  p.Require(accel_quantization >= 0, "accel_quantization", kNonNegative);
  p.Require(gyro_bias_rad_s.allFinite() && gyro_bias_rad_s.cwiseAbs().maxCoeff() < 0.1, "gyro_bias_rad_s",
            "must be within +-0.1 rad/s per axis");
  p.Require(accel_bias_mps2.allFinite() && accel_bias_mps2.cwiseAbs().maxCoeff() < 2.0, "accel_bias_mps2",
            "must be within +-2 m/s^2 per axis");
  return p.Take();
}

std::vector<std::string> AhrsParams::Validate() const {
  config::Problems p;
  p.Require(roll_pitch_noise_deg >= 0, "roll_pitch_noise_deg", kNonNegative);
  p.Require(heading_noise_deg >= 0, "heading_noise_deg", kNonNegative);
  p.Require(roll_pitch_bias_deg >= 0, "roll_pitch_bias_deg", kNonNegative);
  p.Require(heading_bias_deg >= 0, "heading_bias_deg", kNonNegative);
  p.Require(lag_s >= 0 && lag_s < 1, "lag_s", "must be in [0, 1) s");
  p.Require(bias_deg.allFinite() && bias_deg.cwiseAbs().maxCoeff() <= 10, "bias_deg", "must be within +-10 deg per angle");
  return p.Take();
}

std::vector<std::string> AltimeterParams::Validate() const {
  config::Problems p;
  p.Require(noise_floor_m >= 0, "noise_floor_m", kNonNegative);
  p.Require(noise_fraction >= 0 && noise_fraction < 0.5, "noise_fraction", "must be in [0, 0.5)");
  p.Require(max_range_m > 0, "max_range_m", kPositive);
  p.Require(dropout_probability >= 0 && dropout_probability < 1, "dropout_probability", "must be in [0, 1)");
  p.Require(std::isfinite(bias_m) && std::abs(bias_m) < 10, "bias_m", "must be within +-10 m");
  return p.Take();
}

std::vector<std::string> PlantParams::Validate() const {
  config::Problems p;
  p.Nest("mass", mass.Validate());
  p.Nest("main_rotor", main_rotor.Validate());
  p.Nest("tail_rotor", tail_rotor.Validate());
  p.Nest("fuselage", fuselage.Validate());
  p.Nest("empennage", empennage.Validate());
  p.Nest("rotor_wake", rotor_wake.Validate());
  p.Nest("mixing", mixing.Validate());
  p.Nest("actuators", actuators.Validate());
  p.Nest("engine", engine.Validate());
  p.Nest("environment", environment.Validate());
  p.Nest("imu", imu.Validate());
  p.Nest("ahrs", ahrs.Validate());
  p.Nest("altimeter", altimeter.Validate());
  p.Nest("skids", skids.Validate());
  p.Require(max_speed_mps > 0, "max_speed_mps", kPositive);
  p.Require(max_angle_deg > 0 && max_angle_deg < 90, "max_angle_deg", "must be in (0, 90)");
  return p.Take();
}

PlantParams ReferredToCg(PlantParams p) {
  const Eigen::Vector3d cg = p.mass.cg_offset_m;
  p.main_rotor.p_hub_in_body -= cg;
  p.tail_rotor.p_hub_in_body -= cg;
  p.fuselage.p_reference_in_body -= cg;
  for (WashStation& station : p.fuselage.wash_stations) station.p_in_body -= cg;
  p.empennage.horizontal.p_in_body -= cg;
  p.empennage.vertical.p_in_body -= cg;
  p.imu.p_imu_in_body -= cg;
  p.skids.x_offset_m -= cg.x();
  p.skids.y_offset_m -= cg.y();
  p.skids.height_below_cg_m -= cg.z();
  p.mass.cg_offset_m.setZero();
  return p;
}

}  // namespace heli::sim

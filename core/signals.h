#pragma once
// The signals that cross between stages. Every struct is stamped with the integer clock; SI
// units unless the name says otherwise; frames in names. Nothing here carries truth: the
// truth state lives in core/truth.h, which the on-board stages cannot include.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <iterator>
#include <limits>
#include <vector>

#include "core/time.h"

namespace heli {

/// Pilot-equivalent controls, each normalized to -1..1 over the servo's travel.
/// Signs: collective +1 = full up (max blade pitch); lon_cyclic +1 = stick full forward
/// (nose down); lat_cyclic +1 = stick full right (roll right); pedal +1 = full right pedal
/// (nose right). The mixing to blade pitch is the plant's (sim/bo105.yaml, `mixing`).
struct Command {
  TimeUs t_us{0};
  double collective{0};
  double lon_cyclic{0};
  double lat_cyclic{0};
  double pedal{0};

  /// The four controls as a vector, in this order: [collective lon_cyclic lat_cyclic pedal].
  Eigen::Vector4d Sticks() const { return {collective, lon_cyclic, lat_cyclic, pedal}; }
};

/// Strapdown IMU output at the IMU's position, body axes.
struct ImuSample {
  TimeUs t_us{0};
  Eigen::Vector3d f_body{Eigen::Vector3d::Zero()};      ///< specific force [m/s^2]
  Eigen::Vector3d omega_body{Eigen::Vector3d::Zero()};  ///< angular rate [rad/s]
  bool valid{false};
};

/// Attitude and heading reference output.
struct AhrsSample {
  TimeUs t_us{0};
  double phi{0};    ///< roll [rad]
  double theta{0};  ///< pitch [rad]
  double psi{0};    ///< heading (true north) [rad]
  bool valid{false};
};

/// The servos' electronics: each servo's command as it received it, and its piston's position
/// (its transducer, an LVDT), normalized as Command. The command is the servo's, not the
/// controller's: one lost on the way never reached it.
struct ServoSample {
  TimeUs t_us{0};
  Eigen::Vector4d command{Eigen::Vector4d::Zero()};   ///< [collective lon_cyclic lat_cyclic pedal], -1..1
  TimeUs command_since_us{0};                         ///< since when it has acted (the one before, until then)
  Eigen::Vector4d position{Eigen::Vector4d::Zero()};  ///< the same order
  bool valid{false};
};

/// Radar altimeter: slant range along the body's down axis to the ground.
struct AltimeterSample {
  TimeUs t_us{0};
  double range{0};  ///< [m]
  bool valid{false};
};

/// Camera position and orientation in NED at the exposure instant (the truth the renderer
/// draws from; never seen on board).
struct CameraPose {
  TimeUs t_us{0};
  Eigen::Vector3d p_cam_ned{Eigen::Vector3d::Zero()};
  Eigen::Quaterniond q_cam_to_ned{Eigen::Quaterniond::Identity()};
};

/// Which lines of the interlaced frame a field holds.
enum class FieldParity : std::uint8_t { kEven = 0, kOdd = 1 };

/// One 8-bit gray image (a field of the interlaced CCD), row-major, top row first.
struct Image {
  int width{0};
  int height{0};
  int stride{0};  ///< bytes per row
  FieldParity parity{FieldParity::kEven};
  TimeUs exposure_start_us{0};
  TimeUs exposure_end_us{0};
  std::vector<std::uint8_t> pixels;

  std::uint8_t at(int row, int col) const { return pixels[static_cast<size_t>(row) * stride + col]; }
  /// Mid-exposure time: the instant the image's pose belongs to.
  TimeUs t_us() const { return (exposure_start_us + exposure_end_us) / 2; }
};

/// Status of the vision sensor's estimate.
enum class NavStatus : std::uint8_t { kTracking = 0, kCoasting = 1, kLost = 2 };

/// Faults the on-board side has found by itself (bits of NavEstimate::sensor_faults, the vision
/// sensor's, and PositionHoldState::servo_faults, the controller's): it is never told of a
/// fault, it notices it from the samples' plausibility and their consistency with the estimate
/// or the commands, and stops using what is faulty.
enum SensorFault : std::uint32_t {
  kAltimeterSilent = 1u << 0,      ///< no valid radio height for a while (a dropout)
  kAltimeterStuck = 1u << 1,       ///< the same range, to the bit, sample after sample
  kHeadingFrozen = 1u << 2,        ///< the AHRS heading the same, to the bit, sample after sample
  kHeadingInconsistent = 1u << 3,  ///< the AHRS heading outside the estimate's gate, again and again
  kGyroBias = 1u << 4,             ///< the gyros' rates against the attitude's and heading's rates
  kCameraSilent = 1u << 5,         ///< vision cycles without a field, too many of late
  kCameraFrozen = 1u << 6,         ///< a field no newer than the last one: the camera repeats itself
  kCameraBrightness = 1u << 7,     ///< the features' brightness against their templates' stepped
  /// A servo not where its commands put it (the controller's monitor: PositionHoldState), one
  /// bit each, Command order.
  kServoCollective = 1u << 8,
  kServoLonCyclic = 1u << 9,
  kServoLatCyclic = 1u << 10,
  kServoPedal = 1u << 11,
  kServoTracking = kServoCollective | kServoLonCyclic | kServoLatCyclic | kServoPedal,
  /// The accelerometers' specific force, turned to NED and integrated, against the estimate's
  /// velocity change (the vision sensor's).
  kAccelBias = 1u << 12,
};
/// The names of SensorFault's bits, lowest first ("altimeter_silent", ...).
inline constexpr const char* kSensorFaultNames[] = {"altimeter_silent", "altimeter_stuck", "heading_frozen",
                                                    "heading_inconsistent", "gyro_bias", "camera_silent",
                                                    "camera_frozen", "camera_brightness", "servo_collective",
                                                    "servo_lon_cyclic", "servo_lat_cyclic", "servo_pedal",
                                                    "accel_bias"};
inline constexpr int kSensorFaultCount = 13;

/// Whether the estimate's horizontal position may be flown on (the vision sensor's integrity
/// monitor, vision/integrity.h): usable; degraded (usable, less assured: coasting, a feature
/// left out, no inertial check); unusable (a fault found, the protection level beyond the
/// alert limit, or lost).
enum class Integrity : std::uint8_t { kUsable = 0, kDegraded = 1, kUnusable = 2 };

/// Why the estimate is degraded or unusable (bits of NavEstimate::integrity_reasons).
enum IntegrityReason : std::uint32_t {
  kIntegrityFeatureExcluded = 1u << 0,  ///< a feature's (or the target's fix's) separation beyond its test: left out (a wrong match)
  kIntegrityRegionExcluded = 1u << 1,   ///< an image half's features, moving together, left out
  kIntegritySceneMoves = 1u << 2,       ///< the position against the inertial solution: the ground moves (water)
  kIntegrityAboveAlertLimit = 1u << 3,  ///< the protection level beyond the alert limit
  kIntegrityCoasting = 1u << 4,         ///< no feature updated this estimate
  kIntegrityLost = 1u << 5,             ///< no position (lost, or not yet started)
  kIntegrityNoInertialCheck = 1u << 6,  ///< no inertial solution to check against (IMU gap, biased, none yet)
  /// A match's correlation peak, or its margin over the second peak, fell far below its
  /// feature's own history (partly covered, a shadow, a glint): left out (vision/photometric.h).
  kIntegrityPhotometric = 1u << 7,
  /// The ground nearer the camera than its lens's near limit (CameraGeometry::near_limit_m): the
  /// field is not looked at, the estimate coasts.
  kIntegrityOutOfRange = 1u << 8,
};
/// The names of IntegrityReason's bits, lowest first.
inline constexpr const char* kIntegrityReasonNames[] = {"feature_excluded", "region_excluded", "scene_moves",
                                                        "above_alert_limit", "coasting", "lost",
                                                        "no_inertial_check", "photometric", "out_of_range"};
inline constexpr int kIntegrityReasonCount = 9;
static_assert(std::size(kIntegrityReasonNames) == kIntegrityReasonCount, "a name for every reason bit");

/// Moving-target mode: where the tracked target (the dark square) is.
enum class TargetStatus : std::uint8_t { kNone = 0, kTracking = 1, kCoasting = 2 };

struct TargetEstimate {
  TargetStatus status{TargetStatus::kNone};
  Eigen::Vector2d p_ne_from_target{Eigen::Vector2d::Zero()};  ///< the helicopter's position relative to it [m]
  Eigen::Vector2d v_ne_from_target{Eigen::Vector2d::Zero()};  ///< its rate [m/s]
  Eigen::Vector2d v_target_ne{Eigen::Vector2d::Zero()};       ///< the target's ground velocity [m/s]
  Eigen::Matrix4d covariance{Eigen::Matrix4d::Identity()};    ///< of position and rate
  double score{0};  ///< the ternary mask's response where it was found (0: not seen this field)
  /// Protection level of p_ne_from_target [m], as NavEstimate::hpl_m for the ground position
  /// (a wrong detection the hypothesis; infinite: no target), and its status and reasons.
  double hpl_m{std::numeric_limits<double>::infinity()};
  Integrity integrity{Integrity::kUnusable};
  std::uint32_t integrity_reasons{kIntegrityLost};  ///< IntegrityReason bits
};

/// The vision sensor's output. State order of the covariance: north, east, height, heading,
/// and their rates (the paper's 8-state observer).
struct NavEstimate {
  TimeUs t_us{0};          ///< time of the image this estimate belongs to
  TimeUs available_us{0};  ///< when it reaches the controller (t_us + processing latency)
  Eigen::Vector2d p_ne{Eigen::Vector2d::Zero()};  ///< north, east of the reference point [m]
  Eigen::Vector2d v_ne{Eigen::Vector2d::Zero()};  ///< [m/s]
  double height{0};       ///< above ground [m]
  double height_rate{0};  ///< up positive [m/s]
  double psi{0};          ///< heading [rad]
  double psi_rate{0};     ///< [rad/s]
  Eigen::Matrix<double, 8, 8> covariance{Eigen::Matrix<double, 8, 8>::Identity()};
  int features_used{0};     ///< features whose measurement updated this estimate
  int features_tracked{0};  ///< features held after the cycle (tracked and newly placed)
  NavStatus status{NavStatus::kLost};
  /// The observer runs: height and heading, aided by the radio altimeter and the AHRS, hold
  /// even while the position is lost (false before the aiding sensors first report).
  bool aided{false};
  std::uint32_t sensor_faults{0};  ///< SensorFault bits: what it has found faulty and left out
  /// Horizontal protection level [m]: the true horizontal error exceeds it, undetected, with at
  /// most the integrity risk per estimate (vision/vision.yaml, `integrity`). Infinite: no position.
  double hpl_m{std::numeric_limits<double>::infinity()};
  Integrity integrity{Integrity::kUnusable};
  std::uint32_t integrity_reasons{kIntegrityLost};  ///< IntegrityReason bits
  TargetEstimate target;  ///< moving-target mode only (status kNone otherwise)
};

}  // namespace heli

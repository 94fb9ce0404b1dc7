#pragma once
// The paper's "4D approach" observer: an 8-state Kalman filter (north, east, height, heading
// and their rates) whose measurements are the perspective projections of features held in
// world coordinates, aided by radio height, pitch, roll and heading.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/signals.h"
#include "core/time.h"

namespace heli::vision {

/// State order: north, east, height (up), heading, then their rates.
using StateVector = Eigen::Matrix<double, 8, 1>;
using StateMatrix = Eigen::Matrix<double, 8, 8>;

enum StateIndex { kNorth = 0, kEast, kHeight, kHeading, kNorthRate, kEastRate, kHeightRate, kHeadingRate };

/// The filter's own state: the 8 above and the accelerometer's bias in body axes (x, y, z),
/// which only the extended mode estimates (the seed mode holds it at zero, uncoupled).
constexpr int kFilterStates = 11;
enum BiasIndex { kBiasX = 8, kBiasY, kBiasZ };
using FilterVector = Eigen::Matrix<double, kFilterStates, 1>;
using FilterMatrix = Eigen::Matrix<double, kFilterStates, kFilterStates>;

/// How the observer predicts between images.
enum class ObserverMode : std::uint8_t {
  kSeed,      ///< the paper's: constant velocity and heading rate, driven by white noise
  kExtended,  ///< the IMU's specific force (less the estimated bias) drives the velocities;
              ///< its rates measure the heading rate
};

/// Noise and gating of the observer (vision/vision.yaml, `observer`).
struct ObserverParams {
  double horizontal_accel_noise{0.6};  ///< white acceleration PSD sqrt [m/s^2/sqrt(Hz)]
  double vertical_accel_noise{0.4};
  double yaw_accel_noise{0.2};         ///< [rad/s^2/sqrt(Hz)]
  double pixel_noise_px{0.35};         ///< 1-sigma of a feature's measured position
  double height_noise_m{0.15};         ///< 1-sigma of the radio height after attitude correction
  double heading_noise_deg{0.3};       ///< 1-sigma of the AHRS heading as a measurement
  double tilt_noise_deg{0.05};         ///< 1-sigma of the AHRS roll and pitch the model uses
  double gate_chi2{13.8};              ///< per-feature innovation gate, 2 dof (99.9 %)
  double initial_position_sigma_m{0.05};  ///< of north and east at the start point
  double initial_velocity_sigma_mps{0.3};
  std::string mode{"seed"};                ///< seed or extended (ObserverMode)
  double imu_accel_noise{0.05};            ///< extended: accelerometer white noise [m/s^2/sqrt(Hz)], tilt error included
  double imu_bias_walk{0.002};             ///< extended: bias random walk [m/s^2/sqrt(s)]
  double initial_bias_sigma{0.1};          ///< extended: of each bias component at the start [m/s^2]
  double imu_yaw_rate_noise_dps{0.2};      ///< extended: 1-sigma of the gyros' heading rate per cycle [deg/s]
  /// The sea under the radar altimeter, as the crew reports it (0: over land, no such states):
  /// the elevation of the water under the beam becomes a pair of states, a second-order
  /// resonator at the peak period (SeaSurfaceTransition), and the height is above the mean
  /// surface, the altimeter measuring it less that elevation.
  double sea_elevation_sigma_m{0.0};       ///< the elevation's standard deviation, Hs / 4 [m]
  double sea_peak_period_s{7.5};           ///< the spectrum's peak period Tp [s]
  double sea_damping{0.25};                ///< the resonator's damping ratio: its half-power band ~2 zeta / Tp wide

  ObserverMode Mode() const { return mode == "extended" ? ObserverMode::kExtended : ObserverMode::kSeed; }

  template <class V>
  void Visit(V& v) {
    v("horizontal_accel_noise", horizontal_accel_noise);
    v("vertical_accel_noise", vertical_accel_noise); v("yaw_accel_noise", yaw_accel_noise);
    v("pixel_noise_px", pixel_noise_px); v("height_noise_m", height_noise_m);
    v("heading_noise_deg", heading_noise_deg); v("tilt_noise_deg", tilt_noise_deg);
    v("gate_chi2", gate_chi2);
    v("initial_position_sigma_m", initial_position_sigma_m);
    v("initial_velocity_sigma_mps", initial_velocity_sigma_mps);
    v("mode", mode); v("imu_accel_noise", imu_accel_noise); v("imu_bias_walk", imu_bias_walk);
    v("initial_bias_sigma", initial_bias_sigma); v("imu_yaw_rate_noise_dps", imu_yaw_rate_noise_dps);
    v("sea_elevation_sigma_m", sea_elevation_sigma_m); v("sea_peak_period_s", sea_peak_period_s);
    v("sea_damping", sea_damping);
  }
  std::vector<std::string> Validate() const;
};

/// Roll and pitch from the attitude reference, which the observer does not estimate.
struct TiltAngles {
  double phi{0};
  double theta{0};
};

/// Camera pose implied by the state, the tilt angles and the camera's mounting.
struct CameraPoseEstimate {
  Eigen::Vector3d p_cam_ned;
  Eigen::Matrix3d r_cam_to_ned;
};

/// The measurement model: pixel of a ground feature and its Jacobian w.r.t. the state.
struct FeatureProjection {
  Eigen::Vector2d uv_px;
  Eigen::Matrix<double, 2, 8> h;  ///< d(uv)/d(state)
  Eigen::Matrix<double, 2, 2> h_tilt;  ///< d(uv)/d(roll, pitch): the AHRS error enters here
};

/// A feature's predicted projection beside its measured pixel.
struct FeatureMeasurement {
  FeatureProjection predicted;
  Eigen::Vector2d uv_px;
};

CameraPoseEstimate CameraPoseFromState(const StateVector& x, const TiltAngles& tilt,
                                       const CameraGeometry& camera);

/// Projection of p_feature_ned through the state's camera pose; none when behind the camera.
std::optional<FeatureProjection> ProjectFeature(const StateVector& x, const TiltAngles& tilt,
                                                const CameraGeometry& camera,
                                                const FieldIntrinsics& intrinsics,
                                                const Eigen::Vector3d& p_feature_ned);

/// World point where the pixel's ray meets the ground (down = 0); none if it does not.
std::optional<Eigen::Vector3d> GroundPointOfPixel(const StateVector& x, const TiltAngles& tilt,
                                                  const CameraGeometry& camera,
                                                  const FieldIntrinsics& intrinsics,
                                                  const Eigen::Vector2d& uv_px);

/// Standard gravity, the extended mode's model of it [m/s^2].
constexpr double kStandardGravity = 9.80665;

/// The extended mode's propagation over dt with the IMU's specific force `f_body` at the
/// attitude reference's tilt: position and velocity by the NED acceleration R (f - b) + g
/// (height and its rate up), heading by its rate, bias held. Also its Jacobian, for tests.
FilterVector PropagateImu(const FilterVector& x, const Eigen::Vector3d& f_body, const TiltAngles& tilt, double dt);
FilterMatrix PropagateImuJacobian(const FilterVector& x, const Eigen::Vector3d& f_body, const TiltAngles& tilt,
                                  double dt);

/// The NED acceleration a specific force implies at the heading and tilt: R f + g (down
/// positive), the monitors' view of the accelerometers.
Eigen::Vector3d NedAcceleration(const Eigen::Vector3d& f_body, double psi, const TiltAngles& tilt);

/// The heading rate the body rates give at a tilt: (q sin phi + r cos phi) / cos theta.
double HeadingRateOfBodyRates(const Eigen::Vector3d& omega_body, const TiltAngles& tilt);

/// The sea surface's elevation under the beam and its rate over dt, modelled as a stationary
/// damped oscillator x'' = -w^2 x - 2 zeta w x' + white noise (w = 2 pi / Tp) of standard
/// deviation sigma: its exact transition exp(A dt) and, the process being stationary, its exact
/// noise Q = P - F P F^T with P = diag(sigma^2, w^2 sigma^2) its stationary covariance.
struct SurfaceTransition {
  Eigen::Matrix2d f;
  Eigen::Matrix2d q;
};
SurfaceTransition SeaSurfaceTransition(double sigma_m, double peak_period_s, double damping, double dt);

/// A horizontal position solution: its change from the prediction and its covariance [m, m^2].
struct HorizontalSolution {
  Eigen::Vector2d dp_ne{Eigen::Vector2d::Zero()};
  Eigen::Matrix2d p_ne{Eigen::Matrix2d::Zero()};
};

/// What the features stand on: one rigid scene, or one that moves among itself (water; the
/// integrity monitor's finding, IntegrityMonitor::SceneMovesAmongItself).
enum class FeatureScene : std::uint8_t { kRigid, kMovesAmongItself };

/// Extended Kalman filter over the 8 states (and, extended, the accelerometer bias).
class Observer {
 public:
  Observer(const ObserverParams& params, const StateVector& x0, TimeUs t0_us);

  /// Prediction to t_us (no-op for t_us <= time()): the seed mode's constant velocity, or in
  /// the extended mode the last specific force given to PredictWithImu held.
  void Predict(TimeUs t_us);
  /// Extended mode: propagates to the IMU sample's time with the force it carries (the
  /// attitude reference's tilt for its direction), then holds that force until the next.
  void PredictWithImu(const ImuSample& imu, const TiltAngles& tilt);
  /// Extended mode: the gyros' heading rate as a measurement of the heading rate.
  void UpdateHeadingRate(double psi_rate);
  /// Radio height (already corrected for attitude) as a direct measurement of the height, or
  /// at sea (sea_elevation_sigma_m > 0) of the height less the water's elevation under the beam.
  void UpdateHeight(double height_m);
  /// AHRS heading as a direct measurement of the heading.
  void UpdateHeading(double psi);
  /// Normalized innovation squared of an AHRS heading (for its gate).
  double HeadingNis(double psi) const;
  /// Normalized innovation squared of a feature measurement (for gating), with the pixel
  /// noise and the AHRS tilt error in its covariance.
  double FeatureNis(const FeatureMeasurement& m) const;
  /// The covariance of a feature's innovation [px^2]: state, tilt and pixel noise.
  Eigen::Matrix2d FeatureInnovationCovariance(const FeatureProjection& predicted) const;
  /// Applies the features of one image together. The AHRS tilt error is common to all of
  /// them, so their innovations are correlated: one batch update with the full covariance.
  /// Over a scene that moves among itself (water) they correct only the horizontal position
  /// and velocity, which are then over the water and unusable anyway, and in the extended mode
  /// the height: the heading and its rate are left to the AHRS, and in the extended mode the
  /// height, its rate and the bias to the radio altimeter and the IMU, not pulled along by
  /// waves and drifting foam. The seed mode has no inertial vertical channel: without the
  /// features its height would be the radio altimeter's through a constant-velocity filter,
  /// too late for the height loop (integrity/sea_hover: 2.4 m at worst against 0.34 m), so
  /// there they still correct it; fly the extended mode at sea.
  void UpdateFeatures(const std::vector<FeatureMeasurement>& measurements, FeatureScene scene = FeatureScene::kRigid);
  /// What UpdateFeatures would make of these measurements, without making it: the horizontal
  /// position's change and its covariance after (the integrity monitor's sub-solutions, each
  /// from the same prediction). None: the prediction itself.
  HorizontalSolution SolveFeatures(const std::vector<FeatureMeasurement>& measurements) const;

  StateVector x() const { return x_.head<8>(); }
  StateMatrix p() const { return p_.topLeftCorner<8, 8>(); }
  Eigen::Vector3d bias() const { return x_.tail<3>(); }  ///< accelerometer bias, body axes [m/s^2]
  /// At sea: the water's elevation under the beam and its rate (up) [m, m/s]; zero over land.
  Eigen::Vector2d surface() const { return surface_; }
  Eigen::Matrix2d surface_covariance() const { return p_ss_; }
  TimeUs time() const { return t_us_; }
  ObserverMode mode() const { return mode_; }

 private:
  void PredictSeed(double dt);
  void PredictExtended(double dt);
  /// h: rows over the 8 states (padded with zeros for the bias), or over all of them.
  /// `horizontal_only`: only north, east and their rates corrected (UpdateFeatures's moving scene).
  /// `h_surface`: the rows over the sea surface's states (none: zero), used at sea only.
  void Update(const Eigen::Ref<const Eigen::MatrixXd>& h, const Eigen::Ref<const Eigen::VectorXd>& innovation,
              const Eigen::Ref<const Eigen::MatrixXd>& r, bool horizontal_only = false,
              const Eigen::MatrixX2d* h_surface = nullptr);
  /// The same at sea: over the filter's states and the surface's together.
  void UpdateWithSurface(const Eigen::MatrixXd& h, const Eigen::Ref<const Eigen::VectorXd>& innovation,
                         const Eigen::Ref<const Eigen::MatrixXd>& r, bool horizontal_only);
  /// At sea: the surface's states over dt, `f` the filter's own transition over it.
  void PredictSurface(const FilterMatrix& f, double dt);
  bool AtSea() const { return params_.sea_elevation_sigma_m > 0; }
  /// The features' stacked Jacobian (over the 8 states), innovations and their covariance.
  struct FeatureRows {
    Eigen::MatrixXd h;
    Eigen::VectorXd nu;
    Eigen::MatrixXd r;
  };
  FeatureRows StackFeatures(const std::vector<FeatureMeasurement>& measurements) const;

  ObserverParams params_;
  ObserverMode mode_;
  FilterVector x_;
  FilterMatrix p_;
  TimeUs t_us_;
  Eigen::Vector3d f_body_{0.0, 0.0, -kStandardGravity};  ///< the last specific force (hover's until the first sample)
  TiltAngles tilt_;                             ///< the tilt that came with it
  // At sea: the surface's elevation and rate, their covariance and that with the filter's states.
  Eigen::Vector2d surface_{Eigen::Vector2d::Zero()};
  Eigen::Matrix2d p_ss_{Eigen::Matrix2d::Zero()};
  Eigen::Matrix<double, kFilterStates, 2> p_xs_{Eigen::Matrix<double, kFilterStates, 2>::Zero()};
};

}  // namespace heli::vision

#pragma once
// The paper's "4D approach" observer: an 8-state Kalman filter (north, east, height, heading
// and their rates) whose measurements are the perspective projections of features held in
// world coordinates, aided by radio height, pitch, roll and heading.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/time.h"

namespace heli::vision {

/// State order: north, east, height (up), heading, then their rates.
using StateVector = Eigen::Matrix<double, 8, 1>;
using StateMatrix = Eigen::Matrix<double, 8, 8>;

enum StateIndex { kNorth = 0, kEast, kHeight, kHeading, kNorthRate, kEastRate, kHeightRate, kHeadingRate };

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

  template <class V>
  void Visit(V& v) {
    v("horizontal_accel_noise", horizontal_accel_noise);
    v("vertical_accel_noise", vertical_accel_noise); v("yaw_accel_noise", yaw_accel_noise);
    v("pixel_noise_px", pixel_noise_px); v("height_noise_m", height_noise_m);
    v("heading_noise_deg", heading_noise_deg); v("tilt_noise_deg", tilt_noise_deg);
    v("gate_chi2", gate_chi2);
    v("initial_position_sigma_m", initial_position_sigma_m);
    v("initial_velocity_sigma_mps", initial_velocity_sigma_mps);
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

/// Extended Kalman filter over the 8 states.
class Observer {
 public:
  Observer(const ObserverParams& params, const StateVector& x0, TimeUs t0_us);

  /// Constant-velocity prediction to t_us (no-op for t_us <= time()).
  void Predict(TimeUs t_us);
  /// Radio height (already corrected for attitude) as a direct measurement of the height.
  void UpdateHeight(double height_m);
  /// AHRS heading as a direct measurement of the heading.
  void UpdateHeading(double psi);
  /// Normalized innovation squared of a feature measurement (for gating), with the pixel
  /// noise and the AHRS tilt error in its covariance.
  double FeatureNis(const FeatureMeasurement& m) const;
  /// Applies the features of one image together. The AHRS tilt error is common to all of
  /// them, so their innovations are correlated: one batch update with the full covariance.
  void UpdateFeatures(const std::vector<FeatureMeasurement>& measurements);

  const StateVector& x() const { return x_; }
  const StateMatrix& p() const { return p_; }
  TimeUs time() const { return t_us_; }

 private:
  void Update(const Eigen::Ref<const Eigen::MatrixXd>& h, const Eigen::Ref<const Eigen::VectorXd>& innovation,
              const Eigen::Ref<const Eigen::MatrixXd>& r);

  ObserverParams params_;
  StateVector x_;
  StateMatrix p_;
  TimeUs t_us_;
};

}  // namespace heli::vision

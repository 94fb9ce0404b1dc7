#include "vision/observer.h"

#include <cmath>
#include <numbers>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::vision {
namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

Eigen::Matrix3d BodyToNed(double psi, const TiltAngles& tilt) {
  return QuatFromEuler321({psi, tilt.theta, tilt.phi}).toRotationMatrix();
}

}  // namespace

Eigen::Vector3d NedAcceleration(const Eigen::Vector3d& f_body, double psi, const TiltAngles& tilt) {
  return QuatFromEuler321({psi, tilt.theta, tilt.phi}) * f_body + Eigen::Vector3d(0, 0, kStandardGravity);
}

std::vector<std::string> ObserverParams::Validate() const {
  config::Problems p;
  p.Require(horizontal_accel_noise > 0, "horizontal_accel_noise", "must be > 0");
  p.Require(vertical_accel_noise > 0, "vertical_accel_noise", "must be > 0");
  p.Require(yaw_accel_noise > 0, "yaw_accel_noise", "must be > 0");
  p.Require(pixel_noise_px > 0, "pixel_noise_px", "must be > 0");
  p.Require(height_noise_m > 0, "height_noise_m", "must be > 0");
  p.Require(heading_noise_deg > 0, "heading_noise_deg", "must be > 0");
  p.Require(tilt_noise_deg >= 0, "tilt_noise_deg", "must be >= 0");
  p.Require(gate_chi2 > 0, "gate_chi2", "must be > 0");
  p.Require(initial_position_sigma_m > 0, "initial_position_sigma_m", "must be > 0");
  p.Require(initial_velocity_sigma_mps > 0, "initial_velocity_sigma_mps", "must be > 0");
  p.Require(mode == "seed" || mode == "extended", "mode", "must be seed or extended (got \"" + mode + "\")");
  p.Require(imu_accel_noise > 0, "imu_accel_noise", "must be > 0");
  p.Require(imu_bias_walk >= 0, "imu_bias_walk", "must be >= 0");
  p.Require(initial_bias_sigma > 0, "initial_bias_sigma", "must be > 0");
  p.Require(imu_yaw_rate_noise_dps > 0, "imu_yaw_rate_noise_dps", "must be > 0");
  p.Require(sea_elevation_sigma_m >= 0 && sea_elevation_sigma_m <= 5, "sea_elevation_sigma_m",
            "must be in 0..5 m (0: over land)");
  p.Require(sea_peak_period_s >= 1 && sea_peak_period_s <= 30, "sea_peak_period_s", "must be in 1..30 s");
  p.Require(sea_damping > 0 && sea_damping < 1, "sea_damping", "must be in (0, 1)");
  return p.Take();
}

namespace {

// The NED acceleration the IMU's specific force implies, less the bias.
Eigen::Vector3d AccelerationNed(const FilterVector& x, const Eigen::Vector3d& f_body, const TiltAngles& tilt) {
  return BodyToNed(x[kHeading], tilt) * (f_body - x.tail<3>()) + Eigen::Vector3d(0, 0, kStandardGravity);
}

}  // namespace

FilterVector PropagateImu(const FilterVector& x, const Eigen::Vector3d& f_body, const TiltAngles& tilt, double dt) {
  const Eigen::Vector3d a_ned = AccelerationNed(x, f_body, tilt);
  const Eigen::Vector3d a(a_ned.x(), a_ned.y(), -a_ned.z());  // north, east, up
  FilterVector next = x;
  for (int i = 0; i < 3; ++i) {
    next[kNorth + i] += x[kNorthRate + i] * dt + 0.5 * a[i] * dt * dt;
    next[kNorthRate + i] += a[i] * dt;
  }
  next[kHeading] += x[kHeadingRate] * dt;
  return next;
}

FilterMatrix PropagateImuJacobian(const FilterVector& x, const Eigen::Vector3d& f_body, const TiltAngles& tilt,
                                  double dt) {
  const Eigen::Matrix3d r = BodyToNed(x[kHeading], tilt);
  // d(a_ned)/d(psi) = e_z x (R (f - b)); d(a_ned)/d(b) = -R. Up flips the third row.
  Eigen::Matrix3d flip = Eigen::Matrix3d::Identity();
  flip(2, 2) = -1.0;
  const Eigen::Vector3d da_dpsi = flip * Skew(Eigen::Vector3d::UnitZ()) * (r * (f_body - x.tail<3>()));
  const Eigen::Matrix3d da_db = -flip * r;
  FilterMatrix f = FilterMatrix::Identity();
  for (int i = 0; i < 3; ++i) f(kNorth + i, kNorthRate + i) = dt;
  f(kHeading, kHeadingRate) = dt;
  f.block<3, 1>(kNorth, kHeading) = 0.5 * dt * dt * da_dpsi;
  f.block<3, 1>(kNorthRate, kHeading) = dt * da_dpsi;
  f.block<3, 3>(kNorth, kBiasX) = 0.5 * dt * dt * da_db;
  f.block<3, 3>(kNorthRate, kBiasX) = dt * da_db;
  return f;
}

double HeadingRateOfBodyRates(const Eigen::Vector3d& omega_body, const TiltAngles& tilt) {
  return (omega_body.y() * std::sin(tilt.phi) + omega_body.z() * std::cos(tilt.phi)) / std::cos(tilt.theta);
}

CameraPoseEstimate CameraPoseFromState(const StateVector& x, const TiltAngles& tilt,
                                       const CameraGeometry& camera) {
  const Eigen::Matrix3d r_body_to_ned = BodyToNed(x[kHeading], tilt);
  const Eigen::Vector3d p_cg_ned(x[kNorth], x[kEast], -x[kHeight]);
  return {p_cg_ned + r_body_to_ned * camera.p_cam_in_body,
          r_body_to_ned * CameraToBody(camera).toRotationMatrix()};
}

std::optional<FeatureProjection> ProjectFeature(const StateVector& x, const TiltAngles& tilt,
                                                const CameraGeometry& camera,
                                                const FieldIntrinsics& intrinsics,
                                                const Eigen::Vector3d& p_feature_ned) {
  const Eigen::Matrix3d r_body_to_ned = BodyToNed(x[kHeading], tilt);
  const Eigen::Matrix3d r_cam_to_body = CameraToBody(camera).toRotationMatrix();
  const Eigen::Matrix3d r_ned_to_cam = (r_body_to_ned * r_cam_to_body).transpose();
  const Eigen::Vector3d p_cg_ned(x[kNorth], x[kEast], -x[kHeight]);
  const Eigen::Vector3d v_ned = p_feature_ned - p_cg_ned;  // CG to feature
  const Eigen::Vector3d p_in_cam = r_ned_to_cam * v_ned - r_cam_to_body.transpose() * camera.p_cam_in_body;
  const std::optional<Eigen::Vector2d> uv = intrinsics.Project(p_in_cam);
  if (!uv) return std::nullopt;

  // d(p_in_cam)/d(state): north and east move the CG, height moves it up (down = -h), the
  // heading rotates the body about NED down: d(R^T v)/d(psi) = -R^T (e_z x v).
  Eigen::Matrix3d d_p_d_neh;
  d_p_d_neh.col(0) = -r_ned_to_cam * Eigen::Vector3d::UnitX();
  d_p_d_neh.col(1) = -r_ned_to_cam * Eigen::Vector3d::UnitY();
  d_p_d_neh.col(2) = r_ned_to_cam * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d d_p_d_psi = -r_cam_to_body.transpose() * r_body_to_ned.transpose() *
                                    Eigen::Vector3d::UnitZ().cross(v_ned);
  // Roll and pitch enter through R_body_to_ned = Rz(psi) Ry(theta) Rx(phi).
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(x[kHeading], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(tilt.theta, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d rx = Eigen::AngleAxisd(tilt.phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d d_r_d_phi = rz * ry * rx * Skew(Eigen::Vector3d::UnitX());
  const Eigen::Matrix3d d_r_d_theta = rz * ry * Skew(Eigen::Vector3d::UnitY()) * rx;
  const Eigen::Matrix3d r_body_to_cam = r_cam_to_body.transpose();
  const Eigen::Matrix<double, 2, 3> j_proj = intrinsics.ProjectJacobian(p_in_cam);
  FeatureProjection out;
  out.uv_px = *uv;
  out.h.setZero();
  out.h.block<2, 3>(0, kNorth) = j_proj * d_p_d_neh;
  out.h.col(kHeading) = j_proj * d_p_d_psi;
  out.h_tilt.col(0) = j_proj * (r_body_to_cam * d_r_d_phi.transpose() * v_ned);
  out.h_tilt.col(1) = j_proj * (r_body_to_cam * d_r_d_theta.transpose() * v_ned);
  return out;
}

std::optional<Eigen::Vector3d> GroundPointOfPixel(const StateVector& x, const TiltAngles& tilt,
                                                  const CameraGeometry& camera,
                                                  const FieldIntrinsics& intrinsics,
                                                  const Eigen::Vector2d& uv_px) {
  const CameraPoseEstimate pose = CameraPoseFromState(x, tilt, camera);
  const Eigen::Vector3d ray_ned = pose.r_cam_to_ned * intrinsics.Ray(uv_px);
  if (ray_ned.z() <= 1e-6 || pose.p_cam_ned.z() >= 0) return std::nullopt;
  const double s = -pose.p_cam_ned.z() / ray_ned.z();
  Eigen::Vector3d p = pose.p_cam_ned + s * ray_ned;
  p.z() = 0.0;  // exactly on the ground plane
  return p;
}

SurfaceTransition SeaSurfaceTransition(double sigma_m, double peak_period_s, double damping, double dt) {
  const double w = 2 * std::numbers::pi / peak_period_s, zw = damping * w;
  const double wd = w * std::sqrt(1 - damping * damping);
  const double decay = std::exp(-zw * dt), c = std::cos(wd * dt), sn = std::sin(wd * dt);
  SurfaceTransition t;
  t.f << c + zw / wd * sn, sn / wd,  //
      -w * w * sn / wd, c - zw / wd * sn;
  t.f *= decay;
  const Eigen::Matrix2d stationary = Eigen::Vector2d(sigma_m * sigma_m, w * w * sigma_m * sigma_m).asDiagonal();
  t.q = stationary - t.f * stationary * t.f.transpose();
  return t;
}

Observer::Observer(const ObserverParams& params, const StateVector& x0, TimeUs t0_us)
    : params_(params), mode_(params.Mode()), t_us_(t0_us) {
  x_.setZero();
  x_.head<8>() = x0;
  // North and east start at the known start point; height and heading come from one
  // radio-height and one AHRS sample, so they start with those sensors' uncertainty. The
  // seed mode's bias is no state: zero, without variance, coupled to nothing.
  p_.setZero();
  const double sp = params_.initial_position_sigma_m;
  const double sv = params_.initial_velocity_sigma_mps;
  const double sb = mode_ == ObserverMode::kExtended ? params_.initial_bias_sigma : 0.0;
  p_.diagonal() << sp * sp, sp * sp, std::pow(params_.height_noise_m, 2), std::pow(Rad(params_.heading_noise_deg), 2),
      sv * sv, sv * sv, sv * sv, std::pow(Rad(1.0), 2), sb * sb, sb * sb, sb * sb;
  // At sea the water under the beam starts anywhere the sea puts it: its stationary spread (the
  // noise over a time long enough for the transition to have forgotten where it started).
  if (AtSea()) p_ss_ = SeaSurfaceTransition(params_.sea_elevation_sigma_m, params_.sea_peak_period_s,
                                            params_.sea_damping, 1e9).q;
}

void Observer::Predict(TimeUs t_us) {
  if (t_us <= t_us_) return;
  const double dt = SecondsFromUs(t_us - t_us_);
  if (mode_ == ObserverMode::kExtended) {
    PredictExtended(dt);
  } else {
    PredictSeed(dt);
  }
  x_[kHeading] = WrapPi(x_[kHeading]);
  t_us_ = t_us;
}

void Observer::PredictWithImu(const ImuSample& imu, const TiltAngles& tilt) {
  if (mode_ != ObserverMode::kExtended || !imu.valid) return;
  Predict(imu.t_us);  // with the force held since the last sample
  f_body_ = imu.f_body;
  tilt_ = tilt;
}

void Observer::PredictExtended(double dt) {
  const FilterMatrix f = PropagateImuJacobian(x_, f_body_, tilt_, dt);
  x_ = PropagateImu(x_, f_body_, tilt_, dt);
  // White acceleration noise on each velocity (the accelerometer's), white heading
  // acceleration on the heading rate, a random walk of the bias.
  FilterMatrix q = FilterMatrix::Zero();
  const double qa = std::pow(params_.imu_accel_noise, 2), qy = std::pow(params_.yaw_accel_noise, 2);
  const int axes[4] = {kNorth, kEast, kHeight, kHeading};
  for (int n = 0; n < 4; ++n) {
    const int i = axes[n];
    const double qi = n < 3 ? qa : qy;
    q(i, i) = qi * dt * dt * dt / 3.0;
    q(i, i + 4) = q(i + 4, i) = qi * dt * dt / 2.0;
    q(i + 4, i + 4) = qi * dt;
  }
  for (int i = kBiasX; i <= kBiasZ; ++i) q(i, i) = std::pow(params_.imu_bias_walk, 2) * dt;
  p_ = f * p_ * f.transpose() + q;
  if (AtSea()) PredictSurface(f, dt);
}

void Observer::PredictSurface(const FilterMatrix& f, double dt) {
  const SurfaceTransition t =
      SeaSurfaceTransition(params_.sea_elevation_sigma_m, params_.sea_peak_period_s, params_.sea_damping, dt);
  surface_ = t.f * surface_;
  p_ss_ = t.f * p_ss_ * t.f.transpose() + t.q;
  p_xs_ = f * p_xs_ * t.f.transpose();
}

void Observer::UpdateHeadingRate(double psi_rate) {
  if (mode_ != ObserverMode::kExtended) return;
  Eigen::Matrix<double, 1, 8> h = Eigen::Matrix<double, 1, 8>::Zero();
  h(0, kHeadingRate) = 1.0;
  const Eigen::Matrix<double, 1, 1> innovation(psi_rate - x_[kHeadingRate]);
  const Eigen::Matrix<double, 1, 1> r(std::pow(Rad(params_.imu_yaw_rate_noise_dps), 2));
  Update(h, innovation, r);
}

void Observer::PredictSeed(double dt) {
  StateMatrix f = StateMatrix::Identity();
  for (int i = 0; i < 4; ++i) f(i, i + 4) = dt;
  // Discrete white-noise acceleration model per axis: Q = q [dt^3/3 dt^2/2; dt^2/2 dt].
  const double q_axis[4] = {std::pow(params_.horizontal_accel_noise, 2),
                            std::pow(params_.horizontal_accel_noise, 2),
                            std::pow(params_.vertical_accel_noise, 2),
                            std::pow(params_.yaw_accel_noise, 2)};
  StateMatrix q = StateMatrix::Zero();
  for (int i = 0; i < 4; ++i) {
    q(i, i) = q_axis[i] * dt * dt * dt / 3.0;
    q(i, i + 4) = q(i + 4, i) = q_axis[i] * dt * dt / 2.0;
    q(i + 4, i + 4) = q_axis[i] * dt;
  }
  x_.head<8>() = f * x_.head<8>();
  p_.topLeftCorner<8, 8>() = f * p_.topLeftCorner<8, 8>() * f.transpose() + q;
  if (AtSea()) {
    FilterMatrix whole = FilterMatrix::Identity();  // the seed mode's bias held
    whole.topLeftCorner<8, 8>() = f;
    PredictSurface(whole, dt);
  }
}

namespace {

// Schmidt's consider update: the states a moving scene's features say nothing of keep their
// uncertainty in the innovation's covariance but are not corrected (their rows of the gain
// zero; the Joseph form holds for any gain). Always the heading and its rate (the AHRS's); in
// the extended mode also the height, its rate and the bias (the altimeter's and the IMU's).
void ZeroConsideredRows(Eigen::MatrixXd& k, ObserverMode mode) {
  k.row(kHeading).setZero();
  k.row(kHeadingRate).setZero();
  if (mode == ObserverMode::kExtended) {
    k.row(kHeight).setZero();
    k.row(kHeightRate).setZero();
    k.middleRows(kBiasX, 3).setZero();
  }
}

}  // namespace

void Observer::Update(const Eigen::Ref<const Eigen::MatrixXd>& h8,
                      const Eigen::Ref<const Eigen::VectorXd>& innovation,
                      const Eigen::Ref<const Eigen::MatrixXd>& r, bool horizontal_only,
                      const Eigen::MatrixX2d* h_surface) {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(h8.rows(), kFilterStates);
  h.leftCols(h8.cols()) = h8;
  if (AtSea()) {
    Eigen::MatrixXd ha(h.rows(), kFilterStates + 2);
    ha << h, (h_surface ? Eigen::MatrixX2d(*h_surface) : Eigen::MatrixX2d::Zero(h.rows(), 2));
    UpdateWithSurface(ha, innovation, r, horizontal_only);
    return;
  }
  const Eigen::MatrixXd s = h * p_ * h.transpose() + r;
  Eigen::MatrixXd k = p_ * h.transpose() * s.inverse();
  if (horizontal_only) ZeroConsideredRows(k, mode_);
  x_ += k * innovation;
  x_[kHeading] = WrapPi(x_[kHeading]);
  // Joseph form: stays symmetric positive definite under round-off.
  const FilterMatrix i_kh = FilterMatrix::Identity() - k * h;
  p_ = i_kh * p_ * i_kh.transpose() + k * r * k.transpose();
  p_ = 0.5 * (p_ + p_.transpose()).eval();
}

void Observer::UpdateWithSurface(const Eigen::MatrixXd& h, const Eigen::Ref<const Eigen::VectorXd>& innovation,
                                 const Eigen::Ref<const Eigen::MatrixXd>& r, bool horizontal_only) {
  constexpr int kAll = kFilterStates + 2;
  Eigen::Matrix<double, kAll, 1> x;
  x << x_, surface_;
  Eigen::Matrix<double, kAll, kAll> p;
  p << p_, p_xs_, p_xs_.transpose(), p_ss_;
  const Eigen::MatrixXd s = h * p * h.transpose() + r;
  Eigen::MatrixXd k = p * h.transpose() * s.inverse();
  if (horizontal_only) {
    ZeroConsideredRows(k, mode_);
    k.bottomRows<2>().setZero();  // the water under the altimeter: not the features'
  }
  x += k * innovation;
  const Eigen::Matrix<double, kAll, kAll> i_kh = Eigen::Matrix<double, kAll, kAll>::Identity() - k * h;
  p = i_kh * p * i_kh.transpose() + k * r * k.transpose();
  p = 0.5 * (p + p.transpose()).eval();
  x_ = x.head<kFilterStates>();
  x_[kHeading] = WrapPi(x_[kHeading]);
  surface_ = x.tail<2>();
  p_ = p.topLeftCorner<kFilterStates, kFilterStates>();
  p_xs_ = p.topRightCorner<kFilterStates, 2>();
  p_ss_ = p.bottomRightCorner<2, 2>();
}

void Observer::UpdateHeight(double height_m) {
  Eigen::Matrix<double, 1, 8> h = Eigen::Matrix<double, 1, 8>::Zero();
  h(0, kHeight) = 1.0;
  // At sea the altimeter ranges to the water under it: the height above the mean surface less
  // the elevation there.
  const Eigen::MatrixX2d h_surface = Eigen::RowVector2d(-1.0, 0.0);
  const Eigen::Matrix<double, 1, 1> innovation(height_m - (x_[kHeight] - surface_[0]));
  const Eigen::Matrix<double, 1, 1> r(params_.height_noise_m * params_.height_noise_m);
  Update(h, innovation, r, false, &h_surface);
}

void Observer::UpdateHeading(double psi) {
  Eigen::Matrix<double, 1, 8> h = Eigen::Matrix<double, 1, 8>::Zero();
  h(0, kHeading) = 1.0;
  const Eigen::Matrix<double, 1, 1> innovation(WrapPi(psi - x_[kHeading]));
  const Eigen::Matrix<double, 1, 1> r(std::pow(Rad(params_.heading_noise_deg), 2));
  Update(h, innovation, r);
}

double Observer::HeadingNis(double psi) const {
  const double innovation = WrapPi(psi - x_[kHeading]);
  return innovation * innovation / (p_(kHeading, kHeading) + std::pow(Rad(params_.heading_noise_deg), 2));
}

Eigen::Matrix2d Observer::FeatureInnovationCovariance(const FeatureProjection& predicted) const {
  const double tilt_var = std::pow(Rad(params_.tilt_noise_deg), 2);
  const StateMatrix p = p_.topLeftCorner<8, 8>();
  return predicted.h * p * predicted.h.transpose() + tilt_var * predicted.h_tilt * predicted.h_tilt.transpose() +
         Eigen::Matrix2d::Identity() * std::pow(params_.pixel_noise_px, 2);
}

double Observer::FeatureNis(const FeatureMeasurement& m) const {
  const Eigen::Vector2d nu = m.uv_px - m.predicted.uv_px;
  return nu.dot(FeatureInnovationCovariance(m.predicted).ldlt().solve(nu));
}

Observer::FeatureRows Observer::StackFeatures(const std::vector<FeatureMeasurement>& measurements) const {
  const int n = static_cast<int>(measurements.size());
  FeatureRows rows{Eigen::MatrixXd(2 * n, 8), Eigen::VectorXd(2 * n), Eigen::MatrixXd()};
  Eigen::MatrixXd h_tilt(2 * n, 2);
  for (int i = 0; i < n; ++i) {
    rows.h.block<2, 8>(2 * i, 0) = measurements[i].predicted.h;
    h_tilt.block<2, 2>(2 * i, 0) = measurements[i].predicted.h_tilt;
    rows.nu.segment<2>(2 * i) = measurements[i].uv_px - measurements[i].predicted.uv_px;
  }
  const double tilt_var = std::pow(Rad(params_.tilt_noise_deg), 2);
  rows.r = Eigen::MatrixXd::Identity(2 * n, 2 * n) * std::pow(params_.pixel_noise_px, 2) +
           tilt_var * h_tilt * h_tilt.transpose();
  return rows;
}

void Observer::UpdateFeatures(const std::vector<FeatureMeasurement>& measurements, FeatureScene scene) {
  if (measurements.empty()) return;
  const FeatureRows rows = StackFeatures(measurements);
  Update(rows.h, rows.nu, rows.r, scene == FeatureScene::kMovesAmongItself);
}

HorizontalSolution Observer::SolveFeatures(const std::vector<FeatureMeasurement>& measurements) const {
  const StateMatrix p = p_.topLeftCorner<8, 8>();
  HorizontalSolution solution{Eigen::Vector2d::Zero(), p.topLeftCorner<2, 2>()};
  if (measurements.empty()) return solution;
  // The horizontal rows of the gain and of the covariance after. The features' Jacobian is zero
  // over the extended mode's bias states, so the 8-state block is all they need: exactly the
  // update UpdateFeatures makes, there in Joseph form.
  const FeatureRows rows = StackFeatures(measurements);
  const Eigen::MatrixXd ph = p.topRows<2>() * rows.h.transpose();
  const Eigen::MatrixXd s = rows.h * p * rows.h.transpose() + rows.r;
  const Eigen::LDLT<Eigen::MatrixXd> s_ldlt(s);
  solution.dp_ne = ph * s_ldlt.solve(rows.nu);
  solution.p_ne -= ph * s_ldlt.solve(ph.transpose());
  return solution;
}

}  // namespace heli::vision

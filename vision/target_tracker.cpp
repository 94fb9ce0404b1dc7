#include "vision/target_tracker.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "core/config.h"
#include "core/rotation.h"
#include "vision/vision_image.h"

namespace heli::vision {
namespace {

constexpr double kQuarterTurn = std::numbers::pi / 2;

double WrapQuarter(double a) {
  a = std::fmod(a, kQuarterTurn);
  return a < 0 ? a + kQuarterTurn : a;
}

// The vertex of the parabola through (-1, a), (0, b), (1, c): offset in [-0.5, 0.5].
double ParabolaPeak(double a, double b, double c) {
  const double curvature = a - 2.0 * b + c;
  if (curvature >= 0) return 0.0;
  return std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5);
}

// The state as seen from the square's plane: the helicopter at the origin of north and east,
// its height counted from the plane.
StateVector OnTargetPlane(const StateVector& x, double height_m) {
  StateVector y = x;
  y[kNorth] = 0;
  y[kEast] = 0;
  y[kHeight] = x[kHeight] - height_m;
  return y;
}

// Metres per pixel across and down on the square's plane (its depth at least 0.5 m).
Eigen::Vector2d MetresPerPixel(const FieldIntrinsics& k, const StateVector& on_plane) {
  const double depth_m = std::max(on_plane[kHeight], 0.5);
  return {depth_m / k.fx_px, depth_m / k.fy_px};
}

// The runs along rows of `points` (in row order, each row's left to right, as MakeTernaryMask
// lists them).
std::vector<TernaryMask::Run> RunsOf(const std::vector<cv::Point>& points) {
  std::vector<TernaryMask::Run> runs;
  for (const cv::Point& d : points) {
    if (!runs.empty() && runs.back().dy == d.y && runs.back().dx1 + 1 == d.x) {
      runs.back().dx1 = d.x;
    } else {
      runs.push_back({d.y, d.x, d.x});
    }
  }
  return runs;
}

// The response from the sums over the +1 and -1 pixels (counts at least 1).
MaskResponse FromSums(long sum_plus, long sq_plus, size_t n_plus, long sum_minus, long sq_minus, size_t n_minus) {
  const auto moments = [](long sum, long sum_sq, size_t count, double& mean, double& var) {
    const double n = static_cast<double>(count);
    mean = static_cast<double>(sum) / n;
    var = std::max(0.0, static_cast<double>(sum_sq) / n - mean * mean);
  };
  double mean_plus, var_plus, mean_minus, var_minus;
  moments(sum_plus, sq_plus, n_plus, mean_plus, var_plus);
  moments(sum_minus, sq_minus, n_minus, mean_minus, var_minus);
  MaskResponse r;
  r.contrast_dn = mean_plus - mean_minus;
  r.ring_mean_dn = mean_plus;
  r.score = r.contrast_dn / std::sqrt(0.5 * (var_plus + var_minus) + 1.0);
  return r;
}

}  // namespace

std::vector<std::string> TargetParams::Validate() const {
  config::Problems p;
  p.Require(side_m > 0, "side_m", "must be > 0");
  p.Require(height_m >= 0, "height_m", "must be >= 0");
  p.Require(guard_m >= 0 && guard_m < 0.25 * side_m, "guard_m", "must be in [0, side_m / 4)");
  p.Require(surround_m > guard_m, "surround_m", "must be > guard_m");
  p.Require(orientations >= 1 && orientations <= 90, "orientations", "must be in 1..90");
  p.Require(candidates >= 1 && candidates <= 32, "candidates", "must be in 1..32");
  p.Require(min_score > 0, "min_score", "must be > 0");
  p.Require(min_contrast_dn > 0, "min_contrast_dn", "must be > 0");
  p.Require(track_search_m > 0, "track_search_m", "must be > 0");
  p.Require(lost_after_s > 0, "lost_after_s", "must be > 0");
  p.Require(measurement_sigma_m > 0, "measurement_sigma_m", "must be > 0");
  p.Require(accel_noise > 0, "accel_noise", "must be > 0");
  p.Require(fault_probability > 0 && fault_probability <= 1, "fault_probability", "must be in (0, 1]");
  p.Require(tilt_bias_sigma_deg >= 0 && tilt_bias_sigma_deg < 10, "tilt_bias_sigma_deg", "must be in [0, 10)");
  p.Require(height_sigma_m >= 0, "height_sigma_m", "must be >= 0");
  return p.Take();
}

TernaryMask MakeTernaryMask(const TargetParams& p, double orientation_rad, double m_per_px_u, double m_per_px_v) {
  const double half = 0.5 * p.side_m, outer = half + p.surround_m;
  TernaryMask mask;
  mask.half_width_px = static_cast<int>(std::ceil(outer * std::numbers::sqrt2 / m_per_px_u));
  mask.half_height_px = static_cast<int>(std::ceil(outer * std::numbers::sqrt2 / m_per_px_v));
  const double c = std::cos(orientation_rad), s = std::sin(orientation_rad);
  for (int dv = -mask.half_height_px; dv <= mask.half_height_px; ++dv) {
    for (int du = -mask.half_width_px; du <= mask.half_width_px; ++du) {
      const double x = du * m_per_px_u, y = dv * m_per_px_v;
      // Chebyshev distance from the centre in the square's own axes: its level sets are squares.
      const double a = std::max(std::abs(c * x + s * y), std::abs(-s * x + c * y));
      if (a <= half - p.guard_m) mask.minus.emplace_back(du, dv);
      else if (a >= half + p.guard_m && a <= outer) mask.plus.emplace_back(du, dv);
      else if (a < half + p.guard_m) mask.guard.emplace_back(du, dv);
    }
  }
  mask.minus_runs = RunsOf(mask.minus);
  mask.plus_runs = RunsOf(mask.plus);
  return mask;
}

MaskResponse Respond(const cv::Mat1b& image, const TernaryMask& mask, const cv::Point& centre) {
  if (mask.plus.empty() || mask.minus.empty()) return {};  // the square below a pixel: no response
  const auto add = [&](const std::vector<cv::Point>& set, long& sum, long& sum_sq) {
    for (const cv::Point& d : set) {
      const int g = image(centre.y + d.y, centre.x + d.x);
      sum += g;
      sum_sq += g * g;
    }
  };
  long sum_plus = 0, sq_plus = 0, sum_minus = 0, sq_minus = 0;
  add(mask.plus, sum_plus, sq_plus);
  add(mask.minus, sum_minus, sq_minus);
  return FromSums(sum_plus, sq_plus, mask.plus.size(), sum_minus, sq_minus, mask.minus.size());
}

RegionSums::RegionSums(const cv::Mat1b& image, const cv::Rect& region) {
  const cv::Rect inside = region & cv::Rect(0, 0, image.cols, image.rows);
  origin_ = inside.tl();
  cv::integral(image(inside), sum_, sum_sq_, CV_32S, CV_64F);
}

void RegionSums::Add(const std::vector<TernaryMask::Run>& runs, const cv::Point& centre, long& sum,
                     long& sum_sq) const {
  for (const TernaryMask::Run& r : runs) {
    const int y = centre.y + r.dy - origin_.y, x0 = centre.x + r.dx0 - origin_.x, x1 = centre.x + r.dx1 - origin_.x + 1;
    sum += sum_(y + 1, x1) - sum_(y, x1) - sum_(y + 1, x0) + sum_(y, x0);
    sum_sq += static_cast<long>(sum_sq_(y + 1, x1) - sum_sq_(y, x1) - sum_sq_(y + 1, x0) + sum_sq_(y, x0));
  }
}

MaskResponse RegionSums::Respond(const TernaryMask& mask, const cv::Point& centre) const {
  if (mask.plus.empty() || mask.minus.empty()) return {};
  long sum_plus = 0, sq_plus = 0, sum_minus = 0, sq_minus = 0;
  Add(mask.plus_runs, centre, sum_plus, sq_plus);
  Add(mask.minus_runs, centre, sum_minus, sq_minus);
  return FromSums(sum_plus, sq_plus, mask.plus.size(), sum_minus, sq_minus, mask.minus.size());
}

Eigen::Vector2d DarknessCentroid(const cv::Mat1b& image, const TernaryMask& mask, const cv::Point& centre) {
  const MaskResponse r = Respond(image, mask, centre);
  const double contrast = r.contrast_dn;  // the most darkness a pixel can show
  if (!(contrast > 0)) return Eigen::Vector2d(centre.x, centre.y);  // nothing darker than the ring
  const double ring_mean = r.ring_mean_dn;
  double sum_w = 0;
  Eigen::Vector2d sum_wd = Eigen::Vector2d::Zero();
  for (const auto* set : {&mask.minus, &mask.guard, &mask.plus}) {
    for (const cv::Point& d : *set) {
      const double w = std::clamp(ring_mean - image(centre.y + d.y, centre.x + d.x), 0.0, contrast);
      sum_w += w;
      sum_wd += w * Eigen::Vector2d(d.x, d.y);
    }
  }
  const Eigen::Vector2d offset = sum_w > 0 ? Eigen::Vector2d(sum_wd / sum_w) : Eigen::Vector2d::Zero();
  return Eigen::Vector2d(centre.x, centre.y) + offset;
}

TargetTracker::TargetTracker(const TargetParams& params, const IntegrityParams& integrity,
                             const CameraGeometry& camera)
    : params_(params), integrity_(integrity), camera_(camera) {}

std::vector<cv::Point> TargetTracker::AcquisitionSpots(const cv::Mat1b& image, double mu, double mv,
                                                       int step_u, int step_v) const {
  // The mask's own response on a grid a quarter of the square's inscribed side apart, at two
  // orientations half the symmetry apart (a square turned up to 22.5 deg from either still
  // darkens most of the -1 pixels and lights most of the +1): a spot is a dark square within a
  // light ring, not merely dark (a boat's shadow, dark water and a car's windscreen are darker).
  const std::array<TernaryMask, 2> masks{MakeTernaryMask(params_, 0.0, mu, mv),
                                         MakeTernaryMask(params_, 0.25 * std::numbers::pi, mu, mv)};
  const int mx = std::max(masks[0].half_width_px, masks[1].half_width_px);
  const int my = std::max(masks[0].half_height_px, masks[1].half_height_px);
  std::vector<cv::Point> spots;
  if (image.cols <= 2 * mx || image.rows <= 2 * my) return spots;
  const RegionSums sums(image, cv::Rect(0, 0, image.cols, image.rows));
  struct Scored {
    double score;
    cv::Point at;
  };
  std::vector<Scored> grid;
  for (int v = my; v < image.rows - my; v += step_v) {
    for (int u = mx; u < image.cols - mx; u += step_u) {
      const double score = std::max(sums.Respond(masks[0], {u, v}).score, sums.Respond(masks[1], {u, v}).score);
      grid.push_back({score, {u, v}});
    }
  }
  // Best first (ties by position: the same spots on any machine), one target's extent apart.
  std::sort(grid.begin(), grid.end(), [](const Scored& a, const Scored& b) {
    return a.score != b.score ? a.score > b.score : (a.at.y != b.at.y ? a.at.y < b.at.y : a.at.x < b.at.x);
  });
  for (const Scored& g : grid) {
    if (static_cast<int>(spots.size()) >= params_.candidates || g.score < 0.5 * params_.min_score) break;
    const bool apart = std::none_of(spots.begin(), spots.end(), [&](const cv::Point& s) {
      return std::abs(s.x - g.at.x) <= mx && std::abs(s.y - g.at.y) <= my;
    });
    if (apart) spots.push_back(g.at);
  }
  return spots;
}

std::optional<SquareDetection> TargetTracker::Seek(const cv::Mat1b& image, FieldPixels* field,
                                                   const std::vector<cv::Point>& starts, int range_u, int range_v,
                                                   const std::vector<double>& orientations, double mu,
                                                   double mv) const {
  std::vector<TernaryMask> masks;
  for (const double o : orientations) masks.push_back(MakeTernaryMask(params_, o, mu, mv));
  const auto fits = [&](const TernaryMask& m, const cv::Point& c) {
    return c.x - m.half_width_px >= 0 && c.y - m.half_height_px >= 0 && c.x + m.half_width_px < image.cols &&
           c.y + m.half_height_px < image.rows;
  };
  // What the search, its refinement and the turned masks read (all orientations share an extent).
  const int reach_u = range_u + 1 + masks.front().half_width_px, reach_v = range_v + 1 + masks.front().half_height_px;
  cv::Rect reach;
  for (const cv::Point& s : starts) reach |= cv::Rect(s.x - reach_u, s.y - reach_v, 2 * reach_u + 1, 2 * reach_v + 1);
  const RegionSums sums(image, reach);
  // Coarse: every other pixel over the range, every orientation; then the 3x3 around the best.
  double best = -1e9;
  cv::Point best_at;
  size_t best_mask = 0;
  const auto consider = [&](const cv::Point& c, size_t m) {
    if (!fits(masks[m], c)) return;
    const double score = sums.Respond(masks[m], c).score;
    if (score > best) best = score, best_at = c, best_mask = m;
  };
  for (const cv::Point& start : starts) {
    for (int dv = -range_v; dv <= range_v; dv += 2) {
      for (int du = -range_u; du <= range_u; du += 2) {
        for (size_t m = 0; m < masks.size(); ++m) consider(start + cv::Point(du, dv), m);
      }
    }
  }
  if (best <= -1e9) return std::nullopt;
  const cv::Point coarse = best_at;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) consider(coarse + cv::Point(du, dv), best_mask);
  }
  const TernaryMask& mask = masks[best_mask];
  SquareDetection d;
  d.response = sums.Respond(mask, best_at);
  // The centroid, taken again about the pixel it points to (the mask then sits symmetric).
  d.uv_px = DarknessCentroid(image, mask, best_at);
  const cv::Point recentred(static_cast<int>(std::lround(d.uv_px.x())), static_cast<int>(std::lround(d.uv_px.y())));
  if (fits(mask, recentred)) {
    if (field) {
      field->Ask({{recentred.x - mask.half_width_px, recentred.y - mask.half_height_px, 2 * mask.half_width_px + 1,
                   2 * mask.half_height_px + 1}});
    }
    d.uv_px = DarknessCentroid(image, mask, recentred);
  }
  // The orientation between the mask's neighbours (a step of the acquisition's set apart).
  const double step = kQuarterTurn / params_.orientations, o = orientations[best_mask];
  const auto score_turned = [&](double turn) {
    const TernaryMask m = MakeTernaryMask(params_, o + turn, mu, mv);
    return fits(m, best_at) ? sums.Respond(m, best_at).score : d.response.score;
  };
  d.orientation_rad = WrapQuarter(o + step * ParabolaPeak(score_turned(-step), d.response.score, score_turned(step)));
  return d;
}

void TargetTracker::Predict(TimeUs t_us) {
  const double dt = SecondsFromUs(t_us - t_us_);
  t_us_ = t_us;
  if (dt <= 0) return;
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f.topRightCorner<2, 2>() = dt * Eigen::Matrix2d::Identity();
  const double q = params_.accel_noise * params_.accel_noise;
  Eigen::Matrix4d qm = Eigen::Matrix4d::Zero();
  qm.topLeftCorner<2, 2>() = q * dt * dt * dt / 3 * Eigen::Matrix2d::Identity();
  qm.topRightCorner<2, 2>() = qm.bottomLeftCorner<2, 2>() = q * dt * dt / 2 * Eigen::Matrix2d::Identity();
  qm.bottomRightCorner<2, 2>() = q * dt * Eigen::Matrix2d::Identity();
  r_ = f * r_;
  p_ = f * p_ * f.transpose() + qm;
}

std::pair<Eigen::Vector4d, Eigen::Matrix4d> TargetTracker::Updated(const Eigen::Vector2d& p_ne_from_target) const {
  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h.leftCols<2>().setIdentity();
  const Eigen::Matrix2d r = std::pow(params_.measurement_sigma_m, 2) * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d s = h * p_ * h.transpose() + r;
  const Eigen::Matrix<double, 4, 2> k = p_ * h.transpose() * s.inverse();
  const Eigen::Matrix4d i_kh = Eigen::Matrix4d::Identity() - k * h;
  return {r_ + k * (p_ne_from_target - h * r_), i_kh * p_ * i_kh.transpose() + k * r * k.transpose()};
}

Eigen::Matrix2d TargetFixSystematicCovariance(const TargetParams& params, const CameraGeometry& camera,
                                              const FieldIntrinsics& k, const StateVector& x, const StateMatrix& p,
                                              const TiltAngles& tilt, const Eigen::Vector2d& uv_px) {
  // The fix's Jacobian by central differences over the tilt, the height and the heading; the
  // tilt's offset and the square's height from the parameters, the height's and heading's
  // errors from the observer's covariance (their cross term included).
  const auto fix = [&](const StateVector& xs, const TiltAngles& ts) {
    const auto point = GroundPointOfPixel(OnTargetPlane(xs, params.height_m), ts, camera, k, uv_px);
    return point ? Eigen::Vector2d(-point->head<2>()) : Eigen::Vector2d::Zero();
  };
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, 2, 4> j;  // roll, pitch, height, heading
  for (int i = 0; i < 4; ++i) {
    StateVector xp = x, xm = x;
    TiltAngles tp = tilt, tm = tilt;
    if (i == 0) tp.phi += kStep, tm.phi -= kStep;
    if (i == 1) tp.theta += kStep, tm.theta -= kStep;
    if (i >= 2) {
      const int state = i == 2 ? kHeight : kHeading;
      xp[state] += kStep, xm[state] -= kStep;
    }
    j.col(i) = (fix(xp, tp) - fix(xm, tm)) / (2 * kStep);
  }
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  c(0, 0) = c(1, 1) = std::pow(Rad(params.tilt_bias_sigma_deg), 2);
  c(2, 2) = p(kHeight, kHeight) + params.height_sigma_m * params.height_sigma_m;
  c(3, 3) = p(kHeading, kHeading);
  c(2, 3) = c(3, 2) = p(kHeight, kHeading);
  return j * c * j.transpose();
}

TargetEstimate TargetTracker::Estimate(const StateVector& x, bool measured, bool excluded) const {
  TargetEstimate e;
  if (!started_) return e;
  e.status = measured ? TargetStatus::kTracking : TargetStatus::kCoasting;
  e.p_ne_from_target = r_.head<2>();
  e.v_ne_from_target = r_.tail<2>();
  // d(heli - target)/dt = v_heli - v_target
  e.v_target_ne = Eigen::Vector2d(x[kNorthRate], x[kEastRate]) - r_.tail<2>();
  e.covariance = p_;
  e.score = measured && detection_ ? detection_->response.score : 0.0;
  e.integrity_reasons = (measured ? 0u : kIntegrityCoasting) | (excluded ? kIntegrityFeatureExcluded : 0u);
  e.hpl_m = std::max(TargetFaultFreeHpl(p_.topLeftCorner<2, 2>(), systematic_, integrity_), measured ? fix_hpl_m_ : 0.0);
  e.integrity = StatusOf(e.integrity_reasons, e.hpl_m, integrity_.alert_limit_m);
  return e;
}

TargetEstimate TargetTracker::Process(const cv::Mat1b& image, const FieldIntrinsics& k, const StateVector& x,
                                      const StateMatrix& p, const TiltAngles& tilt, TimeUs t_us) {
  return Run(image, nullptr, k, x, p, tilt, t_us);
}

TargetEstimate TargetTracker::Process(FieldPixels& field, const FieldIntrinsics& k, const StateVector& x,
                                      const StateMatrix& p, const TiltAngles& tilt, TimeUs t_us) {
  return Run(AsMat(field.image()), &field, k, x, p, tilt, t_us);
}

std::optional<TargetTracker::TrackedSearch> TargetTracker::Around(const Eigen::Vector2d& from_target_ne,
                                                                  const FieldIntrinsics& k,
                                                                  const StateVector& on_plane,
                                                                  const TiltAngles& tilt) const {
  const auto predicted =
      ProjectFeature(on_plane, tilt, camera_, k, Eigen::Vector3d(-from_target_ne.x(), -from_target_ne.y(), 0.0));
  if (!predicted) return std::nullopt;
  TrackedSearch search;
  search.start = cv::Point(static_cast<int>(std::lround(predicted->uv_px.x())),
                           static_cast<int>(std::lround(predicted->uv_px.y())));
  const Eigen::Vector2d m = MetresPerPixel(k, on_plane);
  search.range_u = static_cast<int>(std::ceil(params_.track_search_m / m.x()));
  search.range_v = static_cast<int>(std::ceil(params_.track_search_m / m.y()));
  // What Seek reads before it recentres: the masks (all orientations share one extent) over the
  // range and the 3 x 3 refinement around it; a pixel to spare. Where it recentres it asks again.
  const TernaryMask extent = MakeTernaryMask(params_, 0.25 * std::numbers::pi, m.x(), m.y());
  const int reach_u = search.range_u + 1 + extent.half_width_px + 1;
  const int reach_v = search.range_v + 1 + extent.half_height_px + 1;
  search.region = {search.start.x - reach_u, search.start.y - reach_v, 2 * reach_u + 1, 2 * reach_v + 1};
  return search;
}

std::optional<PixelRect> TargetTracker::ExpectedRegion(const FieldIntrinsics& k, const StateVector& x,
                                                       const TiltAngles& tilt, TimeUs t_us) const {
  if (!started_ || SecondsFromUs(t_us - last_fix_us_) > params_.lost_after_s) return std::nullopt;
  const double dt = std::max(SecondsFromUs(t_us - t_us_), 0.0);
  const auto search = Around(r_.head<2>() + dt * r_.tail<2>(), k, OnTargetPlane(x, params_.height_m), tilt);
  return search ? std::optional<PixelRect>(search->region) : std::nullopt;
}

TargetEstimate TargetTracker::Run(const cv::Mat1b& image, FieldPixels* field, const FieldIntrinsics& k,
                                  const StateVector& x, const StateMatrix& p, const TiltAngles& tilt, TimeUs t_us) {
  if (started_ && SecondsFromUs(t_us - last_fix_us_) > params_.lost_after_s) started_ = false;
  if (started_) Predict(t_us);
  const StateVector on_plane = OnTargetPlane(x, params_.height_m);
  const Eigen::Vector2d m = MetresPerPixel(k, on_plane);
  const double mu = m.x(), mv = m.y();
  const double step = kQuarterTurn / params_.orientations;
  std::vector<cv::Point> starts;
  std::vector<double> orientations;
  int range_u = 4, range_v = 2;
  if (started_) {
    // Around the prediction, at the orientations next to the last.
    const std::optional<TrackedSearch> search = Around(r_.head<2>(), k, on_plane, tilt);
    if (search) {
      starts.push_back(search->start);
      range_u = search->range_u, range_v = search->range_v;
      if (field) field->Ask({search->region});
    }
    for (int i = -2; i <= 2; ++i) orientations.push_back(orientation_rad_ + i * step);
  } else {
    if (field) field->AskAll();  // acquiring: the best spots anywhere, each sought a grid step around
    const double inner_m = (0.5 * params_.side_m - params_.guard_m) * std::numbers::sqrt2;
    range_u = std::max(1, static_cast<int>(0.25 * inner_m / mu));
    range_v = std::max(1, static_cast<int>(0.25 * inner_m / mv));
    starts = AcquisitionSpots(image, mu, mv, range_u, range_v);
    for (int i = 0; i < params_.orientations; ++i) orientations.push_back(i * step);
  }
  detection_ = starts.empty() ? std::nullopt : Seek(image, field, starts, range_u, range_v, orientations, mu, mv);
  const bool found = detection_ && detection_->response.score >= params_.min_score &&
                     detection_->response.contrast_dn >= params_.min_contrast_dn;
  const auto point = found ? GroundPointOfPixel(on_plane, tilt, camera_, k, detection_->uv_px) : std::nullopt;
  if (!point) {
    detection_.reset();
    return Estimate(x, false, false);
  }
  const Eigen::Vector2d fix = -point->head<2>();  // the helicopter from the target
  systematic_ = TargetFixSystematicCovariance(params_, camera_, k, x, p, tilt, detection_->uv_px);
  if (!started_) {
    // Acquired: a square past the score and contrast tests, with nothing to check it against.
    started_ = true;
    t_us_ = t_us;
    r_ << fix, 0.0, 0.0;
    p_.setZero();
    p_.topLeftCorner<2, 2>() = std::pow(params_.measurement_sigma_m, 2) * Eigen::Matrix2d::Identity();
    p_.bottomRightCorner<2, 2>() = 16.0 * Eigen::Matrix2d::Identity();  // a car's speed: unknown
    fix_hpl_m_ = 0;
  } else {
    const auto [r, pu] = Updated(fix);
    const TargetFixCheck check = CheckTargetFix(r.head<2>() - r_.head<2>(), p_.topLeftCorner<2, 2>(),
                                                pu.topLeftCorner<2, 2>(), systematic_, params_.fault_probability,
                                                integrity_);
      if (check.wrong_detection.found) {  // left out: the filter coasts on its prediction
      detection_.reset();
      return Estimate(x, false, true);
    }
    r_ = r, p_ = pu;
    fix_hpl_m_ = check.hpl_m;
  }
  last_fix_us_ = t_us;
  orientation_rad_ = detection_->orientation_rad;
  return Estimate(x, true, false);
}

}  // namespace heli::vision

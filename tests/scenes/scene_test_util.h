#pragma once
// Fixtures shared by the scenes tests: poses, image conversion and an independent CPU
// ray-caster of the ground that the GL renderer is checked against.
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/camera_model.h"
#include "core/config.h"
#include "core/signals.h"
#include "scenes/ground_texture.h"
#include "scenes/scene_params.h"

namespace heli::scenes::test_util {

/// Camera axes in NED for a camera looking straight down with the image's top to the north,
/// then turned by `yaw_rad` about down: x_cam = east, y_cam = south, z_cam = down at yaw 0.
inline Eigen::Quaterniond DownwardCamera(double yaw_rad) {
  Eigen::Matrix3d r_cam_to_ned;
  r_cam_to_ned << 0, -1, 0,  //
      1, 0, 0,               //
      0, 0, 1;
  return Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(r_cam_to_ned);
}

/// A pose at `p_cam_ned` with orientation `q_cam_to_ned`.
inline CameraPose Pose(const Eigen::Vector3d& p_cam_ned, const Eigen::Quaterniond& q_cam_to_ned) {
  CameraPose pose;
  pose.p_cam_ned = p_cam_ned;
  pose.q_cam_to_ned = q_cam_to_ned;
  return pose;
}

/// scenes/<name>.yaml loaded strictly, its sea and boats resolved against world/ and validated,
/// its image (if any) named as heli-hil names it: relative to the scene file.
inline SceneParams LoadSceneFile(const std::string& name) {
  const std::filesystem::path path = std::filesystem::path(HELI_SOURCE_DIR) / "scenes" / (name + ".yaml");
  const config::Document doc = config::Document::Load(path.string());
  SceneParams scene;
  config::Reader(doc).ReadRoot(scene);
  config::ThrowIfAny(doc.name(), ResolveWorld(scene, std::string(HELI_SOURCE_DIR) + "/world"));
  config::ThrowIfAny(doc.name(), scene.Validate());
  if (scene.ground.style == "image") {
    scene.ground.image.image_path = (path.parent_path() / scene.ground.image.image_path).string();
  }
  return scene;
}

/// Writes `text` to `path` (test fixtures).
inline void WriteTextFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// The image's pixels as floats (row-major, stride honoured).
inline cv::Mat1f ToFloat(const Image& image) {
  const cv::Mat view(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()),
                     static_cast<size_t>(image.stride));
  cv::Mat1f out;
  view.convertTo(out, CV_32F);
  return out;
}

/// Mean absolute difference of two equally sized images [DN].
inline double MeanAbsDiff(const Image& a, const Image& b) {
  cv::Mat1f diff;
  cv::absdiff(ToFloat(a), ToFloat(b), diff);
  return cv::mean(diff)[0];
}

/// The field as an independent CPU ray-caster sees it: rays through `samples` x `samples`
/// points in every pixel (pixel (u, v) spans u +- 0.5, v +- 0.5 around its centre, as
/// FieldIntrinsics defines), each intersected with the ground and shaded by GroundAlbedo and
/// LitRadiance, averaged. Values in DN (0..255); sky where a ray misses the ground.
inline cv::Mat1f ReferenceField(const SceneParams& scene, const GroundTextures& textures,
                                const FieldIntrinsics& k, const CameraPose& pose, int samples = 4) {
  cv::Mat1f out(k.height_px, k.width_px);
  const Eigen::Matrix3d r_cam_to_ned = pose.q_cam_to_ned.normalized().toRotationMatrix();
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      double sum = 0;
      for (int j = 0; j < samples; ++j) {
        for (int i = 0; i < samples; ++i) {
          const Eigen::Vector2d uv(u - 0.5 + (i + 0.5) / samples, v - 0.5 + (j + 0.5) / samples);
          const Eigen::Vector3d ray_ned = r_cam_to_ned * k.Ray(uv);
          const double range = -pose.p_cam_ned.z() / ray_ned.z();
          if (ray_ned.z() <= 0 || range <= 0) {
            sum += scene.sky_radiance;
            continue;
          }
          const Eigen::Vector3d p_ned = pose.p_cam_ned + range * ray_ned;
          sum += LitRadiance(scene, GroundAlbedo(scene.ground, textures, p_ned.head<2>()));
        }
      }
      out(v, u) = static_cast<float>(255.0 * sum / (samples * samples));
    }
  }
  return out;
}

/// How `b` sits on `a`: b(x) ~ a(x - shift_px), and the normalized cross-correlation of the
/// two once aligned (near 1 for the same pattern, near 0 for unrelated ones).
struct ShiftFit {
  cv::Point2d shift_px;
  double ncc{0};
};

/// Zero mean, unit standard deviation over the whole matrix.
inline cv::Mat1f Normalized(const cv::Mat1f& m) {
  cv::Scalar mean, stddev;
  cv::meanStdDev(m, mean, stddev);
  cv::Mat1f out = (m - mean[0]) / std::max(stddev[0], 1e-9);
  return out;
}

/// Measures the shift of `b` relative to `a`: phase correlation for the coarse shift (its
/// own sub-pixel estimate is biased by ~0.1 px here), then Gauss-Newton least squares of the
/// normalized images over the interior (Lucas-Kanade for a translation), accurate to ~0.01 px.
inline ShiftFit MeasureShift(const cv::Mat1f& a, const cv::Mat1f& b) {
  constexpr int kMaxIterations = 20;
  constexpr double kConvergedPx = 1e-4;
  cv::Mat window;
  cv::createHanningWindow(window, a.size(), CV_32F);
  ShiftFit fit;
  fit.shift_px = cv::phaseCorrelate(a, b, window);
  const int margin = 8 + static_cast<int>(std::ceil(std::abs(fit.shift_px.x) + std::abs(fit.shift_px.y)));
  const cv::Rect interior(margin, margin, a.cols - 2 * margin, a.rows - 2 * margin);
  const cv::Mat1f a_n = Normalized(a(interior).clone());
  for (int i = 0; i < kMaxIterations; ++i) {
    // b_back(x) = b(x + shift) ~ a(x)
    const cv::Mat back = (cv::Mat_<double>(2, 3) << 1, 0, fit.shift_px.x, 0, 1, fit.shift_px.y);
    cv::Mat1f b_back;
    cv::warpAffine(b, b_back, back, b.size(), cv::INTER_CUBIC | cv::WARP_INVERSE_MAP, cv::BORDER_REFLECT);
    cv::Mat1f gx, gy;
    cv::Sobel(b_back, gx, CV_32F, 1, 0, 3, 1.0 / 8);  // scaled to d/dx per pixel
    cv::Sobel(b_back, gy, CV_32F, 0, 1, 3, 1.0 / 8);
    cv::Scalar mean, stddev;
    cv::meanStdDev(b_back(interior), mean, stddev);
    const double scale = 1.0 / std::max(stddev[0], 1e-9);
    const cv::Mat1f b_n = (b_back(interior) - mean[0]) * scale;
    const cv::Mat1f jx = gx(interior) * scale, jy = gy(interior) * scale;
    const cv::Mat1f r = b_n - a_n;
    const double hxx = jx.dot(jx), hxy = jx.dot(jy), hyy = jy.dot(jy);
    const double gxr = jx.dot(r), gyr = jy.dot(r);
    const double det = hxx * hyy - hxy * hxy;
    const cv::Point2d step(-(hyy * gxr - hxy * gyr) / det, -(hxx * gyr - hxy * gxr) / det);
    fit.shift_px += step;
    fit.ncc = a_n.dot(b_n) / static_cast<double>(a_n.total());
    if (std::abs(step.x) + std::abs(step.y) < kConvergedPx) break;
  }
  return fit;
}

}  // namespace heli::scenes::test_util

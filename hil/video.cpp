#include "hil/video.h"

#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <stdexcept>

namespace heli::hil {
namespace {

constexpr int kLineDoubling = 2;  // a field's lines doubled: the frame's 4:3 aspect
const cv::Scalar kShadeTint{200, 0, 200};  // BGR

cv::Scalar StatusColour(vision::FeatureStatus status) {
  switch (status) {
    case vision::FeatureStatus::kNew: return {255, 255, 0};       // cyan
    case vision::FeatureStatus::kTracked: return {0, 220, 0};     // green
    case vision::FeatureStatus::kMissed: return {0, 165, 255};    // orange
    case vision::FeatureStatus::kDropped: return {0, 0, 255};     // red
    case vision::FeatureStatus::kRecalled: return {255, 0, 255};  // magenta
  }
  return {255, 255, 255};
}

cv::Point2d FramePoint(const Eigen::Vector2d& uv_px) { return {uv_px.x(), uv_px.y() * kLineDoubling}; }

cv::Rect2d FrameBox(const Eigen::Vector2d& centre_uv_px, const cv::Size& size_px) {
  return {centre_uv_px.x() - size_px.width / 2.0, (centre_uv_px.y() - size_px.height / 2.0) * kLineDoubling,
          static_cast<double>(size_px.width), static_cast<double>(size_px.height * kLineDoubling)};
}

const char* StatusName(NavStatus s) {
  return s == NavStatus::kTracking ? "tracking" : s == NavStatus::kCoasting ? "coasting" : "lost";
}

}  // namespace

CameraVideoWriter::CameraVideoWriter(const std::string& path, const RunConfig& config)
    : occluders_(config.scene_params.image_occluders),
      template_px_(config.vision.ncc.template_width_px, config.vision.ncc.template_height_px),
      search_px_(config.vision.extraction.search_width_px, config.vision.extraction.search_height_px),
      field_px_(config.camera.geometry.frame_width_px, config.camera.geometry.frame_height_px / 2) {
  const cv::Size frame(config.camera.geometry.frame_width_px, config.camera.geometry.frame_height_px / 2 * kLineDoubling);
  for (const char* codec : {"avc1", "mp4v"}) {
    const int fourcc = cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]);
    if (writer_.open(path, cv::CAP_FFMPEG, fourcc, config.rates.vision_hz, frame, true)) return;
  }
  throw std::runtime_error(path + ": OpenCV cannot write an MP4 video here (no FFmpeg encoder for H.264 or MPEG-4)");
}

void CameraVideoWriter::Write(const Image& field, const NavEstimate& nav,
                              const std::vector<vision::FeatureReport>& reports) {
  writer_.write(Annotated(field, nav, reports));
  ++frames_;
}

// The shades as the renderer drew them: each covers along one axis of the image, so one row
// (or column) of coverage tints the whole frame.
void CameraVideoWriter::TintShades(cv::Mat& frame, double t_s) const {
  const int width = frame.cols, height = frame.rows / kLineDoubling;
  for (const scenes::ImageOccluderParams& o : occluders_) {
    if (o.FractionAt(t_s) <= 0) continue;
    const bool across = o.side == "left" || o.side == "right";
    cv::Mat mask(frame.size(), CV_8U, cv::Scalar(0));
    for (int i = 0; i < (across ? width : height); ++i) {
      if (o.Coverage(t_s, across ? i : 0, across ? 0 : i, width, height) < 0.5) continue;
      if (across) mask.col(i).setTo(255);
      else mask.rowRange(i * kLineDoubling, (i + 1) * kLineDoubling).setTo(255);
    }
    cv::Mat tinted;
    cv::addWeighted(frame, 0.6, cv::Mat(frame.size(), frame.type(), kShadeTint), 0.4, 0, tinted);
    tinted.copyTo(frame, mask);
  }
}

cv::Mat CameraVideoWriter::Annotated(const Image& field, const NavEstimate& nav,
                                     const std::vector<vision::FeatureReport>& reports) const {
  const cv::Mat gray = field.width > 0 ? cv::Mat(field.height, field.width, CV_8U,
                                                 const_cast<std::uint8_t*>(field.pixels.data()),
                                                 static_cast<size_t>(field.stride))
                                       : cv::Mat(field_px_, CV_8U, cv::Scalar(0));
  cv::Mat doubled, frame;
  cv::resize(gray, doubled, {gray.cols, gray.rows * kLineDoubling}, 0, 0, cv::INTER_NEAREST);
  cv::cvtColor(doubled, frame, cv::COLOR_GRAY2BGR);
  const double t_s = SecondsFromUs(nav.t_us);
  TintShades(frame, t_s);
  for (const vision::FeatureReport& r : reports) {
    const cv::Scalar colour = StatusColour(r.status);
    if (r.status != vision::FeatureStatus::kNew) {
      cv::rectangle(frame, FrameBox(r.predicted_uv_px, search_px_), colour, 1, cv::LINE_AA);
      cv::drawMarker(frame, FramePoint(r.predicted_uv_px), colour, cv::MARKER_CROSS, 10, 1, cv::LINE_AA);
    }
    if (r.status == vision::FeatureStatus::kNew || r.status == vision::FeatureStatus::kTracked ||
        r.status == vision::FeatureStatus::kRecalled) {
      cv::rectangle(frame, FrameBox(r.measured_uv_px, template_px_), colour, 2, cv::LINE_AA);
      cv::circle(frame, FramePoint(r.measured_uv_px), 3, colour, cv::FILLED, cv::LINE_AA);
    }
    cv::putText(frame, std::to_string(r.id), FramePoint(r.measured_uv_px) + cv::Point2d(6, -6),
                cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv::LINE_AA);
  }
  char caption[160];
  std::snprintf(caption, sizeof caption, "t %.2f s   features %d tracked, %d used   %s", t_s, nav.features_tracked,
                nav.features_used, StatusName(nav.status));
  cv::putText(frame, caption, {10, frame.rows - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
  cv::putText(frame, caption, {10, frame.rows - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255), 1,
              cv::LINE_AA);
  return frame;
}

}  // namespace heli::hil

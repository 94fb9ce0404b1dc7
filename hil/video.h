#pragma once
// camera.mp4 (`heli-hil run --video`): per vision cycle the field it took, its lines doubled to
// the frame's aspect, with what the vision sensor did drawn in: each feature's search window
// around its predicted position, its template around the measured one, the prediction (cross)
// and the measurement (dot) coloured by the feature's status, the scripted shades tinted, and
// the time, the feature counts and the estimate's status written in. For looking at, never
// read back: it is not part of the run's bit-identical results.
#include <opencv2/videoio.hpp>

#include <string>
#include <vector>

#include "core/signals.h"
#include "hil/run_config.h"
#include "vision/vision_sensor.h"

namespace heli::hil {

class CameraVideoWriter {
 public:
  /// Opens `path` (H.264 where OpenCV's FFmpeg has an encoder for it, else MPEG-4 part 2);
  /// std::runtime_error when neither can be written.
  CameraVideoWriter(const std::string& path, const RunConfig& config);
  void Write(const Image& field, const NavEstimate& nav, const std::vector<vision::FeatureReport>& reports);
  int frames() const { return frames_; }

 private:
  cv::Mat Annotated(const Image& field, const NavEstimate& nav, const std::vector<vision::FeatureReport>& reports) const;
  void TintShades(cv::Mat& frame, double t_s) const;

  cv::VideoWriter writer_;
  std::vector<scenes::ImageOccluderParams> occluders_;
  cv::Size template_px_, search_px_;  ///< in field pixels
  cv::Size field_px_;                 ///< a field's size (a cycle with none delivered shows black)
  int frames_{0};
};

}  // namespace heli::hil

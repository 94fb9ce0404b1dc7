#include "app/render_command.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/config.h"
#include "core/rotation.h"
#include "hil/run_config.h"
#include "hil/simulation.h"
#include "report/plot.h"
#include "scenes/camera_sensor.h"
#include "scenes/renderer.h"

namespace heli::app {

using hil::RunConfig;
using hil::CameraPoseOf;
using hil::LoadRunConfig;
namespace {

namespace fs = std::filesystem;

constexpr TimeUs kFieldPeriodUs = 20000;  // PAL: the odd field 20 ms after the even one

TruthState ParsePose(const std::string& text) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw config::ConfigError({"--pose " + text + ": '" + item + "' is not a number"});
    }
  }
  if (v.size() != 6) throw config::ConfigError({"--pose " + text + ": expected N,E,H,roll_deg,pitch_deg,yaw_deg"});
  if (!(v[2] > 0)) throw config::ConfigError({"--pose " + text + ": the height H must be above the ground (> 0 m)"});
  TruthState t;
  t.p_ned = Eigen::Vector3d(v[0], v[1], -v[2]);
  t.q_body_to_ned = QuatFromEuler321({Rad(v[5]), Rad(v[4]), Rad(v[3])});
  return t;
}

Image RenderOne(scenes::Renderer& renderer, const RunConfig& c, const TruthState& truth, FieldParity parity,
                TimeUs start_us) {
  const TimeUs exposure_us = static_cast<TimeUs>(c.rates.exposure_ms * 1000.0);
  TruthState at = truth;
  at.t_us = start_us + exposure_us / 2;
  return renderer.RenderField(CameraPoseOf(at, c.camera.geometry), parity, start_us, start_us + exposure_us);
}

}  // namespace

int RenderCommand(const RenderToolOptions& o) {
  if (!fs::exists(o.scene)) throw config::ConfigError({"--scene " + o.scene + ": no such file"});
  const std::string scenario = "seed: " + std::to_string(o.seed) + "\nscene: " + fs::absolute(o.scene).string() + "\n";
  const RunConfig c = LoadRunConfig(config::Document::Parse(scenario, "render --scene " + o.scene), "", o.sets);
  const TruthState truth = ParsePose(o.pose);
  if (o.out.empty() || fs::path(o.out).extension() != ".png") {
    throw config::ConfigError({"--out " + o.out + ": expected a .png file name"});
  }
  const auto backend = c.render_backend == "device" ? scenes::RenderBackend::kDevice : scenes::RenderBackend::kSoftware;
  const std::optional<scenes::CameraEffects> effects =
      o.radiance ? std::nullopt : std::optional<scenes::CameraEffects>(c.camera.effects);
  auto renderer = scenes::Renderer::Create(c.scene_params, c.camera.geometry, c.seed, backend, effects);

  const Image even = RenderOne(*renderer, c, truth, FieldParity::kEven, 0);
  cv::Mat out;
  if (o.frame) {
    const Image odd = RenderOne(*renderer, c, truth, FieldParity::kOdd, kFieldPeriodUs);
    out = cv::Mat(2 * even.height, even.width, CV_8UC1);
    for (int row = 0; row < even.height; ++row) {
      std::copy_n(&even.pixels[static_cast<size_t>(row) * even.stride], even.width, out.ptr<std::uint8_t>(2 * row));
      std::copy_n(&odd.pixels[static_cast<size_t>(row) * odd.stride], odd.width, out.ptr<std::uint8_t>(2 * row + 1));
    }
  } else {
    out = cv::Mat(even.height, even.width, CV_8UC1, const_cast<std::uint8_t*>(even.pixels.data()),
                  static_cast<size_t>(even.stride)).clone();
  }
  report::WriteImage(o.out, out);
  std::printf("%s: %dx%d %s, %s\n", o.out.c_str(), out.cols, out.rows, o.frame ? "frame (both fields)" : "even field",
              renderer->gl_renderer().c_str());
  return 0;
}

}  // namespace heli::app

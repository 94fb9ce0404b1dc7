#pragma once
// `heli-hil render`: one field or frame of a scene from a given pose, as the camera delivers it.
#include <cstdint>
#include <string>
#include <vector>

namespace heli::app {

struct RenderToolOptions {
  std::string scene;               ///< scene file (scenes/*.yaml)
  std::string pose;                ///< "N,E,H,roll_deg,pitch_deg,yaw_deg": CG north, east, height above ground [m]
  std::string out;                 ///< PNG to write
  bool frame{false};               ///< both fields interleaved into the full frame
  bool radiance{false};            ///< the renderer's radiance, before the CCD and frame grabber
  std::uint64_t seed{1};
  std::vector<std::string> sets;   ///< overrides as for `run` (camera.*, scene_params.*, render_backend)
};

/// Renders and writes the PNG; returns the exit code (2 on bad input).
int RenderCommand(const RenderToolOptions& options);

}  // namespace heli::app

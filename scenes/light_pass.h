#pragma once
// The scene's light over what the ground and object passes drew: cloud shadows drifting over
// the ground and the overall brightness changes, as one multiplicative pass through the view
// grid. Skipped when the sky is clear and the brightness steady.
#include <GLES3/gl3.h>

#include <array>
#include <vector>

#include "core/camera_model.h"
#include "core/signals.h"
#include "scenes/lighting.h"
#include "scenes/view_grid.h"

namespace heli::scenes {

class LightPass {
 public:
  LightPass(const LightingParams& lighting, std::uint64_t seed, const std::array<FieldIntrinsics, 2>& intrinsics,
            double near_m, double far_m);
  ~LightPass();
  LightPass(const LightPass&) = delete;
  LightPass& operator=(const LightPass&) = delete;

  /// Multiplies the bound framebuffer by the light at t_s seen from `pose`.
  void Draw(const CameraPose& pose, FieldParity parity, double t_s);

 private:
  LightingParams lighting_;
  ViewGrid grid_;
  std::vector<ViewGridVertex> vertices_;
  double cloud_tile_m_{1};
  bool has_clouds_{false};
  GLuint program_{0}, vertex_array_{0}, vertex_buffer_{0}, index_buffer_{0}, clouds_{0};
  GLsizei index_count_{0};
  GLint cloud_origin_loc_{-1}, factor_loc_{-1};
};

}  // namespace heli::scenes

#pragma once
// GLSL ES 3.00 of the ground pass. Ground points come in as north/east metres from a local
// origin under the camera (down = 0); the layers' texture coordinates are that origin's (in
// [0, 1), computed in double on the CPU) plus the local offset over the tile size, exactly
// LayerUv in ground_texture.h: s along east, t along north.

namespace heli::scenes {

/// Vertex stage: local ground point to clip space.
inline constexpr const char* kGroundVertexShader = R"(#version 300 es
layout(location = 0) in vec2 a_local_ne;
uniform mat4 u_clip_from_local;
out vec2 v_local_ne;
void main() {
  v_local_ne = a_local_ne;
  gl_Position = u_clip_from_local * vec4(a_local_ne, 0.0, 1.0);
}
)";

/// Fragment stage: albedo from the three layers (GroundAlbedo), lit as LitRadiance.
inline constexpr const char* kGroundFragmentShader = R"(#version 300 es
precision highp float;
in vec2 v_local_ne;
uniform sampler2D u_layer0;
uniform sampler2D u_layer1;
uniform sampler2D u_layer2;
uniform vec2 u_uv_origin[3];
uniform float u_inv_tile_m[3];
uniform float u_contrast[3];
uniform float u_mean_albedo;
uniform float u_brightness;
uniform float u_scene_contrast;
layout(location = 0) out vec4 o_radiance;
vec2 LayerUv(int i) { return u_uv_origin[i] + v_local_ne.yx * u_inv_tile_m[i]; }
void main() {
  float deviation = u_contrast[0] * (texture(u_layer0, LayerUv(0)).r - 0.5)
                  + u_contrast[1] * (texture(u_layer1, LayerUv(1)).r - 0.5)
                  + u_contrast[2] * (texture(u_layer2, LayerUv(2)).r - 0.5);
  float radiance = u_brightness * (u_mean_albedo + u_scene_contrast * deviation);
  o_radiance = vec4(clamp(radiance, 0.0, 1.0), 0.0, 0.0, 1.0);
}
)";

}  // namespace heli::scenes

#include "scenes/ground_shaders.h"

#include "scenes/ground_style.h"

namespace heli::scenes {

// One quad over the whole field: every fragment finds its own ground point (GroundPoint).
const char* const kGroundVertexShader = R"(#version 300 es
layout(location = 0) in vec2 a_ndc;
void main() { gl_Position = vec4(a_ndc, 0.0, 1.0); }
)";

namespace {

// Everything up to main(). FieldIntegrated: the two frame rows of a field line lie a quarter
// field line above and below its centre (window y runs down the image); the LOD bias takes
// the footprint from a full field pixel to a half-height one (at most one level sharper).
// GroundPoint: the pixel's ray through the lens (its undistorted normalized coordinates,
// precomputed per pixel in double: u_rays) turned to NED and met with the ground, in metres
// from the camera's nadir. Exact at every pixel, whatever the lens; false for the sky.
constexpr const char* kFragmentHead = R"(#version 300 es
precision highp float;
uniform highp sampler2D u_rays;
uniform mat3 u_r_cam_to_ned;
uniform float u_height_m;
uniform float u_far_m;
vec2 v_local_ne;  // this pixel's ground point, north/east from the nadir [m]: set by GroundPoint first
bool GroundPoint() {
  vec2 xy = texelFetch(u_rays, ivec2(gl_FragCoord.xy), 0).rg;
  vec3 d = u_r_cam_to_ned * vec3(xy, 1.0);
  if (d.z <= 0.0 || u_height_m <= 0.0 || u_height_m > u_far_m * d.z) return false;
  v_local_ne = (u_height_m / d.z) * d.xy;
  return true;
}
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
float FieldIntegrated(sampler2D layer, vec2 uv) {
  vec2 du = dFdx(uv);
  vec2 dv = dFdy(uv);
  float full = max(dot(du, du), dot(dv, dv));
  float half_row = max(dot(du, du), 0.25 * dot(dv, dv));
  float bias = 0.5 * log2(half_row / full);
  return 0.5 * (texture(layer, uv - 0.25 * dv, bias).r + texture(layer, uv + 0.25 * dv, bias).r);
}
)";

std::string LayerSample(int i, bool field_integrated) {
  const std::string sampler = "u_layer" + std::to_string(i), uv = "LayerUv(" + std::to_string(i) + ")";
  return field_integrated ? "FieldIntegrated(" + sampler + ", " + uv + ")" : "texture(" + sampler + ", " + uv + ").r";
}

// Both channels of a two-channel layer (the airfield's fine grass and asphalt), as LayerSample.
constexpr const char* kFieldIntegrated2 = R"(
vec2 FieldIntegrated2(sampler2D layer, vec2 uv) {
  vec2 du = dFdx(uv);
  vec2 dv = dFdy(uv);
  float full = max(dot(du, du), dot(dv, dv));
  float half_row = max(dot(du, du), 0.25 * dot(dv, dv));
  float bias = 0.5 * log2(half_row / full);
  return 0.5 * (texture(layer, uv - 0.25 * dv, bias).rg + texture(layer, uv + 0.25 * dv, bias).rg);
}
)";

std::string LayerSample2(int i, bool field_integrated) {
  const std::string sampler = "u_layer" + std::to_string(i), uv = "LayerUv(" + std::to_string(i) + ")";
  return field_integrated ? "FieldIntegrated2(" + sampler + ", " + uv + ")" : "texture(" + sampler + ", " + uv + ").rg";
}

}  // namespace

std::string GroundFragmentShader(const std::array<LayerSampling, kGroundLayerCount>& sampling) {
  std::string source = kFragmentHead;
  // Sky where the pixel's ray misses the ground: the clear colour shows.
  source += "void main() {\n  if (!GroundPoint()) discard;\n  float deviation = 0.0;\n";
  for (int i = 0; i < kGroundLayerCount; ++i) {
    if (sampling[i] == LayerSampling::kSkipped) continue;
    const bool field_integrated = sampling[i] == LayerSampling::kFieldIntegrated;
    source += "  deviation += u_contrast[" + std::to_string(i) + "] * (" + LayerSample(i, field_integrated) +
              " - 0.5);\n";
  }
  source += R"(  float radiance = u_brightness * (u_mean_albedo + u_scene_contrast * deviation);
  o_radiance = vec4(clamp(radiance, 0.0, 1.0), 0.0, 0.0, 1.0);
}
)";
  return source;
}

std::string GroundFragmentShader(GroundStyle style, const std::array<LayerSampling, kGroundLayerCount>& sampling) {
  // grass: today's program, character for character (its pixels must not change).
  if (style == GroundStyle::kGrass) return GroundFragmentShader(sampling);
  std::array<bool, kGroundLayerCount> field_integrated{};
  for (int i = 0; i < kGroundLayerCount; ++i) field_integrated[i] = sampling[i] == LayerSampling::kFieldIntegrated;
  const bool two_channel_fine = FineLayerCarriesExtra(style);
  std::string source = kFragmentHead + StyleFragmentDeclarations(style) + (two_channel_fine ? kFieldIntegrated2 : "");
  source += "void main() {\n  if (!GroundPoint()) discard;\n  float albedo = 0.0;\n  float glow = 0.0;\n";
  if (two_channel_fine) source += "  vec2 fine_and_extra = " + LayerSample2(0, field_integrated[0]) + ";\n";
  if (UsesLayers(style)) {
    source += "  float deviation = 0.0;\n";
    for (int i = 0; i < kGroundLayerCount; ++i) {
      const std::string n = std::to_string(i);
      const std::string sample = i == 0 && two_channel_fine ? "fine_and_extra.r" : LayerSample(i, field_integrated[i]);
      source += "  float layer" + n + " = " + sample + ";\n";
      source += "  deviation += u_contrast[" + n + "] * (layer" + n + " - 0.5);\n";
    }
  }
  source += StyleFragmentBody(style);
  source += R"(  float radiance = u_brightness * (u_mean_albedo + u_scene_contrast * (albedo - u_mean_albedo) + glow);
  o_radiance = vec4(clamp(radiance, 0.0, 1.0), 0.0, 0.0, 1.0);
}
)";
  return source;
}

}  // namespace heli::scenes

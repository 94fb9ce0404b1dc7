#include "scenes/field_shader.h"

#include "scenes/packed_layer.h"

namespace heli::scenes {

const char* const kFieldVertexShader = R"(#version 300 es
layout(location = 0) in vec2 a_ndc;
void main() { gl_Position = vec4(a_ndc, 0.0, 1.0); }
)";

namespace {

// Window (u + 0.5, v + 0.5) is field pixel (u, v), and window row v is glReadPixels row v:
// the read-back field is top row first with no flip.
constexpr const char* kHead = R"(#version 300 es
precision highp float;
precision highp int;  // the fragment stage's default is mediump: 16 bits would break the hashes
layout(location = 0) out vec4 o_field;
uniform vec4 u_intrinsics;   // fx, fy, cx, cy [px]
uniform vec3 u_radial;       // k1, k2, k3
uniform vec2 u_tangential;   // p1, p2
uniform vec3 u_inverse;      // b1..b3: the radial part's series inverse, r_u = r_d (1 + b1 r_d^2 + ...)
uniform vec2 u_field_size;   // width, height [px]
vec2 PixelUv() { return gl_FragCoord.xy - 0.5; }
// Undistorted normalized coordinates of this pixel: the series inverse of the radial part,
// then x = (x_d - tangential(x)) / radial(x) iterated (FieldPass::RayIterations: to 1e-3 px).
vec2 PixelRay() {
  vec2 xd = (PixelUv() - u_intrinsics.zw) / u_intrinsics.xy;
  float rd2 = dot(xd, xd);
  vec2 x = xd * (1.0 + rd2 * (u_inverse.x + rd2 * (u_inverse.y + rd2 * u_inverse.z)));
  for (int i = 0; i < RAY_ITERATIONS; ++i) {
    float r2 = dot(x, x);
    float radial = 1.0 + r2 * (u_radial.x + r2 * (u_radial.y + r2 * u_radial.z));
#ifdef TANGENTIAL
    vec2 t = vec2(2.0 * u_tangential.x * x.x * x.y + u_tangential.y * (r2 + 2.0 * x.x * x.x),
                  u_tangential.x * (r2 + 2.0 * x.y * x.y) + 2.0 * u_tangential.y * x.x * x.y);
    x = (xd - t) / radial;
#else
    x = xd / radial;
#endif
  }
  return x;
}
)";

constexpr const char* kSceneHead = R"(
uniform mat3 u_r_cam_to_ned;
uniform float u_height_m;
uniform float u_far_m;
vec2 v_local_ne;  // this pixel's ground point, north/east from the nadir [m]: set by GroundPoint first
// Whether the ray meets the ground nearer than u_far_m (along the optical axis). v_local_ne is
// set either way (at that distance when it does not), so that the ground's derivatives stay
// defined in a 2x2 quad across the horizon: the ground is shaded at every pixel, then chosen.
bool GroundPoint(vec2 ray) {
  vec3 d = u_r_cam_to_ned * vec3(ray, 1.0);
  bool ground = d.z > 0.0 && u_height_m > 0.0 && u_height_m <= u_far_m * d.z;
  v_local_ne = (ground ? u_height_m / d.z : u_far_m) * d.xy;
  return ground;
}
uniform vec2 u_uv_origin[3];
uniform float u_inv_tile_m[3];
uniform float u_contrast[3];
uniform float u_mean_albedo;
uniform float u_brightness;
uniform float u_scene_contrast;
uniform float u_sky_radiance;
vec2 LayerUv(int i) { return u_uv_origin[i] + v_local_ne.yx * u_inv_tile_m[i]; }
)";

// Light = ambient + (1 - ambient) (1 - shadow) on the ground, 1 in the sky; times the factor.
constexpr const char* kLight = R"(
uniform float u_light_factor;
uniform vec2 u_cloud_origin;
uniform float u_cloud_inv_tile_m;
uniform float u_ambient;
float Light(bool ground) {
#ifdef CLOUDS
  if (ground) {
    float shadow = Sample4(u_cloud_origin + v_local_ne.yx * u_cloud_inv_tile_m);
    return u_light_factor * (u_ambient + (1.0 - u_ambient) * (1.0 - shadow));
  }
#endif
  return u_light_factor;
}
)";

// ImageOccluderParams::Coverage, one term per occluder of the scene (OCCLUDERS of them; a
// loop over a uniform count costs llvmpipe ~2 ms a field even when it is 0). x: axis (0
// across, 1 down), y: 1 from the low side (left, top), z: the edge's depth [px], w: edge
// softness [px]; u_occluder_radiance: its radiance, and 0 coverage when inactive (< 0).
constexpr const char* kOccluders = R"(
#if OCCLUDERS > 0
uniform vec4 u_occluder[OCCLUDERS];
uniform float u_occluder_radiance[OCCLUDERS];
float OccluderCoverage(vec4 o, vec2 px) {
  float x = o.x < 0.5 ? px.x : px.y;
  float size = o.x < 0.5 ? u_field_size.x : u_field_size.y;
  float depth = o.y > 0.5 ? x + 0.5 : size - 0.5 - x;
  return o.w == 0.0 ? (depth < o.z ? 1.0 : 0.0) : 1.0 - smoothstep(0.0, 1.0, (depth - o.z) / o.w + 0.5);
}
#endif
float Occluded(float radiance) {
#if OCCLUDERS > 0
  vec2 px = PixelUv();
  for (int i = 0; i < OCCLUDERS; ++i) {
    float shade = u_occluder_radiance[i];
    float c = shade < 0.0 ? 0.0 : OccluderCoverage(u_occluder[i], px);
    radiance = mix(radiance, shade, c);
  }
#endif
  return radiance;
}
)";

// CameraEffects: the signal in DN at unit gain; shot noise Gaussian in electrons (fine above a
// few), read noise at the ADC. The Gaussian: the four bytes of a hash of the pixel and the
// field's key, summed (Irwin-Hall: mean 510, variance 4 (256^2 - 1) / 12 = 147.8^2) and scaled
// to unit variance; tails cut at 3.45 sigma. The table: GrayLevelLut's, in float (exact: see Expose).
constexpr const char* kSensor = R"(
uniform vec4 u_sensor;  // gain, gain^2 / electrons per DN, read noise variance [DN^2], vignetting share
uniform vec2 u_gray_levels;  // levels / 256, 255 / (levels - 1)
uniform uvec2 u_noise_key;
float PixelGaussian() {
  uvec2 p = uvec2(gl_FragCoord.xy);
  uint h = p.x * 0x8da6b343u + p.y * 0xd8163841u + u_noise_key.x;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  h ^= u_noise_key.y;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  float s = float(h & 255u) + float((h >> 8) & 255u) + float((h >> 16) & 255u) + float(h >> 24);
  return (s - 510.0) * (1.0 / 147.80054);
}
float Expose(float radiance, vec2 ray) {
  float cos2 = 1.0 / (1.0 + dot(ray, ray));
  float signal_dn = 255.0 * radiance * ((1.0 - u_sensor.w) + u_sensor.w * cos2 * cos2);
  float dn = u_sensor.x * signal_dn + sqrt(u_sensor.y * signal_dn + u_sensor.z) * PixelGaussian();
  float q = clamp(floor(dn + 0.5), 0.0, 255.0);
  // level = floor(q L / 256) is exact in float; the output 255 level / (L - 1) + 1/2 is either
  // a whole number (then the 1e-4 keeps rounding error from flooring it down) or at least
  // 1 / (2 (L - 1)) > 0.0019 from one.
  float level = floor(q * u_gray_levels.x);
  return floor(level * u_gray_levels.y + 0.5001) * (1.0 / 255.0);
}
)";

std::string SlotFunction(int slot, SlotSampling sampling, int taps, bool clamp) {
  const std::string n = std::to_string(slot);
  std::string s = "uniform highp sampler2D u_tex" + n + ";\nuniform vec2 u_size" + n + ";\nuniform float u_max_level" +
                  n + ";\nfloat Sample" + n + "(vec2 uv) {\n";
  const std::string repeat = clamp ? "false" : "true";
  if (sampling == SlotSampling::kMagnified) {
    s += "  return PackedMagnified(u_tex" + n + ", uv, u_size" + n + ", " + repeat + ", dFdx(uv), dFdy(uv), " +
         std::to_string(taps) + ");\n";
  } else {
    s += "  return PackedTrilinear(u_tex" + n + ", uv, u_size" + n + ", u_max_level" + n + ", " + repeat +
         ", dFdx(uv), dFdy(uv), " + std::to_string(taps) + ");\n";
  }
  return s + "}\n";
}

std::string Defines(const FieldShaderSpec& spec) {
  std::string s = "#define RAY_ITERATIONS " + std::to_string(spec.ray_iterations) + "\n#define OCCLUDERS " +
                  std::to_string(spec.occluders) + "\n";
  if (spec.tangential) s += "#define TANGENTIAL\n";
  if (spec.sampling[kSlotClouds] != SlotSampling::kUnused) s += "#define CLOUDS\n";
  return s;
}

// The ground's radiance at the pixel's ground point (GroundPoint first): the style's albedo lit.
std::string GroundRadiance(const FieldShaderSpec& spec) {
  std::string s = "float GroundRadiance() {\n  float albedo = 0.0;\n  float glow = 0.0;\n";
  if (UsesLayers(spec.style)) {
    s += "  float deviation = 0.0;\n";
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i);
      const bool used = spec.sampling[static_cast<size_t>(i)] != SlotSampling::kUnused;
      s += "  float layer" + n + " = " + (used ? "Sample" + n + "(LayerUv(" + n + "))" : std::string("0.5")) + ";\n";
      if (used) s += "  deviation += u_contrast[" + n + "] * (layer" + n + " - 0.5);\n";
    }
  }
  if (FineLayerCarriesExtra(spec.style)) s += "  float extra = Sample3(LayerUv(0));\n";
  s += StyleFragmentBody(spec.style);
  s += "  return clamp(u_brightness * (u_mean_albedo + u_scene_contrast * (albedo - u_mean_albedo) + glow), 0.0, 1.0);\n}\n";
  return s;
}

constexpr const char* kSceneMain = R"(
uniform highp sampler2D u_objects;
float SceneRadiance(vec2 ray) {
  bool ground = GroundPoint(ray);
  float ground_radiance = GroundRadiance();  // outside any branch: its derivatives need the whole quad
  float radiance = ground ? ground_radiance : u_sky_radiance;
#ifdef OBJECTS
  vec2 objects = texelFetch(u_objects, ivec2(gl_FragCoord.xy), 0).rg;
  radiance = objects.r + objects.g * radiance;
#endif
  return radiance * Light(ground);
}
)";

}  // namespace

std::string FieldFragmentShader(const FieldShaderSpec& spec) {
  std::string s = kHead;
  s.insert(s.find('\n') + 1, Defines(spec) + (spec.objects ? "#define OBJECTS\n" : ""));
  s += kSensor;
  if (spec.output == FieldOutput::kExposeTexture) {
    s += "uniform highp sampler2D u_radiance;\nvoid main() {\n"
         "  float radiance = texelFetch(u_radiance, ivec2(gl_FragCoord.xy), 0).r;\n"
         "  o_field = vec4(Expose(radiance, PixelRay()), 0.0, 0.0, 1.0);\n}\n";
    return s;
  }
  s += kLayerSamplingGlsl;
  s += kSceneHead;
  for (int i = 0; i < kSlotCount; ++i) {
    const auto slot = static_cast<size_t>(i);
    if (spec.sampling[slot] == SlotSampling::kUnused) continue;
    s += SlotFunction(i, spec.sampling[slot], spec.taps[slot], spec.clamp[slot]);
  }
  s += StyleFragmentDeclarations(spec.style);
  s += GroundRadiance(spec);
  s += kLight;
  s += kSceneMain;
  s += kOccluders;
  s += "void main() {\n  vec2 ray = PixelRay();\n  float radiance = Occluded(SceneRadiance(ray));\n";
  s += spec.output == FieldOutput::kExposed ? "  o_field = vec4(Expose(radiance, ray), 0.0, 0.0, 1.0);\n}\n"
                                            : "  o_field = vec4(radiance, 0.0, 0.0, 1.0);\n}\n";
  return s;
}

}  // namespace heli::scenes

#include "scenes/field_pass.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/rng.h"
#include "scenes/gl_util.h"
#include "scenes/lighting.h"
#include "scenes/renderer.h"

namespace heli::scenes {
namespace {

constexpr GLint kObjectsUnit = kSlotCount;
constexpr GLint kRadianceUnit = kSlotCount + 1;
// Below this level of detail everywhere a slot is magnified: the margin covers the footprint
// between the points the CPU looks at.
constexpr double kMagnifiedLod = -0.25;
constexpr double kRayTolerancePx = 1e-3;
constexpr int kMaxRayIterations = 30;

double Fraction(double x) { return x - std::floor(x); }

// The radial part's series inverse r_u = r_d (1 + b1 r_d^2 + b2 r_d^4 + b3 r_d^6).
Eigen::Vector3d SeriesInverse(const LensDistortion& d) {
  return {-d.k1, 3 * d.k1 * d.k1 - d.k2, -12 * d.k1 * d.k1 * d.k1 + 8 * d.k1 * d.k2 - d.k3};
}

// The program's inversion of the lens (field_shader.cpp, PixelRay), in double.
Eigen::Vector2d IteratedUndistort(const LensDistortion& d, const Eigen::Vector2d& xd, int iterations) {
  const Eigen::Vector3d b = SeriesInverse(d);
  const double rd2 = xd.squaredNorm();
  Eigen::Vector2d x = xd * (1 + rd2 * (b.x() + rd2 * (b.y() + rd2 * b.z())));
  for (int i = 0; i < iterations; ++i) {
    const double r2 = x.squaredNorm();
    const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const Eigen::Vector2d t(2 * d.p1 * x.x() * x.y() + d.p2 * (r2 + 2 * x.x() * x.x()),
                            d.p1 * (r2 + 2 * x.y() * x.y()) + 2 * d.p2 * x.x() * x.y());
    x = (xd - t) / radial;
  }
  return x;
}

// The fewest iterations that bring every pixel's ray (on a 17 x 17 grid over the field, its
// border included, where the distortion is largest) to within kRayTolerancePx of the exact
// inverse; RenderError when the lens cannot be inverted so.
int RayIterations(const FieldIntrinsics& k) {
  if (k.distortion.IsZero()) return 0;
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i <= 16; ++i) {
    for (int j = 0; j <= 16; ++j) pixels.emplace_back(i / 16.0 * (k.width_px - 1), j / 16.0 * (k.height_px - 1));
  }
  for (int n = 0; n <= kMaxRayIterations; ++n) {
    double worst = 0;
    for (const Eigen::Vector2d& uv : pixels) {
      const Eigen::Vector2d xd((uv.x() - k.cx_px) / k.fx_px, (uv.y() - k.cy_px) / k.fy_px);
      const Eigen::Vector2d error = IteratedUndistort(k.distortion, xd, n) - k.Ray(uv).head<2>();
      worst = std::max(worst, std::max(std::abs(error.x()) * k.fx_px, std::abs(error.y()) * k.fy_px));
    }
    if (worst < kRayTolerancePx) return n;
  }
  throw RenderError("camera.geometry: the lens distortion (k1, k2, k3, p1, p2) cannot be inverted to " +
                        std::to_string(kRayTolerancePx) + " px in " + std::to_string(kMaxRayIterations) +
                        " fixed-point iterations over the field: too strong for this camera",
                    false);
}

std::uint32_t ProgramKey(FieldOutput output, bool objects, std::uint32_t magnified) {
  return (magnified << 3) | (objects ? 4u : 0u) | static_cast<std::uint32_t>(output);
}

}  // namespace

FieldPass::FieldPass(const SceneParams& scene, const GroundTextures& textures, std::uint64_t seed,
                     const std::array<FieldIntrinsics, 2>& intrinsics_by_parity,
                     const std::optional<CameraEffects>& effects, bool objects, bool magnified_variants)
    : scene_(scene),
      intrinsics_(intrinsics_by_parity),
      effects_(effects),
      magnified_variants_(magnified_variants),
      noise_base_(Rng::ForStream(seed, "scenes.camera.noise").Bits()),
      style_uniforms_(scene.ground, textures) {
  const GroundParams& g = scene.ground;
  const GroundStyle style = StyleOf(g);
  spec_.style = style;
  spec_.objects = objects;
  spec_.ray_iterations = std::max(RayIterations(intrinsics_[0]), RayIterations(intrinsics_[1]));
  for (const FieldIntrinsics& k : intrinsics_) spec_.tangential |= k.distortion.p1 != 0 || k.distortion.p2 != 0;
  spec_.occluders = static_cast<int>(scene.image_occluders.size());
  const auto use = [&](int slot, const cv::Mat1b& texels, double texel_m, int taps, LayerWrap wrap, bool mipmapped) {
    const auto i = static_cast<size_t>(slot);
    slots_[i].layer = std::make_unique<PackedLayer>(texels, wrap, mipmapped);
    slots_[i].texel_m = texel_m;
    spec_.sampling[i] = SlotSampling::kFiltered;
    spec_.taps[i] = taps;
    spec_.clamp[i] = wrap == LayerWrap::kClamp;
  };
  const std::array<GroundLayerParams, kGroundLayerCount> layers = LayersOf(g);
  if (UsesLayers(style)) {
    const bool baked = BakesCoarseLayers(style);
    for (int i = 0; i < kGroundLayerCount; ++i) {
      const GroundLayerParams& layer = layers[static_cast<size_t>(i)];
      contrast_[static_cast<size_t>(i)] = static_cast<float>(layer.contrast);
      // Baked: mid and large go in together below. Unbaked (the sea) every layer is sampled:
      // its body reads each.
      if (baked && i > 0) continue;
      if (baked && layer.contrast == 0.0) continue;  // the fine layer adds nothing
      use(i, textures.layers[static_cast<size_t>(i)], layer.tile_m / layer.texture_px, layer.anisotropic_taps,
          LayerWrap::kRepeat, true);
    }
    if (baked) {
      contrast_[1] = static_cast<float>(g.mid.contrast + g.large.contrast);
      contrast_[2] = 0.0f;
      const cv::Mat1b coarse = BakeCoarseLayers(g, textures);
      if (!coarse.empty()) {
        use(kSlotMid, coarse, g.mid.tile_m / g.mid.texture_px, g.mid.anisotropic_taps, LayerWrap::kRepeat, true);
      } else {
        spec_.sampling[kSlotMid] = SlotSampling::kUnused;
        slots_[kSlotMid].layer.reset();
      }
    }
  }
  if (style == GroundStyle::kAirfield) {
    use(kSlotExtra, textures.extra, g.fine.tile_m / g.fine.texture_px, g.fine.anisotropic_taps, LayerWrap::kRepeat,
        true);
  }
  if (style == GroundStyle::kImage) {
    use(kSlotExtra, textures.extra, g.image.metres_per_pixel, 1, LayerWrap::kClamp, true);
  }
  // Clouds are magnified at every working height (a texel is tens of metres): no mip chain.
  const cv::Mat1b clouds = MakeCloudShadowTexture(scene.lighting.clouds, seed, &cloud_tile_m_);
  if (!clouds.empty()) use(kSlotClouds, clouds, cloud_tile_m_ / clouds.cols, 1, LayerWrap::kRepeat, false);
  constexpr std::array<GLfloat, 8> kQuad = {-1, -1, 1, -1, -1, 1, 1, 1};
  glGenVertexArrays(1, &vertex_array_);
  glBindVertexArray(vertex_array_);
  glGenBuffers(1, &vertex_buffer_);
  glBindBuffer(GL_ARRAY_BUFFER, vertex_buffer_);
  glBufferData(GL_ARRAY_BUFFER, sizeof(kQuad), kQuad.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
  // The usual program now, so that a broken one fails at set-up, not in the first field.
  FieldShaderSpec first = spec_;
  first.output = effects_ ? FieldOutput::kExposed : FieldOutput::kRadiance;
  Program(first);
  ThrowIfGlError("setting up the field pass");
}

FieldPass::~FieldPass() {
  for (const auto& [key, program] : programs_) glDeleteProgram(program);
  glDeleteBuffers(1, &vertex_buffer_);
  glDeleteVertexArrays(1, &vertex_array_);
}

GLuint FieldPass::Program(const FieldShaderSpec& spec) {
  std::uint32_t magnified = 0;
  for (int i = 0; i < kSlotCount; ++i) {
    if (spec.sampling[static_cast<size_t>(i)] == SlotSampling::kMagnified) magnified |= 1u << i;
  }
  const std::uint32_t key = ProgramKey(spec.output, spec.objects, magnified);
  const auto found = programs_.find(key);
  if (found != programs_.end()) return found->second;
  const GLuint program = BuildProgram(kFieldVertexShader, FieldFragmentShader(spec).c_str());
  programs_.emplace(key, program);
  glUseProgram(program);
  if (spec.output != FieldOutput::kExposeTexture) style_uniforms_.SetConstant(program);
  return program;
}

std::optional<std::vector<FieldPass::Footprint>> FieldPass::Footprints(const CameraPose& pose,
                                                                       FieldParity parity) const {
  const FieldIntrinsics& k = intrinsics_[static_cast<size_t>(parity)];
  const Eigen::Matrix3d r = pose.q_cam_to_ned.normalized().toRotationMatrix();
  const double height = -pose.p_cam_ned.z();
  const auto ground = [&](double u, double v) -> std::optional<Eigen::Vector2d> {
    const Eigen::Vector3d d = r * k.Ray(Eigen::Vector2d(u, v));
    if (d.z() <= 0 || height <= 0 || height > scene_.far_m * d.z()) return std::nullopt;
    return Eigen::Vector2d((height / d.z()) * d.head<2>());
  };
  std::vector<Footprint> footprints;
  for (int i = 0; i <= 4; ++i) {
    for (int j = 0; j <= 4; ++j) {
      const double u = i / 4.0 * (k.width_px - 2), v = j / 4.0 * (k.height_px - 2);
      const auto p = ground(u, v), pu = ground(u + 1, v), pv = ground(u, v + 1);
      if (!p || !pu || !pv) return std::nullopt;
      footprints.push_back({*pu - *p, *pv - *p});
    }
  }
  return footprints;
}

bool FieldPass::Magnified(int slot, const std::vector<Footprint>& footprints) const {
  const double texel_m = slots_[static_cast<size_t>(slot)].texel_m;
  const int taps = spec_.taps[static_cast<size_t>(slot)];
  return std::all_of(footprints.begin(), footprints.end(), [&](const Footprint& f) {
    const Eigen::Vector2d du = f.du_m / texel_m, dv = f.dv_m / texel_m;
    return PackedLevelOfDetail(du.x(), du.y(), dv.x(), dv.y(), taps) < kMagnifiedLod;
  });
}

void FieldPass::Draw(const FieldDraw& draw, const std::vector<PixelRect>& rects) {
  FieldShaderSpec spec = spec_;
  spec.output = draw.output;
  spec.objects = spec_.objects && draw.objects != 0;
  last_magnified_ = 0;
  const auto footprints = magnified_variants_ && draw.output != FieldOutput::kExposeTexture
                              ? Footprints(draw.pose, draw.parity)
                              : std::nullopt;
  for (int i = 0; footprints && i < kSlotCount; ++i) {
    const auto slot = static_cast<size_t>(i);
    if (spec.sampling[slot] == SlotSampling::kFiltered && Magnified(i, *footprints)) {
      spec.sampling[slot] = SlotSampling::kMagnified;
      last_magnified_ |= 1u << i;
    }
  }
  const GLuint program = Program(spec);
  glUseProgram(program);
  SetUniforms(program, draw);
  for (int i = 0; i < kSlotCount; ++i) {
    glActiveTexture(GL_TEXTURE0 + static_cast<GLenum>(i));
    glBindTexture(GL_TEXTURE_2D, slots_[static_cast<size_t>(i)].layer ? slots_[static_cast<size_t>(i)].layer->texture() : 0);
  }
  glActiveTexture(GL_TEXTURE0 + kObjectsUnit);
  glBindTexture(GL_TEXTURE_2D, draw.objects);
  glActiveTexture(GL_TEXTURE0 + kRadianceUnit);
  glBindTexture(GL_TEXTURE_2D, draw.radiance);
  glActiveTexture(GL_TEXTURE0);
  glBindVertexArray(vertex_array_);
  // The same quad each time, cut by the scissor: every pixel's fragment (and its 2 x 2 quad's
  // derivatives) is computed as in a whole draw; only which are written changes.
  glEnable(GL_SCISSOR_TEST);
  for (const PixelRect& r : rects) {
    glScissor(r.x, r.y, r.width, r.height);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  }
  glDisable(GL_SCISSOR_TEST);
  glBindVertexArray(0);
}

void FieldPass::SetUniforms(GLuint program, const FieldDraw& draw) const {
  const auto loc = [program](const std::string& name) { return glGetUniformLocation(program, name.c_str()); };
  const auto f = [](double x) { return static_cast<GLfloat>(x); };
  const FieldIntrinsics& k = intrinsics_[static_cast<size_t>(draw.parity)];
  glUniform4f(loc("u_intrinsics"), f(k.fx_px), f(k.fy_px), f(k.cx_px), f(k.cy_px));
  glUniform3f(loc("u_radial"), f(k.distortion.k1), f(k.distortion.k2), f(k.distortion.k3));
  glUniform2f(loc("u_tangential"), f(k.distortion.p1), f(k.distortion.p2));
  const Eigen::Vector3d inverse = SeriesInverse(k.distortion);
  glUniform3f(loc("u_inverse"), f(inverse.x()), f(inverse.y()), f(inverse.z()));
  glUniform2f(loc("u_field_size"), f(k.width_px), f(k.height_px));
  if (effects_) {
    const CameraEffects& e = *effects_;
    const double gain = e.gain * draw.gain_factor;
    glUniform4f(loc("u_sensor"), f(gain), f(gain * gain / (e.full_well_electrons / 255.0)),
                f(e.read_noise_dn * e.read_noise_dn), f(e.vignetting));
    glUniform2f(loc("u_gray_levels"), f(e.gray_levels / 256.0), f(255.0 / (e.gray_levels - 1)));
    const std::uint64_t key = SplitMix64(noise_base_ ^ SplitMix64(static_cast<std::uint64_t>(draw.exposure_start_us)));
    glUniform2ui(loc("u_noise_key"), static_cast<GLuint>(key), static_cast<GLuint>(key >> 32));
  }
  glUniform1i(loc("u_radiance"), kRadianceUnit);
  if (draw.output == FieldOutput::kExposeTexture) return;
  const double t_s = SecondsFromUs(draw.t_us);
  const CameraPose& pose = draw.pose;
  // Ground points relative to the camera's nadir keep float precision however far the camera
  // is from the scenario's origin; the layers stay put because their uv origins move with it.
  const Eigen::Vector3d origin_ned(pose.p_cam_ned.x(), pose.p_cam_ned.y(), 0.0);
  const std::array<GroundLayerParams, kGroundLayerCount> layers = LayersOf(scene_.ground);
  std::array<GLfloat, 2 * kGroundLayerCount> uv_origin{};
  std::array<GLfloat, kGroundLayerCount> inv_tile{};
  for (int i = 0; i < kGroundLayerCount; ++i) {
    const auto n = static_cast<size_t>(i);
    // The baked slot tiles with the large layer; a layer drifts only on the sea.
    const double tile_m = i == kSlotMid && BakesCoarseLayers(spec_.style) ? layers[2].tile_m : layers[n].tile_m;
    const Eigen::Vector2d uv = LayerUv(origin_ned.head<2>() - LayerDriftNe(scene_.ground, i, t_s), tile_m);
    uv_origin[2 * n] = f(Fraction(uv.x()));
    uv_origin[2 * n + 1] = f(Fraction(uv.y()));
    inv_tile[n] = f(1.0 / tile_m);
  }
  glUniform2fv(loc("u_uv_origin"), kGroundLayerCount, uv_origin.data());
  glUniform1fv(loc("u_inv_tile_m"), kGroundLayerCount, inv_tile.data());
  glUniform1fv(loc("u_contrast"), kGroundLayerCount, contrast_.data());
  glUniform1f(loc("u_mean_albedo"), f(scene_.ground.mean_albedo));
  glUniform1f(loc("u_brightness"), f(scene_.brightness));
  glUniform1f(loc("u_scene_contrast"), f(scene_.contrast));
  glUniform1f(loc("u_sky_radiance"), f(scene_.sky_radiance));
  glUniform1f(loc("u_far_m"), f(scene_.far_m));
  const Eigen::Matrix3f r_cam_to_ned = pose.q_cam_to_ned.normalized().toRotationMatrix().cast<float>();
  glUniformMatrix3fv(loc("u_r_cam_to_ned"), 1, GL_FALSE, r_cam_to_ned.data());
  glUniform1f(loc("u_height_m"), f(-pose.p_cam_ned.z()));
  for (int i = 0; i < kSlotCount; ++i) {
    const PackedLayer* layer = slots_[static_cast<size_t>(i)].layer.get();
    if (layer == nullptr) continue;
    const std::string n = std::to_string(i);
    glUniform1i(loc("u_tex" + n), i);
    glUniform2f(loc("u_size" + n), f(layer->width_px()), f(layer->height_px()));
    glUniform1f(loc("u_max_level" + n), f(layer->levels() - 1));
  }
  glUniform1i(loc("u_objects"), kObjectsUnit);
  style_uniforms_.SetDraw(program, origin_ned);
  // Light: the cloud pattern drifts (the shadow at p at t is the tile's at p - v t).
  const LightingParams& light = scene_.lighting;
  const Eigen::Vector2d cloud_uv = LayerUv(origin_ned.head<2>() - light.clouds.velocity_ne_mps * t_s, cloud_tile_m_);
  glUniform1f(loc("u_light_factor"), f(light.BrightnessFactorAt(t_s)));
  glUniform2f(loc("u_cloud_origin"), f(Fraction(cloud_uv.x())), f(Fraction(cloud_uv.y())));
  glUniform1f(loc("u_cloud_inv_tile_m"), f(1.0 / cloud_tile_m_));
  glUniform1f(loc("u_ambient"), f(light.ambient_fraction));
  SetOccluders(program, t_s, k);
}

void FieldPass::SetOccluders(GLuint program, double t_s, const FieldIntrinsics& k) const {
  const size_t count = scene_.image_occluders.size();
  if (count == 0) return;
  std::vector<GLfloat> params(4 * count), radiance(count, -1.0f);  // < 0: inactive
  for (size_t n = 0; n < count; ++n) {
    const ImageOccluderParams& o = scene_.image_occluders[n];
    const double fraction = o.FractionAt(t_s);
    if (fraction == 0.0) continue;
    const bool across = o.side == "left" || o.side == "right";
    params[4 * n] = across ? 0.0f : 1.0f;
    params[4 * n + 1] = o.side == "left" || o.side == "top" ? 1.0f : 0.0f;
    params[4 * n + 2] = static_cast<GLfloat>(fraction * (across ? k.width_px : k.height_px));
    params[4 * n + 3] = static_cast<GLfloat>(o.edge_softness_px);
    radiance[n] = static_cast<GLfloat>(o.radiance);
  }
  glUniform4fv(glGetUniformLocation(program, "u_occluder"), static_cast<GLsizei>(count), params.data());
  glUniform1fv(glGetUniformLocation(program, "u_occluder_radiance"), static_cast<GLsizei>(count), radiance.data());
}

}  // namespace heli::scenes

#include "scenes/ground_style.h"

#include <array>
#include <cmath>

#include "core/check.h"
#include "core/rotation.h"

namespace heli::scenes {
namespace {

constexpr std::array<const char*, 5> kNames = {"grass", "airfield", "sea", "urban", "image"};

double Fraction(double x) { return x - std::floor(x); }

// Unit vectors of a heading in north/east: along it and to its right.
Eigen::Vector2d Along(double heading_deg) { return {std::cos(Rad(heading_deg)), std::sin(Rad(heading_deg))}; }
Eigen::Vector2d RightOf(double heading_deg) { return {-std::sin(Rad(heading_deg)), std::cos(Rad(heading_deg))}; }

// GL wants column-major 2x2: rows of `m` are the frame's axes in local north/east.
void SetMat2(GLint loc, const Eigen::Matrix2d& m) {
  const Eigen::Matrix2f f = m.cast<float>();  // Eigen is column-major, as GL
  glUniformMatrix2fv(loc, 1, GL_FALSE, f.data());
}

Eigen::Matrix2d FrameFromLocal(double heading_deg) {
  Eigen::Matrix2d m;
  m.row(0) = Along(heading_deg).transpose();
  m.row(1) = RightOf(heading_deg).transpose();
  return m;
}

// Pieces shared by the analytic styles. Cover: the share of a pixel footprint of width w
// centred at x inside [a, b], written so that it is exactly 1 well inside (no cancellation of
// large coordinates). Dashes: the share covered by dashes [0, l) repeating every p, the exact
// box-filter integral, so far-away dashes average instead of aliasing.
constexpr const char* kAnalyticHelpers = R"(
precision highp int;  // the fragment stage's default is mediump: 16 bits would break the hash
float Cover(float x, float w, float a, float b) {
  return clamp(min(0.5, (b - x) / w) + min(0.5, (x - a) / w), 0.0, 1.0);
}
float DashIntegral(float x, float l, float p) { return floor(x / p) * l + min(x - p * floor(x / p), l); }
float Dashes(float x, float w, float l, float p) {
  x -= p * floor(x / p);
  return clamp((DashIntegral(x + 0.5 * w, l, p) - DashIntegral(x - 0.5 * w, l, p)) / w, 0.0, 1.0);
}
uniform vec2 u_style_origin;
uniform mat2 u_style_from_local;
vec2 FootprintInStyle() {
  return max(abs(u_style_from_local * dFdx(v_local_ne)) + abs(u_style_from_local * dFdy(v_local_ne)), vec2(1e-7));
}
)";

constexpr const char* kAirfieldDeclarations = R"(
uniform float u_extra_contrast;
uniform vec3 u_runway;       // length, half width, side stripe width [m]
uniform vec2 u_paint;        // paved albedo, marking albedo
uniform vec4 u_threshold;    // setback, stripe length, stripe width [m], stripes per side
uniform vec4 u_centreline;   // start, stripe, gap, half width [m]
uniform vec4 u_aiming;       // distance, length, width, half spacing [m]
uniform vec4 u_taxiway;      // offset, half width, line width [m], marking albedo
)";

// Runway axes: s along from the threshold, c across to the right.
constexpr const char* kAirfieldBody = R"(
  vec2 r = u_style_origin + u_style_from_local * v_local_ne;
  vec2 w = FootprintInStyle();
  float s = r.x, c = r.y, ac = abs(c);
  float from_end = min(s, u_runway.x - s);  // from the nearer threshold: both ends marked alike
  float along = Cover(s, w.x, 0.0, u_runway.x);
  float runway = along * Cover(c, w.y, -u_runway.y, u_runway.y);
  float ct = c - u_taxiway.x;
  float taxiway = along * Cover(ct, w.y, -u_taxiway.y, u_taxiway.y);
  float white = along * Cover(ac, w.y, u_runway.y - u_runway.z, u_runway.y);
  float d = ac - u_threshold.z;  // from the inner edge of the first stripe (double centre space)
  white = max(white, Cover(from_end, w.x, u_threshold.x, u_threshold.x + u_threshold.y) *
                     Dashes(d, w.y, u_threshold.z, 2.0 * u_threshold.z) *
                     Cover(d, w.y, 0.0, (2.0 * u_threshold.w - 1.0) * u_threshold.z));
  white = max(white, Cover(from_end, w.x, u_aiming.x, u_aiming.x + u_aiming.y) *
                     Cover(ac, w.y, u_aiming.w, u_aiming.w + u_aiming.z));
  white = max(white, Cover(c, w.y, -u_centreline.w, u_centreline.w) *
                     Cover(s, w.x, u_centreline.x, u_runway.x - u_centreline.x) *
                     Dashes(s - u_centreline.x, w.x, u_centreline.y, u_centreline.y + u_centreline.z));
  float act = abs(ct), line = u_taxiway.z;
  float yellow = taxiway * min(1.0, Cover(ct, w.y, -0.5 * line, 0.5 * line) +
                                    Cover(act, w.y, u_taxiway.y - line, u_taxiway.y) +
                                    Cover(act, w.y, u_taxiway.y - 3.0 * line, u_taxiway.y - 2.0 * line));
  float asphalt = u_extra_contrast * (extra - 0.5);
  albedo = mix(u_mean_albedo + deviation, u_paint.x + asphalt, max(runway, taxiway));
  albedo = mix(albedo, u_paint.y + 0.5 * asphalt, white);  // worn paint: some texture shows
  albedo = mix(albedo, u_taxiway.w + 0.5 * asphalt, yellow);
)";

constexpr const char* kSeaDeclarations = R"(
uniform vec3 u_whitecap;  // threshold, band, albedo
uniform vec3 u_glint;     // threshold, band, radiance
)";

constexpr const char* kSeaBody = R"(
  float foam = smoothstep(u_whitecap.x, u_whitecap.x + u_whitecap.y, 0.5 * (layer1 + layer2));
  albedo = mix(u_mean_albedo + deviation, u_whitecap.z, foam);
  // Ripples mirror the sun where they crest on a crest of the wind sea: the mid layer breaks
  // up the fine layer's repeat, and each glint moves with both.
  glow = u_glint.z * smoothstep(u_glint.x, u_glint.x + u_glint.y, layer0 + layer1 - 0.5) * (1.0 - foam);
)";

// Grid axes: x along the grid heading, y to its right, relative to the grid base (the
// corner of the base block: integer street indices u_grid_base). Street k's centre lies at
// k * pitch plus a seeded jitter of its absolute index; a block is split into 2x2 buildings.
constexpr const char* kUrbanDeclarations = R"(
uniform ivec2 u_grid_base;
uniform vec2 u_pitch;        // street spacing along x, y [m]
uniform vec2 u_dash_phase;   // grid base position modulo the dash period, along x, y [m]
uniform uint u_seed;
uniform float u_jitter;      // [m]
uniform vec4 u_street;       // half street, half carriageway, kerb width, half lane line [m]
uniform vec2 u_dash;         // dash length, period [m]
uniform vec3 u_split;        // split min, split range, parapet width [m]
uniform vec4 u_roof;         // roof albedo min, max, parapet albedo, sidewalk albedo
uniform vec3 u_paint;        // asphalt, kerb, marking albedo
float Hash(int a, int b, uint salt) {
  uint h = uint(a) * 0x9e3779b1u + uint(b) * 0x85ebca77u + (salt ^ u_seed) * 0xc2b2ae3du;
  h ^= h >> 16; h *= 0x7feb352du; h ^= h >> 15; h *= 0x846ca68bu; h ^= h >> 16;
  return float(h >> 8) * (1.0 / 16777216.0);
}
float Street(int k, int base, float pitch, uint axis) {
  return float(k) * pitch + u_jitter * (2.0 * Hash(base + k, 0, axis) - 1.0);
}
// The block around x along one axis: its index relative to the base, and its streets' centres.
void Block(float x, int base, float pitch, uint axis, out int b, out float lo, out float hi) {
  int i = int(floor(x / pitch));
  float s0 = Street(i - 1, base, pitch, axis), s1 = Street(i, base, pitch, axis);
  float s2 = Street(i + 1, base, pitch, axis), s3 = Street(i + 2, base, pitch, axis);
  bool left = x < s1, right = x >= s2;
  b = left ? i - 1 : (right ? i + 1 : i);
  lo = left ? s0 : (right ? s2 : s1);
  hi = left ? s1 : (right ? s3 : s2);
}
)";

constexpr const char* kUrbanBody = R"(
  vec2 p = u_style_origin + u_style_from_local * v_local_ne;
  vec2 w = FootprintInStyle();
  int bx, by;
  float lox, hix, loy, hiy;
  Block(p.x, u_grid_base.x, u_pitch.x, 1u, bx, lox, hix);
  Block(p.y, u_grid_base.y, u_pitch.y, 2u, by, loy, hiy);
  int gx = u_grid_base.x + bx, gy = u_grid_base.y + by;
  float dx = min(p.x - lox, hix - p.x), dy = min(p.y - loy, hiy - p.y);
  float sx = mix(lox, hix, u_split.x + u_split.y * Hash(gx, gy, 3u));
  float sy = mix(loy, hiy, u_split.x + u_split.y * Hash(gx, gy, 4u));
  float tx = clamp((p.x - sx) / w.x + 0.5, 0.0, 1.0), ty = clamp((p.y - sy) / w.y + 0.5, 0.0, 1.0);
  float g0 = mix(Hash(2 * gx, 2 * gy, 5u), Hash(2 * gx + 1, 2 * gy, 5u), tx);
  float g1 = mix(Hash(2 * gx, 2 * gy + 1, 5u), Hash(2 * gx + 1, 2 * gy + 1, 5u), tx);
  float roof = mix(u_roof.x, u_roof.y, mix(g0, g1, ty));
  float h = u_street.x, c = u_street.y, k = u_street.z, lw = u_street.w, pw = u_split.z;
  float parapet = max(max(Cover(dx, w.x, h, h + pw), Cover(dy, w.y, h, h + pw)),
                      max(Cover(p.x, w.x, sx - 0.5 * pw, sx + 0.5 * pw), Cover(p.y, w.y, sy - 0.5 * pw, sy + 0.5 * pw)));
  float road_x = Cover(dx, w.x, -c, c), road_y = Cover(dy, w.y, -c, c);
  float street = 1.0 - (1.0 - Cover(dx, w.x, -h, h)) * (1.0 - Cover(dy, w.y, -h, h));
  float kerb = max(Cover(dx, w.x, c, c + k) * (1.0 - road_y), Cover(dy, w.y, c, c + k) * (1.0 - road_x));
  float lane = max(Cover(dx, w.x, -lw, lw) * Dashes(p.y + u_dash_phase.y, w.y, u_dash.x, u_dash.y) * (1.0 - road_y),
                   Cover(dy, w.y, -lw, lw) * Dashes(p.x + u_dash_phase.x, w.x, u_dash.x, u_dash.y) * (1.0 - road_x));
  albedo = mix(roof, u_roof.z, parapet);
  albedo = mix(albedo, u_roof.w, street);
  albedo = mix(albedo, u_paint.y, kerb);
  albedo = mix(albedo, u_paint.x, 1.0 - (1.0 - road_x) * (1.0 - road_y));
  albedo = mix(albedo, u_paint.z, lane) + deviation;
)";

// Image uv: s along the columns, t down the rows, 0..1 over the image's outer pixel edges.
constexpr const char* kImageDeclarations = R"(
uniform float u_fill_albedo;
)";

constexpr const char* kImageBody = R"(
  vec2 uv = u_style_origin + u_style_from_local * v_local_ne;
  vec2 w = FootprintInStyle();
  float inside = Cover(uv.x, w.x, 0.0, 1.0) * Cover(uv.y, w.y, 0.0, 1.0);
  albedo = mix(u_fill_albedo, Sample3(uv), inside);
)";

}  // namespace

std::optional<GroundStyle> ParseGroundStyle(const std::string& name) {
  for (size_t i = 0; i < kNames.size(); ++i) {
    if (name == kNames[i]) return static_cast<GroundStyle>(i);
  }
  return std::nullopt;
}

const char* GroundStyleNames() { return "grass, airfield, sea, urban, image"; }

GroundStyle StyleOf(const GroundParams& ground) {
  const std::optional<GroundStyle> style = ParseGroundStyle(ground.style);
  HELI_CHECK(style.has_value(), "unknown ground style '" << ground.style << "' (not validated?)");
  return *style;
}

bool UsesLayers(GroundStyle style) { return style != GroundStyle::kImage; }

Eigen::Vector2d LayerDriftNe(const GroundParams& ground, int layer, double t_s) {
  if (StyleOf(ground) != GroundStyle::kSea) return Eigen::Vector2d::Zero();
  const std::array<const WaveMotion*, 3> motion = {&ground.sea.fine, &ground.sea.mid, &ground.sea.large};
  const WaveMotion& m = *motion.at(static_cast<size_t>(layer));
  return m.speed_mps * t_s * Along(m.direction_deg);
}

std::string StyleFragmentDeclarations(GroundStyle style) {
  switch (style) {
    case GroundStyle::kGrass: return "";
    case GroundStyle::kAirfield: return std::string(kAnalyticHelpers) + kAirfieldDeclarations;
    case GroundStyle::kSea: return kSeaDeclarations;
    case GroundStyle::kUrban: return std::string(kAnalyticHelpers) + kUrbanDeclarations;
    case GroundStyle::kImage: return std::string(kAnalyticHelpers) + kImageDeclarations;
  }
  return "";
}

bool FineLayerCarriesExtra(GroundStyle style) { return style == GroundStyle::kAirfield; }

bool BakesCoarseLayers(GroundStyle style) { return UsesLayers(style) && style != GroundStyle::kSea; }

std::string StyleFragmentBody(GroundStyle style) {
  switch (style) {
    case GroundStyle::kGrass: return "  albedo = u_mean_albedo + deviation;\n";
    case GroundStyle::kAirfield: return kAirfieldBody;
    case GroundStyle::kSea: return kSeaBody;
    case GroundStyle::kUrban: return kUrbanBody;
    case GroundStyle::kImage: return kImageBody;
  }
  return "";
}

StyleUniforms::StyleUniforms(const GroundParams& ground, const GroundTextures& textures)
    : ground_(ground),
      style_(StyleOf(ground)),
      seed_(textures.style_seed),
      extra_width_px_(textures.extra.cols),
      extra_height_px_(textures.extra.rows) {}

void StyleUniforms::SetConstant(GLuint program) const {
  const auto loc = [&](const char* name) { return glGetUniformLocation(program, name); };
  const auto f = [](double x) { return static_cast<GLfloat>(x); };
  switch (style_) {
    case GroundStyle::kGrass: break;
    case GroundStyle::kAirfield: {
      const AirfieldParams& a = ground_.airfield;
      SetMat2(loc("u_style_from_local"), FrameFromLocal(a.heading_deg));
      glUniform1f(loc("u_extra_contrast"), f(a.asphalt.contrast));
      glUniform3f(loc("u_runway"), f(a.length_m), f(0.5 * a.width_m), f(a.side_stripe_width_m));
      glUniform2f(loc("u_paint"), f(a.paved_albedo), f(a.marking_albedo));
      glUniform4f(loc("u_threshold"), f(a.threshold_setback_m), f(a.threshold_stripe_length_m),
                  f(a.threshold_stripe_width_m), f(0.5 * a.threshold_stripes));
      glUniform4f(loc("u_centreline"), f(a.centreline_start_m), f(a.centreline_stripe_m), f(a.centreline_gap_m),
                  f(0.5 * a.centreline_width_m));
      glUniform4f(loc("u_aiming"), f(a.aiming_point_distance_m), f(a.aiming_point_length_m),
                  f(a.aiming_point_width_m), f(0.5 * a.aiming_point_spacing_m));
      const bool taxiway = a.taxiway_offset_m != 0;
      glUniform4f(loc("u_taxiway"), f(a.taxiway_offset_m), f(taxiway ? 0.5 * a.taxiway_width_m : 0.0),
                  f(a.taxiway_line_width_m), f(a.taxiway_marking_albedo));
      break;
    }
    case GroundStyle::kSea: {
      const SeaParams& s = ground_.sea;
      glUniform3f(loc("u_whitecap"), f(s.whitecap_threshold), f(s.whitecap_band), f(s.whitecap_albedo));
      glUniform3f(loc("u_glint"), f(s.glint_threshold), f(s.glint_band), f(s.glint_radiance));
      break;
    }
    case GroundStyle::kUrban: {
      const UrbanParams& u = ground_.urban;
      SetMat2(loc("u_style_from_local"), FrameFromLocal(u.grid_heading_deg));
      glUniform2f(loc("u_pitch"), f(u.block_length_m), f(u.block_width_m));
      glUniform1ui(loc("u_seed"), seed_);
      glUniform1f(loc("u_jitter"), f(u.street_jitter_m));
      glUniform4f(loc("u_street"), f(0.5 * u.street_width_m), f(0.5 * u.carriageway_width_m), f(u.kerb_width_m),
                  f(0.5 * u.lane_line_width_m));
      glUniform2f(loc("u_dash"), f(u.lane_dash_m), f(u.lane_dash_m + u.lane_gap_m));
      glUniform3f(loc("u_split"), f(u.building_split_min), f(1 - 2 * u.building_split_min), f(u.parapet_width_m));
      glUniform4f(loc("u_roof"), f(u.roof_albedo_min), f(u.roof_albedo_max), f(u.parapet_albedo),
                  f(u.sidewalk_albedo));
      glUniform3f(loc("u_paint"), f(u.asphalt_albedo), f(u.kerb_albedo), f(u.marking_albedo));
      break;
    }
    case GroundStyle::kImage: {
      const GroundImageParams& im = ground_.image;
      // Pixel (col, row)'s centre lies at origin + mpp (col right + row down); uv counts
      // whole images from the outer edges.
      Eigen::Matrix2d uv_from_local;
      uv_from_local.row(0) = RightOf(im.heading_deg).transpose() / (im.metres_per_pixel * extra_width_px_);
      uv_from_local.row(1) = -Along(im.heading_deg).transpose() / (im.metres_per_pixel * extra_height_px_);
      SetMat2(loc("u_style_from_local"), uv_from_local);
      glUniform1f(loc("u_fill_albedo"), f(im.fill_albedo));
      break;
    }
  }
}

void StyleUniforms::SetDraw(GLuint program, const Eigen::Vector3d& origin_ned) const {
  const GLint origin_loc = glGetUniformLocation(program, "u_style_origin");
  const Eigen::Vector2d origin_ne = origin_ned.head<2>();
  switch (style_) {
    case GroundStyle::kGrass:
    case GroundStyle::kSea: return;
    case GroundStyle::kAirfield: {
      const AirfieldParams& a = ground_.airfield;
      const Eigen::Vector2d r = FrameFromLocal(a.heading_deg) * (origin_ne - a.threshold_ned_m.head<2>());
      glUniform2f(origin_loc, static_cast<GLfloat>(r.x()), static_cast<GLfloat>(r.y()));
      return;
    }
    case GroundStyle::kUrban: {
      const UrbanParams& u = ground_.urban;
      const Eigen::Vector2d p = FrameFromLocal(u.grid_heading_deg) * origin_ne;
      const Eigen::Vector2d pitch(u.block_length_m, u.block_width_m);
      const double period = u.lane_dash_m + u.lane_gap_m;
      std::array<GLint, 2> base{};
      std::array<GLfloat, 2> offset{}, phase{};
      for (int i = 0; i < 2; ++i) {
        const double b = std::floor(p[i] / pitch[i]);
        base[static_cast<size_t>(i)] = static_cast<GLint>(b);
        offset[static_cast<size_t>(i)] = static_cast<GLfloat>(p[i] - b * pitch[i]);
        phase[static_cast<size_t>(i)] = static_cast<GLfloat>(period * Fraction(b * pitch[i] / period));
      }
      glUniform2i(glGetUniformLocation(program, "u_grid_base"), base[0], base[1]);
      glUniform2f(origin_loc, offset[0], offset[1]);
      glUniform2f(glGetUniformLocation(program, "u_dash_phase"), phase[0], phase[1]);
      return;
    }
    case GroundStyle::kImage: {
      const GroundImageParams& im = ground_.image;
      const Eigen::Vector2d d = origin_ne - im.origin_ned_m.head<2>();
      const double col = RightOf(im.heading_deg).dot(d) / im.metres_per_pixel;
      const double row = -Along(im.heading_deg).dot(d) / im.metres_per_pixel;
      glUniform2f(origin_loc, static_cast<GLfloat>((col + 0.5) / extra_width_px_),
                  static_cast<GLfloat>((row + 0.5) / extra_height_px_));
      return;
    }
  }
}

}  // namespace heli::scenes

#include "scenes/procedural.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/check.h"

namespace heli::scenes {
namespace {

constexpr double kTwoPi = 6.283185307179586;
// cv drawing takes fixed-point coordinates with this many fractional bits: sub-texel corners.
constexpr int kDrawShiftBits = 4;
constexpr double kDrawScale = 1 << kDrawShiftBits;

double Fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }  // quintic: C2 at cells

// Where texel centres fall on a periodic lattice of `cells` cells: lower node, upper node and
// the smoothed weight of the upper one, per texel index.
struct LatticeAxis {
  std::vector<int> lo, hi;
  std::vector<double> w;
};

LatticeAxis MakeAxis(int size_px, int cells) {
  LatticeAxis a;
  for (int i = 0; i < size_px; ++i) {
    const double x = (i + 0.5) * cells / size_px;
    const int x0 = static_cast<int>(std::floor(x));
    a.lo.push_back(x0 % cells);
    a.hi.push_back((x0 + 1) % cells);
    a.w.push_back(Fade(x - x0));
  }
  return a;
}

void AddValueNoiseOctave(cv::Mat1f& acc, int cells, double amplitude, Rng& rng) {
  std::vector<double> lattice(static_cast<size_t>(cells) * cells);
  for (double& value : lattice) value = rng.Uniform() - 0.5;
  const LatticeAxis ax = MakeAxis(acc.cols, cells);
  const LatticeAxis ay = MakeAxis(acc.rows, cells);
  const auto node = [&](int row, int col) { return lattice[static_cast<size_t>(row) * cells + col]; };
  for (int y = 0; y < acc.rows; ++y) {
    float* out = acc.ptr<float>(y);
    for (int x = 0; x < acc.cols; ++x) {
      const double top = node(ay.lo[y], ax.lo[x]) * (1 - ax.w[x]) + node(ay.lo[y], ax.hi[x]) * ax.w[x];
      const double bot = node(ay.hi[y], ax.lo[x]) * (1 - ax.w[x]) + node(ay.hi[y], ax.hi[x]) * ax.w[x];
      out[x] += static_cast<float>(amplitude * (top * (1 - ay.w[y]) + bot * ay.w[y]));
    }
  }
}

void NormalizeInPlace(cv::Mat1f& m) {
  double sum = 0, sum_sq = 0;
  for (int y = 0; y < m.rows; ++y) {
    const float* row = m.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) {
      sum += row[x];
      sum_sq += static_cast<double>(row[x]) * row[x];
    }
  }
  const double n = static_cast<double>(m.total());
  const double mean = sum / n;
  const double std = std::sqrt(std::max(sum_sq / n - mean * mean, 1e-12));
  for (int y = 0; y < m.rows; ++y) {
    float* row = m.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) row[x] = static_cast<float>((row[x] - mean) / std);
  }
}

uchar RandomGray(Rng& rng) { return static_cast<uchar>(std::lround(20 + 215 * rng.Uniform())); }

// Corners of an irregular polygon around the origin in fixed-point texels: angles jittered
// within equal sectors, radii between 55 % and 100 % of the outer radius.
std::vector<cv::Point> PolygonCorners(double radius_px, Rng& rng) {
  const int corners = 3 + static_cast<int>(rng.Uniform() * 5);
  const double rotation = kTwoPi * rng.Uniform();
  std::vector<cv::Point> pts;
  for (int k = 0; k < corners; ++k) {
    const double angle = rotation + kTwoPi * (k + 0.8 * rng.Uniform()) / corners;
    const double r = radius_px * (0.55 + 0.45 * rng.Uniform()) * kDrawScale;
    pts.emplace_back(static_cast<int>(std::lround(r * std::cos(angle))),
                     static_cast<int>(std::lround(r * std::sin(angle))));
  }
  return pts;
}

struct Shape {
  cv::Point2d centre_px;
  double radius_px{0};
  uchar gray{0};
  bool ellipse{false};
  std::vector<cv::Point> corners;  // polygons: fixed-point offsets from the centre
  double minor_ratio{1}, angle_deg{0};  // ellipses
};

Shape RandomShape(int size_px, const ShapeSpec& spec, Rng& rng) {
  Shape s;
  s.centre_px = {size_px * rng.Uniform(), size_px * rng.Uniform()};
  const double diameter =
      spec.min_diameter_px + (spec.max_diameter_px - spec.min_diameter_px) * rng.Uniform();
  s.radius_px = 0.5 * diameter;
  s.gray = RandomGray(rng);
  s.ellipse = rng.Uniform() < 0.2;  // mostly polygons: they carry the corners
  if (s.ellipse) {
    s.minor_ratio = 0.4 + 0.6 * rng.Uniform();
    s.angle_deg = 360.0 * rng.Uniform();
  } else {
    s.corners = PolygonCorners(s.radius_px, rng);
  }
  return s;
}

void DrawAt(cv::Mat1b& image, const Shape& s, cv::Point2d centre_px) {
  // Pixel centres are at integer coordinates in cv drawing; ours are at +0.5.
  const cv::Point c(static_cast<int>(std::lround((centre_px.x - 0.5) * kDrawScale)),
                    static_cast<int>(std::lround((centre_px.y - 0.5) * kDrawScale)));
  if (s.ellipse) {
    const cv::Size axes(static_cast<int>(std::lround(s.radius_px * kDrawScale)),
                        static_cast<int>(std::lround(s.radius_px * s.minor_ratio * kDrawScale)));
    cv::ellipse(image, c, axes, s.angle_deg, 0, 360, cv::Scalar(s.gray), cv::FILLED, cv::LINE_AA,
                kDrawShiftBits);
    return;
  }
  std::vector<cv::Point> pts;
  for (const cv::Point& p : s.corners) pts.push_back(c + p);
  cv::fillPoly(image, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(s.gray), cv::LINE_AA,
               kDrawShiftBits);
}

// A shape near an edge is drawn again one period away on every side it crosses.
void DrawWrapped(cv::Mat1b& image, const Shape& s) {
  const int n = image.cols;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Point2d c = s.centre_px + cv::Point2d(dx * n, dy * n);
      const double r = s.radius_px + 2;  // anti-aliased rim
      if (c.x + r < 0 || c.y + r < 0 || c.x - r > n || c.y - r > n) continue;
      DrawAt(image, s, c);
    }
  }
}

}  // namespace

cv::Mat1f TileableFbm(int size_px, int base_cells, double persistence, Rng& rng) {
  HELI_CHECK(size_px >= 2 && base_cells >= 1, "size_px " << size_px << ", base_cells " << base_cells);
  cv::Mat1f acc(size_px, size_px, 0.0f);
  double amplitude = 1.0;
  for (int cells = base_cells; cells <= std::max(base_cells, size_px / 2); cells *= 2) {
    AddValueNoiseOctave(acc, cells, amplitude, rng);
    amplitude *= persistence;
  }
  NormalizeInPlace(acc);
  return acc;
}

cv::Mat1f Posterize(const cv::Mat1f& noise_z, int levels) {
  HELI_CHECK(levels >= 2, "levels " << levels);
  // +-2 standard deviations span the bands; beyond, the outermost band.
  cv::Mat1f out(noise_z.size());
  for (int y = 0; y < noise_z.rows; ++y) {
    for (int x = 0; x < noise_z.cols; ++x) {
      const double t = std::clamp(0.5 + 0.25 * noise_z(y, x), 0.0, 0.999999);
      out(y, x) = static_cast<float>(std::floor(t * levels) / (levels - 1));
    }
  }
  return out;
}

void DrawShapes(cv::Mat1b& image, const ShapeSpec& spec, Rng& rng) {
  HELI_CHECK(image.rows == image.cols, "shapes wrap on a square texture");
  for (int i = 0; i < spec.count; ++i) DrawWrapped(image, RandomShape(image.cols, spec, rng));
}

}  // namespace heli::scenes

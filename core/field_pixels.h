#pragma once
// A camera field as the vision sensor reads it: its pixels are made when first asked for. The
// view simulation draws only what is asked (the search windows of a tracking cycle, and the
// whole field only where the cycle extracts new features), and every pixel it gives is the
// same bits as the same pixel of the field drawn whole. A reader asks before it reads and
// reads nothing it did not ask for: the pixels outside are undefined (tests poison them).
#include <algorithm>
#include <vector>

#include "core/signals.h"

namespace heli {

/// A rectangle of pixels: columns [x, x + width), rows [y, y + height).
struct PixelRect {
  int x{0};
  int y{0};
  int width{0};
  int height{0};

  bool empty() const { return width <= 0 || height <= 0; }
  /// The part inside a width x height image (empty when none is).
  PixelRect ClippedTo(int image_width, int image_height) const {
    return IntersectedWith({0, 0, image_width, image_height});
  }
  /// The pixels in both (empty when none is).
  PixelRect IntersectedWith(const PixelRect& other) const;
  /// Grown by `margin` pixels on every side.
  PixelRect Grown(int margin) const { return {x - margin, y - margin, width + 2 * margin, height + 2 * margin}; }
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

/// The smallest rectangle holding all of `rects` (at least one).
PixelRect BoundsOf(const std::vector<PixelRect>& rects);

/// The pixels of `r` outside `hole`, as at most four disjoint rectangles (bands above and below
/// the hole, then left and right of it).
std::vector<PixelRect> Outside(const PixelRect& r, const PixelRect& hole);

/// A field whose pixels are made on request.
class FieldPixels {
 public:
  virtual ~FieldPixels() = default;

  /// The field: size, parity and exposure are set; only pixels asked for hold its values.
  virtual const Image& image() const = 0;
  /// Makes every pixel of `rects` (clipped to the field) the field's. One call is one batch:
  /// ask for all that a step will read at once.
  virtual void Ask(const std::vector<PixelRect>& rects) = 0;
  /// Every pixel of the field.
  void AskAll() { Ask({{0, 0, image().width, image().height}}); }
};

/// A field that is whole already (received over the link, or drawn whole): asking is free.
class WholeField final : public FieldPixels {
 public:
  explicit WholeField(const Image& image) : image_(image) {}
  const Image& image() const override { return image_; }
  void Ask(const std::vector<PixelRect>&) override {}

 private:
  const Image& image_;
};

inline PixelRect PixelRect::IntersectedWith(const PixelRect& o) const {
  const int x0 = std::max(x, o.x), y0 = std::max(y, o.y);
  const int x1 = std::min(x + width, o.x + o.width), y1 = std::min(y + height, o.y + o.height);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

inline std::vector<PixelRect> Outside(const PixelRect& r, const PixelRect& hole) {
  const PixelRect h = r.IntersectedWith(hole);
  if (h.empty()) return r.empty() ? std::vector<PixelRect>{} : std::vector<PixelRect>{r};
  std::vector<PixelRect> out;
  const auto keep = [&out](const PixelRect& band) {
    if (!band.empty()) out.push_back(band);
  };
  keep({r.x, r.y, r.width, h.y - r.y});                                    // above
  keep({r.x, h.y + h.height, r.width, r.y + r.height - (h.y + h.height)});  // below
  keep({r.x, h.y, h.x - r.x, h.height});                                   // left
  keep({h.x + h.width, h.y, r.x + r.width - (h.x + h.width), h.height});    // right
  return out;
}

inline PixelRect BoundsOf(const std::vector<PixelRect>& rects) {
  int x0 = rects.at(0).x, y0 = rects[0].y, x1 = x0 + rects[0].width, y1 = y0 + rects[0].height;
  for (const PixelRect& r : rects) {
    x0 = std::min(x0, r.x), y0 = std::min(y0, r.y);
    x1 = std::max(x1, r.x + r.width), y1 = std::max(y1, r.y + r.height);
  }
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace heli

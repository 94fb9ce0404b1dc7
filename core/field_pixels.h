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
  PixelRect ClippedTo(int image_width, int image_height) const;
  /// Grown by `margin` pixels on every side.
  PixelRect Grown(int margin) const { return {x - margin, y - margin, width + 2 * margin, height + 2 * margin}; }
  friend bool operator==(const PixelRect&, const PixelRect&) = default;
};

/// The smallest rectangle holding all of `rects` (at least one).
PixelRect BoundsOf(const std::vector<PixelRect>& rects);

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

inline PixelRect PixelRect::ClippedTo(int image_width, int image_height) const {
  const int x0 = std::max(x, 0), y0 = std::max(y, 0);
  const int x1 = std::min(x + width, image_width), y1 = std::min(y + height, image_height);
  if (x1 <= x0 || y1 <= y0) return {};
  return {x0, y0, x1 - x0, y1 - y0};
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

#include "scenes/lazy_field.h"

#include <algorithm>

namespace heli::scenes {

LazyField::LazyField(Renderer& renderer, const FieldExposure& field, std::uint8_t fill)
    : renderer_(renderer), field_(field), image_(renderer.BlankField(field, fill)),
      tile_cols_((image_.width + kTilePx - 1) / kTilePx), tile_rows_((image_.height + kTilePx - 1) / kTilePx),
      drawn_(static_cast<size_t>(tile_cols_) * tile_rows_, 0) {}

void LazyField::Ask(const std::vector<PixelRect>& rects) {
  const std::vector<PixelRect> missing = Undrawn(rects);
  if (missing.empty()) return;
  renderer_.DrawRects(field_, missing, image_);
  ++passes_;
  for (const PixelRect& r : missing) pixels_drawn_ += static_cast<long>(r.width) * r.height;
}

std::vector<PixelRect> LazyField::Undrawn(const std::vector<PixelRect>& rects) {
  // The tiles wanted: those the rectangles touch and that are not drawn.
  std::vector<std::uint8_t> wanted(drawn_.size(), 0);
  for (const PixelRect& asked : rects) {
    const PixelRect r = asked.ClippedTo(image_.width, image_.height);
    if (r.empty()) continue;
    for (int row = r.y / kTilePx; row <= (r.y + r.height - 1) / kTilePx; ++row) {
      for (int col = r.x / kTilePx; col <= (r.x + r.width - 1) / kTilePx; ++col) {
        const size_t t = static_cast<size_t>(row) * tile_cols_ + col;
        wanted[t] = drawn_[t] == 0;
      }
    }
  }
  // Runs along each tile row, each continued down while the next row has the same run.
  struct Open {
    int col0, col1, row0;
  };
  std::vector<PixelRect> tiles;  // in tile units
  std::vector<Open> open;
  for (int row = 0; row <= tile_rows_; ++row) {
    std::vector<Open> runs;
    for (int col = 0; row < tile_rows_ && col < tile_cols_;) {
      if (!wanted[static_cast<size_t>(row) * tile_cols_ + col]) {
        ++col;
        continue;
      }
      const int col0 = col;
      while (col < tile_cols_ && wanted[static_cast<size_t>(row) * tile_cols_ + col]) ++col;
      runs.push_back({col0, col, row});
    }
    std::vector<Open> next;
    for (const Open& run : runs) {
      const auto same = std::find_if(open.begin(), open.end(),
                                     [&](const Open& o) { return o.col0 == run.col0 && o.col1 == run.col1; });
      next.push_back(same == open.end() ? run : *same);
      if (same != open.end()) open.erase(same);
    }
    for (const Open& o : open) tiles.push_back({o.col0, o.row0, o.col1 - o.col0, row - o.row0});
    open = std::move(next);
  }
  std::vector<PixelRect> pixels;
  for (const PixelRect& t : tiles) {
    const PixelRect r{t.x * kTilePx, t.y * kTilePx, t.width * kTilePx, t.height * kTilePx};
    pixels.push_back(r.ClippedTo(image_.width, image_.height));
  }
  for (size_t t = 0; t < drawn_.size(); ++t) drawn_[t] |= wanted[t];
  return pixels;
}

}  // namespace heli::scenes

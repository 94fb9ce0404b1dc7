#pragma once
// A field drawn as the vision sensor asks for it (core/field_pixels.h): the field is split into
// 4 x 4 pixel tiles (llvmpipe shades in 4 x 4 blocks), and each batch asked for draws the tiles
// it touches that are not drawn yet, merged into rectangles, in one pass of the renderer
// (scissored draws). Every pixel it gives is the same bits as in the field drawn whole
// (Renderer::DrawRects).
#include <cstdint>
#include <vector>

#include "core/field_pixels.h"
#include "scenes/renderer.h"

namespace heli::scenes {

class LazyField final : public FieldPixels {
 public:
  /// Tiles' side [px]: a multiple of the 2 x 2 quads fragments are shaded in. 4 draws 11 % fewer
  /// pixels than 8 for the search windows (BM_RenderWindows: 16.7 % of the field, not 18.8 %).
  static constexpr int kTilePx = 4;

  /// Nothing drawn yet: every pixel is `fill` (tests poison the undrawn with it). `renderer`
  /// must outlive this and be used on this thread only.
  LazyField(Renderer& renderer, const FieldExposure& field, std::uint8_t fill = 0);

  const Image& image() const override { return image_; }
  void Ask(const std::vector<PixelRect>& rects) override;

  /// Pixels drawn so far (in whole tiles, clipped to the field).
  long pixels_drawn() const { return pixels_drawn_; }
  /// Batches that drew anything.
  int passes() const { return passes_; }
  /// The field as drawn so far; this is left empty.
  Image TakeImage() { return std::move(image_); }

 private:
  /// The tiles of `rects` not drawn yet, as rectangles of pixels: runs of tiles along each tile
  /// row, merged down while the rows below have the same run. Marks them drawn.
  std::vector<PixelRect> Undrawn(const std::vector<PixelRect>& rects);

  Renderer& renderer_;
  FieldExposure field_;
  Image image_;
  int tile_cols_, tile_rows_;
  std::vector<std::uint8_t> drawn_;  ///< per tile, row-major
  long pixels_drawn_{0};
  int passes_{0};
};

}  // namespace heli::scenes

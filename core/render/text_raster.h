// Text on a RasterImage, for the PNG renderer's labels: glyphs rasterised by FreeType from a TrueType face
// (DejaVu Sans, Debian's fonts-dejavu-core), anti-aliased over the picture. Placement is LabelLayout's; this only
// draws a placed label, centred on its baseline point as the SVG renderer's text-anchor="middle" does.
#ifndef SGPLAN_CORE_RENDER_TEXT_RASTER_H_
#define SGPLAN_CORE_RENDER_TEXT_RASTER_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "core/render/label_layout.h"
#include "core/render/raster_image.h"

namespace sgplan::render {

inline constexpr char kDefaultFontPath[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

class TextRaster {
 public:
  // FailedPrecondition naming the file (and the package that provides it) when the face cannot be loaded.
  static absl::StatusOr<std::unique_ptr<TextRaster>> Open(const std::string& font_path = kDefaultFontPath);
  ~TextRaster();
  TextRaster(const TextRaster&) = delete;
  TextRaster& operator=(const TextRaster&) = delete;

  // Draws `label` (UTF-8) at its font size in `colour`, over a one-pixel halo of `halo` for legibility; smaller
  // where the face is wider than the label's box, and never outside the box and its halo.
  void Draw(RasterImage& image, const PlacedLabel& label, Rgb colour, Rgb halo) const;
  // The text's advance width in pixels at `font_size`.
  double Width(const std::string& text, int font_size) const;

 private:
  TextRaster() = default;
  struct Face;
  std::unique_ptr<Face> face_;
};

}  // namespace sgplan::render

#endif  // SGPLAN_CORE_RENDER_TEXT_RASTER_H_

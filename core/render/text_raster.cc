#include "core/render/text_raster.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <tuple>
#include <vector>

#include "absl/strings/str_cat.h"

namespace sgplan::render {

struct TextRaster::Face {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  ~Face() {
    if (face != nullptr) FT_Done_Face(face);
    if (library != nullptr) FT_Done_FreeType(library);
  }
};

namespace {

// UTF-8 to code points; a malformed byte becomes U+FFFD.
std::vector<char32_t> CodePoints(const std::string& text) {
  std::vector<char32_t> out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int extra = c < 0x80 ? 0 : (c >> 5) == 0x6 ? 1 : (c >> 4) == 0xe ? 2 : (c >> 3) == 0x1e ? 3 : -1;
    if (extra < 0 || i + static_cast<size_t>(extra) >= text.size()) {
      out.push_back(0xfffd);
      ++i;
      continue;
    }
    char32_t cp = extra == 0 ? c : c & (0x3f >> extra);
    bool valid = true;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char d = static_cast<unsigned char>(text[i + k]);
      valid &= (d & 0xc0) == 0x80;
      cp = (cp << 6) | (d & 0x3f);
    }
    out.push_back(valid ? cp : 0xfffd);
    i += valid ? extra + 1 : 1;
  }
  return out;
}

Rgb Blend(Rgb under, Rgb over, int coverage) {
  auto mix = [coverage](uint8_t a, uint8_t b) {
    return static_cast<uint8_t>((a * (255 - coverage) + b * coverage) / 255);
  };
  return {mix(under.r, over.r), mix(under.g, over.g), mix(under.b, over.b)};
}

// Pixels a label may ink: its box, one pixel of halo around it, within the image.
struct Clip {
  int x0, y0, x1, y1;  // inclusive
  bool Contains(int x, int y) const { return x >= x0 && y >= y0 && x <= x1 && y <= y1; }
};

// The rendered glyph's coverage blended over the image with its top-left at (x, y).
void BlendBitmap(RasterImage& image, const FT_Bitmap& bitmap, int x, int y, Rgb colour, const Clip& clip) {
  for (unsigned row = 0; row < bitmap.rows; ++row) {
    for (unsigned col = 0; col < bitmap.width; ++col) {
      const int coverage = bitmap.buffer[row * bitmap.pitch + col];
      const int px = x + static_cast<int>(col), py = y + static_cast<int>(row);
      if (coverage == 0 || !clip.Contains(px, py)) continue;
      image.Set(px, py, Blend(image.Get(px, py), colour, coverage));
    }
  }
}

}  // namespace

absl::StatusOr<std::unique_ptr<TextRaster>> TextRaster::Open(const std::string& font_path) {
  std::unique_ptr<TextRaster> raster(new TextRaster());
  raster->face_ = std::make_unique<Face>();
  if (FT_Init_FreeType(&raster->face_->library) != 0) {
    return absl::InternalError("cannot initialise FreeType for the PNG labels");
  }
  if (FT_New_Face(raster->face_->library, font_path.c_str(), 0, &raster->face_->face) != 0) {
    return absl::FailedPreconditionError(
        absl::StrCat("cannot load the label font ", font_path, " (Debian's fonts-dejavu-core provides it)"));
  }
  return raster;
}

TextRaster::~TextRaster() = default;

double TextRaster::Width(const std::string& text, int font_size) const {
  FT_Face face = face_->face;
  FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(std::max(1, font_size)));
  double width = 0;
  for (char32_t cp : CodePoints(text)) {
    if (FT_Load_Char(face, cp, FT_LOAD_DEFAULT) == 0) width += face->glyph->advance.x / 64.0;
  }
  return width;
}

void TextRaster::Draw(RasterImage& image, const PlacedLabel& label, Rgb colour, Rgb halo) const {
  FT_Face face = face_->face;
  // The layout reserved its box from an estimate of the advance: a face wider than that is drawn smaller, and
  // nothing is inked outside the box (and its halo), so a label never covers another.
  int size = label.font_size;
  double width = Width(label.text, size);  // also sets the face's size
  while (size > 1 && width > label.box.width()) width = Width(label.text, --size);
  const Clip clip{std::max(0, static_cast<int>(std::floor(label.box.min.x())) - 1),
                  std::max(0, static_cast<int>(std::floor(label.box.min.y())) - 1),
                  std::min(image.width() - 1, static_cast<int>(std::ceil(label.box.max.x())) + 1),
                  std::min(image.height() - 1, static_cast<int>(std::ceil(label.box.max.y())) + 1)};
  const int baseline = static_cast<int>(std::lround(label.baseline_centre.y()));
  for (const auto& [dx, dy, ink] :
       {std::tuple{-1, 0, halo}, {1, 0, halo}, {0, -1, halo}, {0, 1, halo}, {0, 0, colour}}) {
    double pen = label.baseline_centre.x() - width / 2;
    for (char32_t cp : CodePoints(label.text)) {
      if (FT_Load_Char(face, cp, FT_LOAD_RENDER) != 0) continue;
      const FT_GlyphSlot g = face->glyph;
      BlendBitmap(image, g->bitmap, static_cast<int>(std::lround(pen)) + g->bitmap_left + dx,
                  baseline - g->bitmap_top + dy, ink, clip);
      pen += g->advance.x / 64.0;
    }
  }
}

}  // namespace sgplan::render

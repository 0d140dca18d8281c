#include "core/render/label_layout.h"

#include <algorithm>

namespace sgplan::render {
namespace {

constexpr double kAdvanceEm = 0.62;   // average glyph advance of sans-serif faces, rounded up
constexpr double kLineEm = 1.2;       // ascent + descent + a little air
constexpr double kBaselineEm = 0.35;  // baseline below the box's centre

bool Overlap(const PixelBox& a, const PixelBox& b) {
  return a.min.x() < b.max.x() && b.min.x() < a.max.x() && a.min.y() < b.max.y() && b.min.y() < a.max.y();
}

}  // namespace

double LabelLayout::TextWidth(const std::string& text, int font_size) {
  // UTF-8 continuation bytes take no advance of their own.
  size_t glyphs = 0;
  for (unsigned char c : text) glyphs += (c & 0xC0) != 0x80;
  return kAdvanceEm * font_size * static_cast<double>(glyphs);
}

bool LabelLayout::Free(const PixelBox& box) const {
  if (box.min.x() < 0 || box.min.y() < 0 || box.max.x() > width_ || box.max.y() > height_) return false;
  return std::none_of(taken_.begin(), taken_.end(), [&](const PixelBox& t) { return Overlap(t, box); });
}

std::optional<PlacedLabel> LabelLayout::Place(const LabelRequest& request) {
  for (int font = request.max_font; font >= request.min_font; --font) {
    const double w = TextWidth(request.text, font);
    const double h = kLineEm * font;
    if (w > request.max_width || w > width_) continue;
    // The anchor, then steps above and below it; x is pulled inside the picture.
    for (double dy : {0.0, -1.0, 1.0, -2.0, 2.0}) {
      Eigen::Vector2d centre(std::clamp(request.anchor.x(), w / 2, width_ - w / 2), request.anchor.y() + dy * h);
      const PixelBox box{centre - Eigen::Vector2d(w / 2, h / 2), centre + Eigen::Vector2d(w / 2, h / 2)};
      if (!Free(box)) continue;
      taken_.push_back(box);
      return PlacedLabel{request.text, Eigen::Vector2d(centre.x(), centre.y() + kBaselineEm * font), font, box};
    }
  }
  return std::nullopt;
}

}  // namespace sgplan::render

// Placing text labels on a picture so that none leaves the picture, overflows the region it names or covers
// another: each label gets the largest font size, up to its maximum, at which it fits its region's width and
// finds a free spot near its anchor; a label that fits nowhere is left out (callers keep a tooltip instead).
// Text extents are estimated for a sans-serif face (average advance 0.6 em), on the generous side.
#ifndef SGPLAN_CORE_RENDER_LABEL_LAYOUT_H_
#define SGPLAN_CORE_RENDER_LABEL_LAYOUT_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/render/floor_canvas.h"

namespace sgplan::render {

struct PlacedLabel {
  std::string text;
  Eigen::Vector2d baseline_centre = Eigen::Vector2d::Zero();  // SVG text-anchor="middle" at this baseline point
  int font_size = 0;
  PixelBox box;  // what the text covers
};

struct LabelRequest {
  std::string text;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  // preferred centre
  double max_width = 0;                              // the region the label names (pixels)
  int max_font = 12;
  int min_font = 7;
};

class LabelLayout {
 public:
  LabelLayout(int width, int height) : width_(width), height_(height) {}

  // Marks a region as taken (e.g. a marker) without a label.
  void Reserve(const PixelBox& box) { taken_.push_back(box); }
  std::optional<PlacedLabel> Place(const LabelRequest& request);

  static double TextWidth(const std::string& text, int font_size);

 private:
  bool Free(const PixelBox& box) const;

  int width_;
  int height_;
  std::vector<PixelBox> taken_;
};

}  // namespace sgplan::render

#endif  // SGPLAN_CORE_RENDER_LABEL_LAYOUT_H_

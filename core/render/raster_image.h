// A small RGB raster with PNG encoding (libpng, in memory): the canvas the plan renderer draws floors on.
#ifndef SGPLAN_CORE_RENDER_RASTER_IMAGE_H_
#define SGPLAN_CORE_RENDER_RASTER_IMAGE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

namespace sgplan::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

class RasterImage {
 public:
  RasterImage(int width, int height, Rgb fill);
  int width() const { return width_; }
  int height() const { return height_; }
  void Set(int x, int y, Rgb colour) {
    if (x >= 0 && y >= 0 && x < width_ && y < height_) pixels_[static_cast<size_t>(y) * width_ + x] = colour;
  }
  Rgb Get(int x, int y) const { return pixels_[static_cast<size_t>(y) * width_ + x]; }
  // A line of the given thickness (square brush), end points included.
  void DrawLine(int x0, int y0, int x1, int y1, int thickness, Rgb colour);
  void FillDisc(int cx, int cy, int radius, Rgb colour);
  // PNG bytes (8-bit RGB).
  absl::StatusOr<std::string> EncodePng() const;

 private:
  int width_;
  int height_;
  std::vector<Rgb> pixels_;
};

}  // namespace sgplan::render

#endif  // SGPLAN_CORE_RENDER_RASTER_IMAGE_H_

// The PNG labels: text is inked, in its colour, inside the box the layout reserved for it (and its one-pixel halo)
// whatever the string, so PNG labels overflow and overlap no more than the SVG's; a missing face is a clear error.
#include <gtest/gtest.h>

#include <string>

#include "core/render/label_layout.h"
#include "core/render/raster_image.h"
#include "core/render/text_raster.h"

namespace sgplan::render {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{32, 32, 32};

TEST(TextRasterTest, LabelsAreInkedOnlyInsideTheirBoxes) {
  auto text = TextRaster::Open();
  ASSERT_TRUE(text.ok()) << text.status();
  // Wide glyphs, narrow ones, digits, punctuation and a non-ASCII name.
  for (const std::string s : {"living_room (room_12)", "WWWWMMMM", "iiiilll", "q0\u2192q1", "Küche", "start"}) {
    for (int font : {7, 12, 22}) {
      SCOPED_TRACE(s + " at " + std::to_string(font) + " px");
      RasterImage image(400, 80, kWhite);
      LabelLayout layout(400, 80);
      const auto placed = layout.Place({s, {200, 40}, 1e9, font, font});
      ASSERT_TRUE(placed.has_value());
      (*text)->Draw(image, *placed, kInk, kWhite);
      int inked = 0, outside = 0;
      for (int y = 0; y < image.height(); ++y) {
        for (int x = 0; x < image.width(); ++x) {
          const Rgb p = image.Get(x, y);
          if (p.r == 255 && p.g == 255 && p.b == 255) continue;
          ++inked;
          const bool in = x >= placed->box.min.x() - 1 && x <= placed->box.max.x() + 1 &&
                          y >= placed->box.min.y() - 1 && y <= placed->box.max.y() + 1;
          outside += !in;
        }
      }
      EXPECT_GT(inked, font);  // something legible was drawn
      EXPECT_EQ(outside, 0);
    }
  }
}

TEST(TextRasterTest, AMissingFaceNamesTheFileAndItsPackage) {
  auto text = TextRaster::Open("/nonexistent/face.ttf");
  ASSERT_EQ(text.status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_NE(text.status().message().find("/nonexistent/face.ttf"), std::string::npos);
  EXPECT_NE(text.status().message().find("fonts-dejavu-core"), std::string::npos);
}

}  // namespace
}  // namespace sgplan::render

// RenderPlan: small grid maps are scaled up to a readable size; every label stays inside the picture, fits the
// room it names and covers no other; graph scenes (Spark-DSG) draw their object boxes; the label layout itself.
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "core/render/floor_canvas.h"
#include "core/render/label_layout.h"
#include "core/render/plan_render.h"
#include "core/scene/generator.h"
#include "core/scene/spark_dsg_import.h"

namespace sgplan::render {
namespace {

struct SvgText {
  double x = 0, y = 0;
  int font = 0;
  std::string text;
  PixelBox Box() const {
    const double w = LabelLayout::TextWidth(text, font);
    const double centre_y = y - 0.35 * font;
    return {Eigen::Vector2d(x - w / 2, centre_y - 0.6 * font), Eigen::Vector2d(x + w / 2, centre_y + 0.6 * font)};
  }
};

std::string Unescape(std::string s) {
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
      s.replace(at, from.size(), to);
  }
  return s;
}

std::vector<SvgText> TextsOf(const std::string& svg) {
  static const std::regex kText(R"re(<text x="([0-9.]+)" y="([0-9.]+)" font-size="([0-9]+)"[^>]*>([^<]*)</text>)re");
  std::vector<SvgText> out;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), kText); it != std::sregex_iterator(); ++it) {
    out.push_back({std::stod((*it)[1]), std::stod((*it)[2]), std::stoi((*it)[3]), Unescape((*it)[4])});
  }
  return out;
}

bool Overlap(const PixelBox& a, const PixelBox& b) {
  return a.min.x() < b.max.x() - 1e-6 && b.min.x() < a.max.x() - 1e-6 && a.min.y() < b.max.y() - 1e-6 &&
         b.min.y() < a.max.y() - 1e-6;
}

std::pair<int, int> PngSize(const std::string& png) {
  auto be32 = [&](size_t at) {
    return (static_cast<uint8_t>(png[at]) << 24) | (static_cast<uint8_t>(png[at + 1]) << 16) |
           (static_cast<uint8_t>(png[at + 2]) << 8) | static_cast<uint8_t>(png[at + 3]);
  };
  return {be32(16), be32(20)};
}

PlanDrawing PathThroughTheDemo(const scene::SceneGraph& graph) {
  PlanDrawing drawing;
  for (scene::NodeIndex n = 0; n < graph.num_nodes() && drawing.nodes.size() < 40; n += 97) drawing.nodes.push_back(n);
  drawing.automaton_states.assign(drawing.nodes.size(), 0);
  for (size_t i = drawing.nodes.size() / 2; i < drawing.nodes.size(); ++i) drawing.automaton_states[i] = 1;
  return drawing;
}

TEST(PlanRenderTest, SmallGridMapsAreScaledUpToAReadableSize) {
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  absl::StatusOr<std::vector<FloorImage>> images = RenderPlan(*demo, PathThroughTheDemo(*demo), ImageFormat::kPng);
  ASSERT_TRUE(images.ok()) << images.status();
  ASSERT_FALSE(images->empty());
  for (const FloorImage& image : *images) {
    const auto [w, h] = PngSize(image.bytes);
    // The demo's floors are 123 x 90 cells; drawn one pixel per cell they were unreadable.
    EXPECT_GE(std::max(w, h), 600) << w << "x" << h;
  }
}

TEST(PlanRenderTest, LabelsStayInsideThePictureFitTheirRoomsAndNeverOverlap) {
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  absl::StatusOr<std::vector<FloorImage>> images = RenderPlan(*demo, PathThroughTheDemo(*demo), ImageFormat::kSvg);
  ASSERT_TRUE(images.ok()) << images.status();
  size_t room_labels = 0;
  for (const FloorImage& image : *images) {
    const FloorCanvas canvas(*demo, image.floor);
    const std::vector<SvgText> texts = TextsOf(image.bytes);
    ASSERT_FALSE(texts.empty());
    for (size_t i = 0; i < texts.size(); ++i) {
      const PixelBox box = texts[i].Box();
      EXPECT_GE(box.min.x(), -1e-6) << texts[i].text;
      EXPECT_GE(box.min.y(), -1e-6) << texts[i].text;
      EXPECT_LE(box.max.x(), canvas.width() + 1e-6) << texts[i].text;
      EXPECT_LE(box.max.y(), canvas.height() + 1e-6) << texts[i].text;
      for (size_t j = i + 1; j < texts.size(); ++j) {
        EXPECT_FALSE(Overlap(box, texts[j].Box())) << "'" << texts[i].text << "' covers '" << texts[j].text << "'";
      }
    }
    for (scene::EntityIndex room : demo->rooms()) {
      if (demo->entity(room).parent != image.floor) continue;
      const std::string id = "room_" + std::to_string(demo->entity(room).id);
      for (const SvgText& t : texts) {
        if (t.text != id && t.text.find("(" + id + ")") == std::string::npos) continue;
        ++room_labels;
        EXPECT_LE(LabelLayout::TextWidth(t.text, t.font), canvas.BoundsOfRoom(room)->width() + 1e-6) << t.text;
      }
    }
  }
  EXPECT_GE(room_labels, demo->rooms().size() / 2) << "most rooms keep a label";
}

TEST(PlanRenderTest, GraphScenesDrawObjectBoxesAndTheirNames) {
  const std::string json =
      R"j({"directed":false,"layer_ids":[2,3,4,5],"edges":[{"source":8070450532247928832,"target":8070450532247928833}],)j"
      R"j("nodes":[{"id":8070450532247928832,"layer":3,"attributes":{"type":"PlaceNodeAttributes","position":[0,0,1],)j"
      R"j("distance":1}},{"id":8070450532247928833,"layer":3,"attributes":{"type":"PlaceNodeAttributes",)j"
      R"j("position":[4,3,1],"distance":1}},{"id":5908722711110090752,"layer":4,"attributes":{"type":)j"
      R"j("RoomNodeAttributes","position":[2,1,1],"name":"R(0)"}},{"id":5692549928996306944,"layer":2,)j"
      R"j("attributes":{"type":"ObjectNodeAttributes","position":[2,2,1],"name":"O(0)","semantic_label":7,)j"
      R"j("bounding_box":{"type":"AABB","min":[1.5,1.5,0.2],"max":[2.5,2.2,0.9]}}}]})j";
  const std::string room_edges = R"j(,{"source":5908722711110090752,"target":8070450532247928832})j";
  std::string with_rooms = json;
  with_rooms.insert(with_rooms.find("],"
                                    "\"nodes\""),
                    room_edges);
  scene::SparkDsgImportOptions options;
  options.label_names = {{7, "couch"}};
  absl::StatusOr<scene::SceneGraph> graph = scene::ImportSparkDsg(with_rooms, "mini.json", options);
  ASSERT_TRUE(graph.ok()) << graph.status();
  PlanDrawing drawing;
  drawing.nodes = {0, 1};
  absl::StatusOr<std::vector<FloorImage>> svg = RenderPlan(*graph, drawing, ImageFormat::kSvg);
  ASSERT_TRUE(svg.ok()) << svg.status();
  ASSERT_EQ(svg->size(), 1u);
  EXPECT_NE(svg->front().bytes.find("<rect"), std::string::npos);
  EXPECT_NE(svg->front().bytes.find(">couch</text>"), std::string::npos);
  absl::StatusOr<std::vector<FloorImage>> png = RenderPlan(*graph, drawing, ImageFormat::kPng);
  ASSERT_TRUE(png.ok()) << png.status();
  EXPECT_EQ(png->front().bytes.substr(1, 3), "PNG");
}

TEST(LabelLayoutTest, RefusesALabelWiderThanItsRegionOrCoveringAnother) {
  LabelLayout layout(200, 100);
  LabelRequest request{"kitchen", Eigen::Vector2d(100, 50), 200, 12, 7};
  const std::optional<PlacedLabel> first = layout.Place(request);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->font_size, 12);
  request.max_width = LabelLayout::TextWidth("kitchen", 7) - 1;  // too narrow at every size
  EXPECT_FALSE(layout.Place(request).has_value());
  request.max_width = 200;
  const std::optional<PlacedLabel> second = layout.Place(request);  // same anchor: moved off the first
  ASSERT_TRUE(second.has_value());
  EXPECT_FALSE(Overlap(first->box, second->box));
}

TEST(LabelLayoutTest, ShrinksTheFontToFitTheRegion) {
  LabelLayout layout(400, 100);
  const double width = LabelLayout::TextWidth("bathroom", 9);
  const std::optional<PlacedLabel> placed = layout.Place({"bathroom", Eigen::Vector2d(200, 50), width, 16, 7});
  ASSERT_TRUE(placed.has_value());
  EXPECT_EQ(placed->font_size, 9);
}

}  // namespace
}  // namespace sgplan::render

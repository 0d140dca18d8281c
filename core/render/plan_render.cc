#include "core/render/plan_render.h"

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "core/common/status_macros.h"
#include "core/render/floor_canvas.h"
#include "core/render/label_layout.h"
#include "core/render/text_raster.h"

namespace sgplan::render {
namespace {

constexpr Rgb kPath{20, 60, 200};
constexpr Rgb kStart{0, 160, 60};
constexpr Rgb kGoal{210, 30, 30};
constexpr Rgb kStateChange{240, 140, 0};
constexpr Rgb kRoomText{32, 32, 32};     // #202020, as in the SVG
constexpr Rgb kObjectText{107, 79, 42};  // #6b4f2a
constexpr Rgb kHalo{255, 255, 255};

std::string Escape(absl::string_view text) {
  return absl::StrReplaceAll(text, {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}, {"\"", "&quot;"}});
}

std::string Hex(Rgb c) { return absl::StrFormat("#%02x%02x%02x", c.r, c.g, c.b); }

// Runs of consecutive path indices that lie on `floor`.
std::vector<std::pair<size_t, size_t>> SegmentsOnFloor(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                                       scene::EntityIndex floor) {
  std::vector<std::pair<size_t, size_t>> segments;
  for (size_t i = 0; i < drawing.nodes.size(); ++i) {
    if (scene.node_floor(drawing.nodes[i]) != floor) continue;
    if (!segments.empty() && segments.back().second + 1 == i) {
      segments.back().second = i;
    } else {
      segments.emplace_back(i, i);
    }
  }
  return segments;
}

int StrokeWidth(const FloorCanvas& canvas) { return std::max(2, std::max(canvas.width(), canvas.height()) / 250); }
// The labels' largest font size, in pixels: a picture's labels scale with it.
int LabelFont(const FloorCanvas& canvas) { return std::clamp(std::max(canvas.width(), canvas.height()) / 45, 10, 22); }

// Labels of one floor, placed in priority order: path markers, rooms (largest first), objects.
struct FloorLabels {
  std::vector<std::pair<size_t, std::optional<PlacedLabel>>> markers;  // index into the markers -> label
  std::vector<std::pair<scene::EntityIndex, PlacedLabel>> rooms, objects;
};

struct Marker {
  size_t index;
  Rgb colour;
  int radius;
  std::string text;
};

// Drawn in this order: state changes, then start and goal on top.
std::vector<Marker> MarkersOf(const PlanDrawing& drawing, int stroke) {
  std::vector<Marker> markers;
  for (size_t i = 1; i < drawing.automaton_states.size(); ++i) {
    if (drawing.automaton_states[i] != drawing.automaton_states[i - 1]) {
      markers.push_back({i, kStateChange, stroke * 2,
                         absl::StrCat("q", drawing.automaton_states[i - 1], "\u2192q", drawing.automaton_states[i])});
    }
  }
  if (!drawing.nodes.empty()) {
    markers.push_back({0, kStart, stroke * 3, "start"});
    markers.push_back({drawing.nodes.size() - 1, kGoal, stroke * 3, "goal"});
  }
  return markers;
}

FloorLabels LayOutLabels(const scene::SceneGraph& scene, const PlanDrawing& drawing, scene::EntityIndex floor,
                         const FloorCanvas& canvas, const std::vector<Marker>& markers, int font) {
  LabelLayout layout(canvas.width(), canvas.height());
  FloorLabels labels;
  for (const Marker& m : markers) {
    if (scene.node_floor(drawing.nodes[m.index]) != floor) continue;
    const Eigen::Vector2d p = canvas.PixelOfNode(drawing.nodes[m.index]);
    layout.Reserve({p - Eigen::Vector2d::Constant(m.radius), p + Eigen::Vector2d::Constant(m.radius)});
  }
  for (size_t k = markers.size(); k-- > 0;) {  // start and goal first
    const Marker& m = markers[k];
    if (scene.node_floor(drawing.nodes[m.index]) != floor) continue;
    const Eigen::Vector2d p = canvas.PixelOfNode(drawing.nodes[m.index]);
    const double w = LabelLayout::TextWidth(m.text, font);
    labels.markers.emplace_back(
        k, layout.Place({m.text, p + Eigen::Vector2d(m.radius + 2 + w / 2, -m.radius), 1e9, font, 7}));
  }
  std::reverse(labels.markers.begin(), labels.markers.end());
  std::vector<scene::EntityIndex> rooms;
  for (scene::EntityIndex room : scene.rooms()) {
    if (scene.entity(room).parent == floor && !scene.members(room).empty()) rooms.push_back(room);
  }
  std::stable_sort(rooms.begin(), rooms.end(), [&](scene::EntityIndex a, scene::EntityIndex b) {
    return scene.members(a).size() > scene.members(b).size();
  });
  for (scene::EntityIndex room : rooms) {
    const scene::Entity& e = scene.entity(room);
    const double width = canvas.BoundsOfRoom(room)->width();
    for (const std::string& text : {absl::StrCat(e.name, " (room_", e.id, ")"), absl::StrCat("room_", e.id)}) {
      if (auto placed = layout.Place({text, canvas.PixelOfEntity(room), width, font, 7})) {
        labels.rooms.emplace_back(room, *placed);
        break;
      }
    }
  }
  const int object_font = std::max(7, font * 2 / 3);
  for (scene::EntityIndex object : scene.objects()) {
    if (canvas.FloorOfObject(object) != floor) continue;
    const std::optional<PixelBox> box = canvas.BoxOfObject(object);
    const Eigen::Vector2d anchor = box ? Eigen::Vector2d((box->min.x() + box->max.x()) / 2, box->max.y() + object_font)
                                       : canvas.PixelOfEntity(object) + Eigen::Vector2d(0, object_font);
    if (auto placed = layout.Place({scene.entity(object).name, anchor, 1e9, object_font, 7})) {
      labels.objects.emplace_back(object, *placed);
    }
  }
  return labels;
}

void AppendText(std::string& svg, const PlacedLabel& label, const std::string& fill) {
  absl::StrAppendFormat(&svg, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%d\" text-anchor=\"middle\"%s>%s</text>\n",
                        label.baseline_centre.x(), label.baseline_centre.y(), label.font_size,
                        fill.empty() ? "" : absl::StrCat(" fill=\"", fill, "\""), Escape(label.text));
}

absl::StatusOr<std::string> RenderPng(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                      scene::EntityIndex floor, const FloorCanvas& canvas, const TextRaster& text) {
  RasterImage image = canvas.PaintBase();
  const int stroke = StrokeWidth(canvas);
  for (const auto& [first, last] : SegmentsOnFloor(scene, drawing, floor)) {
    for (size_t i = first; i < last; ++i) {
      const Eigen::Vector2d a = canvas.PixelOfNode(drawing.nodes[i]);
      const Eigen::Vector2d b = canvas.PixelOfNode(drawing.nodes[i + 1]);
      image.DrawLine(static_cast<int>(a.x()), static_cast<int>(a.y()), static_cast<int>(b.x()), static_cast<int>(b.y()),
                     stroke, kPath);
    }
  }
  auto disc = [&](size_t i, Rgb colour, int radius) {
    if (scene.node_floor(drawing.nodes[i]) != floor) return;
    const Eigen::Vector2d p = canvas.PixelOfNode(drawing.nodes[i]);
    image.FillDisc(static_cast<int>(p.x()), static_cast<int>(p.y()), radius, colour);
  };
  for (size_t i = 1; i < drawing.automaton_states.size(); ++i) {
    if (drawing.automaton_states[i] != drawing.automaton_states[i - 1]) disc(i, kStateChange, stroke * 2);
  }
  if (!drawing.nodes.empty()) {
    disc(0, kStart, stroke * 3);
    disc(drawing.nodes.size() - 1, kGoal, stroke * 3);
  }
  // The labels the SVG has, at the same places and sizes.
  const std::vector<Marker> markers = MarkersOf(drawing, stroke);
  const FloorLabels labels = LayOutLabels(scene, drawing, floor, canvas, markers, LabelFont(canvas));
  for (const auto& [object, label] : labels.objects) text.Draw(image, label, kObjectText, kHalo);
  for (const auto& [room, label] : labels.rooms) text.Draw(image, label, kRoomText, kHalo);
  for (const auto& [k, label] : labels.markers) {
    if (label) text.Draw(image, *label, markers[k].colour, kHalo);
  }
  return image.EncodePng();
}

absl::StatusOr<std::string> RenderSvg(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                      scene::EntityIndex floor, const FloorCanvas& canvas) {
  SGPLAN_ASSIGN_OR_RETURN(const std::string base, canvas.PaintBase().EncodePng());
  const int stroke = StrokeWidth(canvas);
  const std::vector<Marker> markers = MarkersOf(drawing, stroke);
  const FloorLabels labels = LayOutLabels(scene, drawing, floor, canvas, markers, LabelFont(canvas));
  const scene::Entity& floor_entity = scene.entity(floor);
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
      "font-family=\"sans-serif\">\n<title>%s floor %s (%d)</title>\n"
      "<image x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" style=\"image-rendering:pixelated\" "
      "href=\"data:image/png;base64,%s\"/>\n",
      canvas.width(), canvas.height(), canvas.width(), canvas.height(), Escape(drawing.title),
      Escape(floor_entity.name), floor_entity.id, canvas.width(), canvas.height(), absl::Base64Escape(base));

  absl::StrAppend(&svg, "<g id=\"objects\" fill=\"#6b4f2a\">\n");
  for (scene::EntityIndex object : scene.objects()) {
    if (canvas.FloorOfObject(object) != floor) continue;
    const scene::Entity& e = scene.entity(object);
    const std::string title = absl::StrFormat("<title>%s (object_%d)</title>", Escape(e.name), e.id);
    if (const std::optional<PixelBox> box = canvas.BoxOfObject(object)) {
      absl::StrAppendFormat(&svg,
                            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill-opacity=\"0.25\" "
                            "stroke=\"#6b4f2a\">%s</rect>\n",
                            box->min.x(), box->min.y(), box->width(), box->height(), title);
    } else {
      const Eigen::Vector2d p = canvas.PixelOfEntity(object);
      absl::StrAppendFormat(&svg, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%d\">%s</circle>\n", p.x(), p.y(), stroke,
                            title);
    }
  }
  for (const auto& [object, label] : labels.objects) AppendText(svg, label, "");
  absl::StrAppend(&svg, "</g>\n<g id=\"rooms\" text-anchor=\"middle\" fill=\"#202020\">\n");
  for (const auto& [room, label] : labels.rooms) {
    const scene::Entity& e = scene.entity(room);
    absl::StrAppendFormat(&svg, "<g><title>%s (room_%d)</title>", Escape(e.name), e.id);
    AppendText(svg, label, "");
    absl::StrAppend(&svg, "</g>\n");
  }
  absl::StrAppend(&svg, "</g>\n");

  absl::StrAppendFormat(&svg,
                        "<g id=\"path\" fill=\"none\" stroke=\"%s\" stroke-width=\"%d\" "
                        "stroke-linejoin=\"round\">\n",
                        Hex(kPath), stroke);
  for (const auto& [first, last] : SegmentsOnFloor(scene, drawing, floor)) {
    absl::StrAppend(&svg, "<polyline points=\"");
    for (size_t i = first; i <= last; ++i) {
      const Eigen::Vector2d p = canvas.PixelOfNode(drawing.nodes[i]);
      absl::StrAppendFormat(&svg, "%.1f,%.1f ", p.x(), p.y());
    }
    absl::StrAppend(&svg, "\"/>\n");
  }
  absl::StrAppend(&svg, "</g>\n<g id=\"markers\" text-anchor=\"middle\">\n");
  for (const auto& [k, label] : labels.markers) {
    const Marker& m = markers[k];
    const Eigen::Vector2d p = canvas.PixelOfNode(drawing.nodes[m.index]);
    absl::StrAppendFormat(&svg, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%d\" fill=\"%s\" stroke=\"white\"/>\n", p.x(),
                          p.y(), m.radius, Hex(m.colour));
    if (label) AppendText(svg, *label, Hex(m.colour));
  }
  absl::StrAppend(&svg, "</g>\n</svg>\n");
  return svg;
}

}  // namespace

absl::StatusOr<std::vector<FloorImage>> RenderPlan(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                                   ImageFormat format) {
  for (size_t i = 0; i < drawing.nodes.size(); ++i) {
    if (drawing.nodes[i] >= scene.num_nodes()) {
      return absl::InvalidArgumentError(absl::StrCat("path node ", drawing.nodes[i], " at index ", i,
                                                     " is not a node of the scene (", scene.num_nodes(), " nodes)"));
    }
  }
  if (!drawing.automaton_states.empty() && drawing.automaton_states.size() != drawing.nodes.size()) {
    return absl::InvalidArgumentError(absl::StrCat("automaton_states has ", drawing.automaton_states.size(),
                                                   " entries for a path of ", drawing.nodes.size(), " nodes"));
  }
  std::unique_ptr<TextRaster> text;
  if (format == ImageFormat::kPng) {
    SGPLAN_ASSIGN_OR_RETURN(text, TextRaster::Open());
  }
  std::vector<FloorImage> images;
  for (scene::EntityIndex floor : scene.floors()) {
    const FloorCanvas canvas(scene, floor);
    FloorImage image;
    image.floor = floor;
    SGPLAN_ASSIGN_OR_RETURN(std::string bytes, format == ImageFormat::kPng
                                                   ? RenderPng(scene, drawing, floor, canvas, *text)
                                                   : RenderSvg(scene, drawing, floor, canvas));
    image.mime_type = format == ImageFormat::kPng ? "image/png" : "image/svg+xml";
    image.bytes = std::move(bytes);
    images.push_back(std::move(image));
  }
  return images;
}

}  // namespace sgplan::render

#include "core/render/plan_render.h"

#include <algorithm>

#include "absl/strings/escaping.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "core/render/floor_canvas.h"

namespace sgplan::render {
namespace {

constexpr Rgb kPath{20, 60, 200};
constexpr Rgb kStart{0, 160, 60};
constexpr Rgb kGoal{210, 30, 30};
constexpr Rgb kStateChange{240, 140, 0};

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

absl::StatusOr<std::string> RenderPng(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                      scene::EntityIndex floor, const FloorCanvas& canvas) {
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
  return image.EncodePng();
}

absl::StatusOr<std::string> RenderSvg(const scene::SceneGraph& scene, const PlanDrawing& drawing,
                                      scene::EntityIndex floor, const FloorCanvas& canvas) {
  absl::StatusOr<std::string> base = canvas.PaintBase().EncodePng();
  if (!base.ok()) return base.status();
  const int stroke = StrokeWidth(canvas);
  const int font = std::max(10, std::max(canvas.width(), canvas.height()) / 70);
  const scene::Entity& floor_entity = scene.entity(floor);
  std::string svg = absl::StrFormat(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" "
      "font-family=\"sans-serif\">\n<title>%s floor %s (%d)</title>\n"
      "<image x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" style=\"image-rendering:pixelated\" "
      "href=\"data:image/png;base64,%s\"/>\n",
      canvas.width(), canvas.height(), canvas.width(), canvas.height(), Escape(drawing.title),
      Escape(floor_entity.name), floor_entity.id, canvas.width(), canvas.height(), absl::Base64Escape(*base));

  absl::StrAppend(&svg, "<g id=\"objects\" fill=\"#6b4f2a\">\n");
  for (scene::EntityIndex object : scene.objects()) {
    scene::EntityIndex room = scene.entity(object).parent;
    const scene::EntityIndex object_floor = room == scene::kNoEntity ? scene::kNoEntity : scene.entity(room).parent;
    if (object_floor != floor) continue;
    const Eigen::Vector2d p = canvas.PixelOfEntity(object);
    absl::StrAppendFormat(&svg, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%d\"><title>%s (object_%d)</title></circle>\n",
                          p.x(), p.y(), stroke, Escape(scene.entity(object).name), scene.entity(object).id);
  }
  absl::StrAppend(&svg, "</g>\n<g id=\"rooms\" text-anchor=\"middle\" fill=\"#202020\">\n");
  for (scene::EntityIndex room : scene.rooms()) {
    if (scene.entity(room).parent != floor || scene.members(room).empty()) continue;
    const Eigen::Vector2d p = canvas.PixelOfEntity(room);
    absl::StrAppendFormat(&svg, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%d\">%s (room_%d)</text>\n", p.x(), p.y(),
                          font, Escape(scene.entity(room).name), scene.entity(room).id);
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
  absl::StrAppend(&svg, "</g>\n<g id=\"markers\">\n");
  auto marker = [&](size_t i, Rgb colour, int radius, const std::string& label) {
    if (scene.node_floor(drawing.nodes[i]) != floor) return;
    const Eigen::Vector2d p = canvas.PixelOfNode(drawing.nodes[i]);
    absl::StrAppendFormat(&svg,
                          "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"%d\" fill=\"%s\" stroke=\"white\"/>"
                          "<text x=\"%.1f\" y=\"%.1f\" font-size=\"%d\" fill=\"%s\">%s</text>\n",
                          p.x(), p.y(), radius, Hex(colour), p.x() + radius + 2, p.y() - radius, font, Hex(colour),
                          Escape(label));
  };
  for (size_t i = 1; i < drawing.automaton_states.size(); ++i) {
    if (drawing.automaton_states[i] != drawing.automaton_states[i - 1]) {
      marker(i, kStateChange, stroke * 2,
             absl::StrCat("q", drawing.automaton_states[i - 1], "\u2192q", drawing.automaton_states[i]));
    }
  }
  if (!drawing.nodes.empty()) {
    marker(0, kStart, stroke * 3, "start");
    marker(drawing.nodes.size() - 1, kGoal, stroke * 3, "goal");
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
  std::vector<FloorImage> images;
  for (scene::EntityIndex floor : scene.floors()) {
    const FloorCanvas canvas(scene, floor);
    FloorImage image;
    image.floor = floor;
    absl::StatusOr<std::string> bytes = format == ImageFormat::kPng ? RenderPng(scene, drawing, floor, canvas)
                                                                    : RenderSvg(scene, drawing, floor, canvas);
    if (!bytes.ok()) return bytes.status();
    image.mime_type = format == ImageFormat::kPng ? "image/png" : "image/svg+xml";
    image.bytes = *std::move(bytes);
    images.push_back(std::move(image));
  }
  return images;
}

}  // namespace sgplan::render

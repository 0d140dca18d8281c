#include "core/render/floor_canvas.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sgplan::render {
namespace {

constexpr Rgb kObstacle{70, 70, 78};
constexpr Rgb kOutside{250, 250, 250};
constexpr Rgb kInflated{200, 200, 205};
constexpr Rgb kFootprint{120, 90, 60};
constexpr Rgb kEdge{185, 185, 192};

Rgb Darken(Rgb c, double f) {
  return {static_cast<uint8_t>(c.r * f), static_cast<uint8_t>(c.g * f), static_cast<uint8_t>(c.b * f)};
}

}  // namespace

Rgb FloorCanvas::RoomColour(uint64_t room_id) {
  // Golden-angle hue walk: neighbouring ids get clearly different hues.
  const double hue = std::fmod(static_cast<double>(room_id) * 137.508, 360.0) / 60.0;
  const double x = 1.0 - std::fabs(std::fmod(hue, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(hue)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  auto pastel = [](double v) { return static_cast<uint8_t>(150 + 100 * v); };
  return {pastel(r), pastel(g), pastel(b)};
}

FloorCanvas::FloorCanvas(const scene::SceneGraph& scene, scene::EntityIndex floor) : scene_(scene), floor_(floor) {
  if (auto grid_index = scene.GridFloorOf(floor)) {
    grid_ = &scene.grid_floors()[*grid_index];
    const int side = std::max({1, grid_->cols, grid_->rows});
    cell_px_ = std::max(1, kMinSide / side);
    width_ = std::max(1, grid_->cols) * cell_px_;
    height_ = std::max(1, grid_->rows) * cell_px_;
    return;
  }
  FitGraphFloor();
}

scene::EntityIndex FloorCanvas::FloorOfObject(scene::EntityIndex object) const {
  const scene::EntityIndex room = scene_.entity(object).parent;
  return room == scene::kNoEntity ? scene::kNoEntity : scene_.entity(room).parent;
}

void FloorCanvas::FitGraphFloor() {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (scene::NodeIndex n : scene_.members(floor_)) {
    lo = lo.cwiseMin(scene_.position(n).head<2>());
    hi = hi.cwiseMax(scene_.position(n).head<2>());
  }
  for (scene::EntityIndex object : scene_.objects()) {
    const scene::Entity& e = scene_.entity(object);
    if (FloorOfObject(object) != floor_ || !(e.size.array() > 0).all()) continue;
    lo = lo.cwiseMin((e.centre - e.size / 2).head<2>());
    hi = hi.cwiseMax((e.centre + e.size / 2).head<2>());
  }
  if (!std::isfinite(lo.x())) lo = hi = Eigen::Vector2d::Zero();
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
  scale_ = (kMaxSide - 2 * kMargin) / std::max(extent.x(), extent.y());
  world_min_ = lo;
  width_ = static_cast<int>(std::ceil(extent.x() * scale_)) + 2 * kMargin + 1;
  height_ = static_cast<int>(std::ceil(extent.y() * scale_)) + 2 * kMargin + 1;
}

Eigen::Vector2d FloorCanvas::PixelOfWorld(const Eigen::Vector3d& p) const {
  if (grid_ != nullptr) {
    // Inverse of the GridFloor cell-centre convention: rows run along x, columns along y.
    const double row = (p.x() - grid_->origin.x()) / grid_->resolution.x();
    const double col = (p.y() - grid_->origin.y()) / grid_->resolution.y();
    return {col * cell_px_, row * cell_px_};
  }
  return {(p.x() - world_min_.x()) * scale_ + kMargin, (p.y() - world_min_.y()) * scale_ + kMargin};
}

Eigen::Vector2d FloorCanvas::PixelOfNode(scene::NodeIndex n) const {
  if (grid_ != nullptr) {
    if (auto cell = scene_.CellOfNode(n)) return {(cell->col + 0.5) * cell_px_, (cell->row + 0.5) * cell_px_};
  }
  return PixelOfWorld(scene_.position(n));
}

Eigen::Vector2d FloorCanvas::PixelOfEntity(scene::EntityIndex e) const {
  const auto members = scene_.members(e);
  if (scene_.entity(e).kind == scene::EntityKind::kRoom && !members.empty()) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (scene::NodeIndex n : members) sum += PixelOfNode(n);
    return sum / static_cast<double>(members.size());
  }
  return PixelOfWorld(scene_.entity(e).centre);
}

std::optional<PixelBox> FloorCanvas::BoundsOfRoom(scene::EntityIndex room) const {
  const auto members = scene_.members(room);
  if (members.empty()) return std::nullopt;
  PixelBox box{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
               Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
  const double half = grid_ != nullptr ? cell_px_ / 2.0 : 0.0;
  for (scene::NodeIndex n : members) {
    const Eigen::Vector2d p = PixelOfNode(n);
    box.min = box.min.cwiseMin(p - Eigen::Vector2d::Constant(half));
    box.max = box.max.cwiseMax(p + Eigen::Vector2d::Constant(half));
  }
  return box;
}

std::optional<PixelBox> FloorCanvas::BoxOfObject(scene::EntityIndex object) const {
  const scene::Entity& e = scene_.entity(object);
  if (grid_ != nullptr || !(e.size.array() > 0).all()) return std::nullopt;
  const Eigen::Vector2d a = PixelOfWorld(e.centre - e.size / 2), b = PixelOfWorld(e.centre + e.size / 2);
  return PixelBox{a.cwiseMin(b), a.cwiseMax(b)};
}

RasterImage FloorCanvas::PaintBase() const {
  RasterImage image(width_, height_, kOutside);
  if (grid_ != nullptr) {
    PaintGrid(image);
  } else {
    PaintGraph(image);
  }
  return image;
}

void FloorCanvas::PaintGrid(RasterImage& image) const {
  auto fill_cell = [&](int row, int col, Rgb colour) {
    for (int dy = 0; dy < cell_px_; ++dy) {
      for (int dx = 0; dx < cell_px_; ++dx) image.Set(col * cell_px_ + dx, row * cell_px_ + dy, colour);
    }
  };
  for (int row = 0; row < grid_->rows; ++row) {
    for (int col = 0; col < grid_->cols; ++col) {
      const size_t cell = static_cast<size_t>(row) * grid_->cols + col;
      const scene::NodeIndex node = grid_->cell_node[cell];
      Rgb colour = kOutside;
      if (node != scene::kNoNode) {
        const scene::EntityIndex room = scene_.node_room(node);
        colour = room == scene::kNoEntity ? kInflated : RoomColour(scene_.entity(room).id);
      } else if (grid_->cell_status[cell] == scene::CellStatus::kObstacle) {
        colour = kObstacle;
      } else if (grid_->cell_status[cell] == scene::CellStatus::kInflated) {
        colour = kInflated;
      }
      fill_cell(row, col, colour);
    }
  }
  for (size_t i = 0; i < grid_->footprint_entity.size(); ++i) {
    for (uint32_t k = grid_->footprint_offsets[i]; k < grid_->footprint_offsets[i + 1]; ++k) {
      const uint32_t cell = grid_->footprint_cells[k];
      fill_cell(static_cast<int>(cell / grid_->cols), static_cast<int>(cell % grid_->cols), kFootprint);
    }
  }
}

// Edges under the places; each place a disc in its room's colour (the room's point cloud); object boxes.
void FloorCanvas::PaintGraph(RasterImage& image) const {
  const auto members = scene_.members(floor_);
  for (scene::NodeIndex n : members) {
    const Eigen::Vector2d a = PixelOfNode(n);
    for (scene::NodeIndex m : scene_.out_targets(n)) {
      if (m < n || scene_.node_floor(m) != floor_) continue;  // each undirected edge once
      const Eigen::Vector2d b = PixelOfNode(m);
      image.DrawLine(static_cast<int>(a.x()), static_cast<int>(a.y()), static_cast<int>(b.x()), static_cast<int>(b.y()),
                     1, kEdge);
    }
  }
  const int radius = std::clamp(static_cast<int>(0.12 * scale_), 2, 6);
  for (scene::NodeIndex n : members) {
    const scene::EntityIndex room = scene_.node_room(n);
    const Eigen::Vector2d p = PixelOfNode(n);
    const Rgb colour = room == scene::kNoEntity ? kInflated : Darken(RoomColour(scene_.entity(room).id), 0.85);
    image.FillDisc(static_cast<int>(p.x()), static_cast<int>(p.y()), radius, colour);
  }
  for (scene::EntityIndex object : scene_.objects()) {
    if (FloorOfObject(object) != floor_) continue;
    const std::optional<PixelBox> box = BoxOfObject(object);
    if (!box) continue;
    const int x0 = static_cast<int>(box->min.x()), y0 = static_cast<int>(box->min.y());
    const int x1 = static_cast<int>(box->max.x()), y1 = static_cast<int>(box->max.y());
    image.DrawLine(x0, y0, x1, y0, 2, kFootprint);
    image.DrawLine(x1, y0, x1, y1, 2, kFootprint);
    image.DrawLine(x1, y1, x0, y1, 2, kFootprint);
    image.DrawLine(x0, y1, x0, y0, 2, kFootprint);
  }
}

}  // namespace sgplan::render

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
    width_ = std::max(1, grid_->cols);
    height_ = std::max(1, grid_->rows);
    return;
  }
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  for (scene::NodeIndex n : scene.members(floor)) {
    lo = lo.cwiseMin(scene.position(n).head<2>());
    hi = hi.cwiseMax(scene.position(n).head<2>());
  }
  if (!std::isfinite(lo.x())) lo = hi = Eigen::Vector2d::Zero();
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(Eigen::Vector2d::Constant(1e-3));
  scale_ = kMaxSide / std::max(extent.x(), extent.y());
  world_min_ = lo;
  width_ = std::max(1, static_cast<int>(std::ceil(extent.x() * scale_)) + 1);
  height_ = std::max(1, static_cast<int>(std::ceil(extent.y() * scale_)) + 1);
}

Eigen::Vector2d FloorCanvas::PixelOfWorld(const Eigen::Vector3d& p) const {
  if (grid_ != nullptr) {
    // Inverse of the GridFloor cell-centre convention: rows run along x, columns along y.
    const double row = (p.x() - grid_->origin.x()) / grid_->resolution.x() - 0.5;
    const double col = (p.y() - grid_->origin.y()) / grid_->resolution.y() - 0.5;
    return {col + 0.5, row + 0.5};
  }
  return {(p.x() - world_min_.x()) * scale_, (p.y() - world_min_.y()) * scale_};
}

Eigen::Vector2d FloorCanvas::PixelOfNode(scene::NodeIndex n) const {
  if (grid_ != nullptr) {
    if (auto cell = scene_.CellOfNode(n)) return {cell->col + 0.5, cell->row + 0.5};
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

RasterImage FloorCanvas::PaintBase() const {
  RasterImage image(width_, height_, kOutside);
  if (grid_ != nullptr) {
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
        image.Set(col, row, colour);
      }
    }
    for (size_t i = 0; i < grid_->footprint_entity.size(); ++i) {
      for (uint32_t k = grid_->footprint_offsets[i]; k < grid_->footprint_offsets[i + 1]; ++k) {
        const uint32_t cell = grid_->footprint_cells[k];
        image.Set(static_cast<int>(cell % grid_->cols), static_cast<int>(cell / grid_->cols), kFootprint);
      }
    }
    return image;
  }
  for (scene::NodeIndex n : scene_.members(floor_)) {
    const scene::EntityIndex room = scene_.node_room(n);
    const Eigen::Vector2d p = PixelOfNode(n);
    const Rgb colour = room == scene::kNoEntity ? kInflated : Darken(RoomColour(scene_.entity(room).id), 0.95);
    image.FillDisc(static_cast<int>(p.x()), static_cast<int>(p.y()), 2, colour);
  }
  return image;
}

}  // namespace sgplan::render

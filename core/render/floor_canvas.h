// Where things of one floor land in its picture: grid floors map a node to its cell (x = col, y = row);
// floors without grid form are fitted into a square of at most kMaxSide pixels by their nodes' extent.
// Also paints the floor's base raster (rooms, obstacles, object footprints).
#ifndef SGPLAN_CORE_RENDER_FLOOR_CANVAS_H_
#define SGPLAN_CORE_RENDER_FLOOR_CANVAS_H_

#include <Eigen/Core>

#include "core/render/raster_image.h"
#include "core/scene/scene_graph.h"

namespace sgplan::render {

class FloorCanvas {
 public:
  static constexpr int kMaxSide = 1200;

  FloorCanvas(const scene::SceneGraph& scene, scene::EntityIndex floor);
  int width() const { return width_; }
  int height() const { return height_; }
  Eigen::Vector2d PixelOfNode(scene::NodeIndex n) const;
  // Centre of an entity's member nodes (rooms), or of its footprint / world centre (objects).
  Eigen::Vector2d PixelOfEntity(scene::EntityIndex e) const;
  RasterImage PaintBase() const;
  // A stable pastel colour per room.
  static Rgb RoomColour(uint64_t room_id);

 private:
  Eigen::Vector2d PixelOfWorld(const Eigen::Vector3d& p) const;

  const scene::SceneGraph& scene_;
  scene::EntityIndex floor_;
  const scene::GridFloor* grid_ = nullptr;
  Eigen::Vector2d world_min_ = Eigen::Vector2d::Zero();
  double scale_ = 1.0;  // pixels per metre, non-grid floors
  int width_ = 1;
  int height_ = 1;
};

}  // namespace sgplan::render

#endif  // SGPLAN_CORE_RENDER_FLOOR_CANVAS_H_

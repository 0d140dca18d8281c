// Where things of one floor land in its picture: grid floors map a node to its cell (x = col, y = row), each
// cell a square of cell_pixels() so that small maps are not drawn a few pixels wide; floors without grid form
// (scene graphs from robots) are fitted into a square of at most kMaxSide pixels, with a margin, by the extent
// of their nodes and object boxes. Also paints the floor's base raster: rooms, obstacles and object footprints
// for grids; edges, places coloured by room and object boxes for graphs.
#ifndef SGPLAN_CORE_RENDER_FLOOR_CANVAS_H_
#define SGPLAN_CORE_RENDER_FLOOR_CANVAS_H_

#include <optional>
#include <utility>

#include <Eigen/Core>

#include "core/render/raster_image.h"
#include "core/scene/scene_graph.h"

namespace sgplan::render {

// An axis-aligned pixel rectangle.
struct PixelBox {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  double width() const { return max.x() - min.x(); }
  double height() const { return max.y() - min.y(); }
};

class FloorCanvas {
 public:
  static constexpr int kMaxSide = 1200;
  static constexpr int kMinSide = 720;  // grids smaller than this are scaled up by whole pixels per cell
  static constexpr int kMargin = 24;    // graph floors: room for markers at the edge

  FloorCanvas(const scene::SceneGraph& scene, scene::EntityIndex floor);
  int width() const { return width_; }
  int height() const { return height_; }
  int cell_pixels() const { return cell_px_; }
  Eigen::Vector2d PixelOfNode(scene::NodeIndex n) const;
  // Centre of an entity's member nodes (rooms), or of its footprint / world centre (objects).
  Eigen::Vector2d PixelOfEntity(scene::EntityIndex e) const;
  // The pixel extent of a room's nodes (cells included); nullopt for a room without nodes.
  std::optional<PixelBox> BoundsOfRoom(scene::EntityIndex room) const;
  // An object's 3-D box seen from above, for objects with a size and no grid footprint.
  std::optional<PixelBox> BoxOfObject(scene::EntityIndex object) const;
  // The floor an object lies on (through its room), kNoEntity if none.
  scene::EntityIndex FloorOfObject(scene::EntityIndex object) const;
  RasterImage PaintBase() const;
  // A stable pastel colour per room.
  static Rgb RoomColour(uint64_t room_id);

 private:
  Eigen::Vector2d PixelOfWorld(const Eigen::Vector3d& p) const;
  void FitGraphFloor();
  void PaintGrid(RasterImage& image) const;
  void PaintGraph(RasterImage& image) const;

  const scene::SceneGraph& scene_;
  scene::EntityIndex floor_;
  const scene::GridFloor* grid_ = nullptr;
  int cell_px_ = 1;
  Eigen::Vector2d world_min_ = Eigen::Vector2d::Zero();
  double scale_ = 1.0;  // pixels per metre, non-grid floors
  int width_ = 1;
  int height_ = 1;
};

}  // namespace sgplan::render

#endif  // SGPLAN_CORE_RENDER_FLOOR_CANVAS_H_

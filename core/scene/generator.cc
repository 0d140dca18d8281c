// Procedural buildings: per floor two bands of rooms along a corridor, 1-cell walls, doors, objects as
// obstacle rectangles with a free margin (so every room stays connected), stairs portals in the corridor.
#include "core/scene/generator.h"

#include <algorithm>
#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/scene/grid_scene_assembly.h"
#include "core/scene/random.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

struct ObjectKind {
  const char* name;
  std::vector<std::string> affordances;
};

struct RoomKind {
  const char* name;
  std::vector<ObjectKind> objects;
};

// The room categories and what may stand in them (built per call: no global state).
std::vector<RoomKind> MakeRoomKinds() {
  return std::vector<RoomKind>{
      {"bedroom",
       {{"bed", {"sleep on", "sit on"}},
        {"wardrobe", {"open", "store"}},
        {"nightstand", {"place on"}},
        {"lamp", {"turn on"}}}},
      {"bathroom",
       {{"toilet", {"use", "clean"}},
        {"sink", {"wash", "clean"}},
        {"bathtub", {"bathe", "clean"}},
        {"towel", {"dry with"}}}},
      {"kitchen",
       {{"refrigerator", {"open", "store"}},
        {"oven", {"cook", "open"}},
        {"sink", {"wash", "clean"}},
        {"counter", {"place on", "cut on"}}}},
      {"living_room",
       {{"couch", {"sit on", "lie on"}},
        {"tv", {"watch", "turn on"}},
        {"coffee_table", {"place on"}},
        {"potted_plant", {"water"}}}},
      {"dining_room",
       {{"dining_table", {"eat at", "place on"}}, {"chair", {"sit on"}}, {"cabinet", {"open", "store"}}}},
      {"office",
       {{"desk", {"work at", "place on"}},
        {"chair", {"sit on"}},
        {"bookshelf", {"take from", "store"}},
        {"laptop", {"use", "turn on"}}}},
      {"storage", {{"shelf", {"store", "take from"}}, {"box", {"open", "carry"}}}},
  };
}

struct Rect {
  int32_t r0, c0, rows, cols;  // top-left cell and extent
  bool Overlaps(const Rect& o, int32_t margin) const {
    return r0 - margin < o.r0 + o.rows && o.r0 < r0 + rows + margin && c0 - margin < o.c0 + o.cols &&
           o.c0 < c0 + cols + margin;
  }
};

// Splits `total` cells into `n` widths of about equal size (+-25%), each >= min_width.
std::vector<int32_t> SplitWidths(Random& rng, int32_t total, int n, int32_t min_width) {
  std::vector<double> weights(n);
  double sum = 0;
  for (double& w : weights) sum += (w = 0.75 + 0.5 * rng.UniformDouble());
  std::vector<int32_t> widths(n);
  int32_t used = 0;
  for (int i = 0; i < n; ++i) {
    widths[i] = std::max(min_width, static_cast<int32_t>(total * weights[i] / sum));
    used += widths[i];
  }
  widths[n - 1] = std::max(min_width, widths[n - 1] + total - used);
  return widths;
}

class FloorGenerator {
 public:
  FloorGenerator(const GeneratorParams& p, const std::vector<RoomKind>& kinds, Random& rng, SceneGraphBuilder& builder,
                 uint64_t& next_id)
      : p_(p), kinds_(kinds), rng_(rng), builder_(builder), next_id_(next_id) {}

  // Lays out one floor; returns its layout and the corridor's stairs cell.
  GridFloorLayout Generate(int floor_index, EntityIndex* corridor_index, uint64_t* corridor_id, uint32_t* stairs_cell) {
    const int top = (p_.rooms_per_floor + 1) / 2, bottom = p_.rooms_per_floor / 2;
    const int32_t band = p_.room_cells, corridor = p_.corridor_cells;
    const int32_t min_width = std::max(8, p_.room_cells * 3 / 4);
    std::vector<int32_t> top_widths(top);
    int32_t interior = 0;
    for (int32_t& w : top_widths) {
      w = static_cast<int32_t>(std::lround(p_.room_cells * (0.75 + 0.5 * rng_.UniformDouble())));
      interior += w;
    }
    interior += top - 1;  // walls between top rooms
    const int32_t rows = 4 + 2 * band + corridor, cols = interior + 2;
    layout_ = GridFloorLayout();
    layout_.rows = rows;
    layout_.cols = cols;
    layout_.resolution = Eigen::Vector2d(p_.resolution, p_.resolution);
    layout_.ground_z = floor_index * p_.floor_height;
    layout_.status.assign(static_cast<size_t>(rows) * cols, CellStatus::kObstacle);
    layout_.room.assign(static_cast<size_t>(rows) * cols, kNoEntity);

    EntitySpec floor_spec;
    floor_spec.entity.kind = EntityKind::kFloor;
    floor_spec.entity.id = next_id_++;
    floor_spec.entity.name = absl::StrCat("floor_", floor_index);
    floor_spec.entity.external_id = floor_index;
    floor_spec.entity.centre =
        Eigen::Vector3d(0.5 * rows * p_.resolution, 0.5 * cols * p_.resolution, layout_.ground_z);
    floor_spec.entity.size = Eigen::Vector3d(rows * p_.resolution, cols * p_.resolution, p_.floor_height);
    floor_id_ = floor_spec.entity.id;
    layout_.floor = builder_.AddEntity(std::move(floor_spec));

    // Corridor: full width, between the bands.
    const Rect corridor_rect{2 + band, 1, corridor, interior};
    const EntityIndex corridor_room = AddRoom("corridor", corridor_rect);
    *corridor_index = corridor_room;
    *corridor_id = builder_.entity_spec(corridor_room).entity.id;
    Fill(corridor_rect, corridor_room);

    // Bands of rooms above and below, each with a door to the corridor and maybe one to its neighbour.
    for (int side = 0; side < 2; ++side) {
      const int n = side == 0 ? top : bottom;
      if (n == 0) continue;
      const std::vector<int32_t> widths = side == 0 ? top_widths : SplitWidths(rng_, interior - (n - 1), n, min_width);
      const int32_t r0 = side == 0 ? 1 : 3 + band + corridor;
      const int32_t door_row = side == 0 ? 1 + band : 2 + band + corridor;
      int32_t c0 = 1;
      EntityIndex previous = kNoEntity;
      for (int i = 0; i < n; ++i) {
        const Rect rect{r0, c0, band, widths[i]};
        const RoomKind& kind = kinds_[rng_.UniformInt(0, static_cast<int64_t>(kinds_.size()) - 1)];
        const EntityIndex room = AddRoom(kind.name, rect);
        Fill(rect, room);
        Connect(room, corridor_room);
        const int32_t door = std::clamp(p_.room_cells / 5, 2, std::max(2, rect.cols - 2));
        const int32_t dc = static_cast<int32_t>(rng_.UniformInt(rect.c0, rect.c0 + rect.cols - door));
        Fill(Rect{door_row, dc, 1, door}, room);
        if (previous != kNoEntity && rng_.Bernoulli(0.5)) {
          const int32_t dr = static_cast<int32_t>(rng_.UniformInt(rect.r0, rect.r0 + rect.rows - door));
          Fill(Rect{dr, c0 - 1, door, 1}, room);
          Connect(room, previous);
        }
        PlaceObjects(kind, room, rect);
        previous = room;
        c0 += widths[i] + 1;
      }
    }
    *stairs_cell = static_cast<uint32_t>((corridor_rect.r0 + corridor / 2) * cols + 2);
    return std::move(layout_);
  }

 private:
  EntityIndex AddRoom(const char* name, const Rect& rect) {
    EntitySpec spec;
    spec.entity.kind = EntityKind::kRoom;
    spec.entity.id = next_id_++;
    spec.entity.name = name;
    spec.entity.centre = CentreOf(rect, 0.0);
    spec.entity.size = Eigen::Vector3d(rect.rows * p_.resolution, rect.cols * p_.resolution, p_.floor_height);
    spec.parent_id = floor_id_;
    return builder_.AddEntity(std::move(spec));
  }

  void Connect(EntityIndex a, EntityIndex b) {
    builder_.mutable_entity_spec(a).connected_ids.push_back(builder_.entity_spec(b).entity.id);
  }

  Eigen::Vector3d CentreOf(const Rect& rect, double z_offset) const {
    return Eigen::Vector3d((rect.r0 + 0.5 * rect.rows) * p_.resolution, (rect.c0 + 0.5 * rect.cols) * p_.resolution,
                           layout_.ground_z + z_offset);
  }

  void Fill(const Rect& rect, EntityIndex room) {
    for (int32_t r = rect.r0; r < rect.r0 + rect.rows; ++r) {
      const size_t base = static_cast<size_t>(r) * layout_.cols;
      std::fill(layout_.status.begin() + base + rect.c0, layout_.status.begin() + base + rect.c0 + rect.cols,
                CellStatus::kFree);
      std::fill(layout_.room.begin() + base + rect.c0, layout_.room.begin() + base + rect.c0 + rect.cols, room);
    }
  }

  // Objects are obstacle rectangles >= 2 cells from the walls and >= 2 from each other, so the free space of
  // the room stays connected around them.
  void PlaceObjects(const RoomKind& kind, EntityIndex room, const Rect& rect) {
    const int count = static_cast<int>(rng_.UniformInt(0, 2 * p_.objects_per_room));
    const int32_t max_side = std::max(2, p_.room_cells / 6);
    std::vector<Rect> placed;
    for (int k = 0; k < count; ++k) {
      const ObjectKind& object = kind.objects[rng_.UniformInt(0, static_cast<int64_t>(kind.objects.size()) - 1)];
      const int32_t h = static_cast<int32_t>(rng_.UniformInt(2, max_side));
      const int32_t w = static_cast<int32_t>(rng_.UniformInt(2, max_side));
      if (rect.rows < h + 4 || rect.cols < w + 4) continue;
      for (int attempt = 0; attempt < 20; ++attempt) {
        const Rect o{static_cast<int32_t>(rng_.UniformInt(rect.r0 + 2, rect.r0 + rect.rows - 2 - h)),
                     static_cast<int32_t>(rng_.UniformInt(rect.c0 + 2, rect.c0 + rect.cols - 2 - w)), h, w};
        if (std::any_of(placed.begin(), placed.end(), [&](const Rect& p) { return p.Overlaps(o, 2); })) continue;
        placed.push_back(o);
        EntitySpec spec;
        spec.entity.kind = EntityKind::kObject;
        spec.entity.id = next_id_++;
        spec.entity.name = object.name;
        spec.entity.affordances = object.affordances;
        spec.entity.centre = CentreOf(o, 0.5);
        spec.entity.size = Eigen::Vector3d(h * p_.resolution, w * p_.resolution, 0.8);
        spec.parent_id = builder_.entity_spec(room).entity.id;
        layout_.footprint_entity.push_back(builder_.AddEntity(std::move(spec)));
        for (int32_t r = o.r0; r < o.r0 + h; ++r) {
          for (int32_t c = o.c0; c < o.c0 + w; ++c) {
            const uint32_t cell = static_cast<uint32_t>(r * layout_.cols + c);
            layout_.status[cell] = CellStatus::kObstacle;
            layout_.footprint_cells.push_back(cell);
          }
        }
        layout_.footprint_offsets.push_back(static_cast<uint32_t>(layout_.footprint_cells.size()));
        break;
      }
    }
  }

  const GeneratorParams& p_;
  const std::vector<RoomKind>& kinds_;
  Random& rng_;
  SceneGraphBuilder& builder_;
  uint64_t& next_id_;
  uint64_t floor_id_ = 0;
  GridFloorLayout layout_;
};

}  // namespace

GeneratorParams GeneratorParams::ForNodeCount(uint64_t nodes, int floors, uint64_t seed) {
  GeneratorParams p;
  p.seed = seed;
  p.floors = std::max(1, floors);
  const double per_floor = static_cast<double>(nodes) / p.floors;
  p.room_cells = static_cast<int>(std::clamp(std::sqrt(per_floor / 12.0), 10.0, 200.0));
  p.corridor_cells = std::max(4, p.room_cells / 4);
  // Each pair of rooms (one per band) covers about room_cells * (2 * room_cells + corridor) cells.
  const double per_pair = static_cast<double>(p.room_cells) * (2.0 * p.room_cells + p.corridor_cells);
  p.rooms_per_floor = std::max(1, static_cast<int>(std::lround(2.0 * per_floor / per_pair)));
  return p;
}

GeneratorParams DemoSceneParams() {
  GeneratorParams p;
  p.seed = 2024;
  p.floors = 2;
  p.rooms_per_floor = 5;
  p.room_cells = 38;
  p.corridor_cells = 10;
  p.objects_per_room = 3;
  p.resolution = 0.1;
  return p;
}

absl::StatusOr<SceneGraph> DemoScene() {
  absl::StatusOr<SceneGraph> g = GenerateBuilding(DemoSceneParams());
  return g;
}

absl::StatusOr<SceneGraph> GenerateBuilding(const GeneratorParams& p) {
  auto bad = [](const char* name, auto value, const char* range) {
    return absl::InvalidArgumentError(absl::StrCat("generator parameter ", name, " = ", value, " must be ", range));
  };
  if (p.floors < 1 || p.floors > 1000) return bad("floors", p.floors, "in [1, 1000]");
  if (p.rooms_per_floor < 1 || p.rooms_per_floor > 100000)
    return bad("rooms_per_floor", p.rooms_per_floor, "in [1, 100000]");
  if (p.room_cells < 8 || p.room_cells > 4000) return bad("room_cells", p.room_cells, "in [8, 4000]");
  if (p.corridor_cells < 3 || p.corridor_cells > 4000) return bad("corridor_cells", p.corridor_cells, "in [3, 4000]");
  if (p.objects_per_room < 0 || p.objects_per_room > 100)
    return bad("objects_per_room", p.objects_per_room, "in [0, 100]");
  if (!(p.resolution > 0) || !std::isfinite(p.resolution)) return bad("resolution", p.resolution, "positive");
  if (!(p.floor_height > 0) || !std::isfinite(p.floor_height)) return bad("floor_height", p.floor_height, "positive");
  if (!(p.stairs_cost > 0) || !std::isfinite(p.stairs_cost)) return bad("stairs_cost", p.stairs_cost, "positive");
  if (!(p.default_reach_distance >= 0) || !std::isfinite(p.default_reach_distance)) {
    return bad("default_reach_distance", p.default_reach_distance, ">= 0");
  }
  const double cells_per_floor = (4.0 + 2.0 * p.room_cells + p.corridor_cells) *
                                 (2.0 + ((p.rooms_per_floor + 1) / 2) * (1.25 * p.room_cells + 2.0));
  if (cells_per_floor * p.floors > 4.0e9 || cells_per_floor > 2.0e9) {
    return absl::InvalidArgumentError(absl::StrCat("generator parameters give about ", cells_per_floor * p.floors,
                                                   " cells; at most 4e9 in all and 2e9 per floor"));
  }
  Random rng(p.seed);
  SceneGraphBuilder builder;
  builder.set_name(absl::StrCat("generated-s", p.seed, "-f", p.floors, "-r", p.rooms_per_floor));
  builder.set_default_reach_distance(p.default_reach_distance);
  uint64_t next_id = 1;
  std::vector<GridFloorLayout> layouts;
  std::vector<uint64_t> corridor_ids;
  std::vector<EntityIndex> corridor_rooms;
  std::vector<uint32_t> stairs_cells;
  const std::vector<RoomKind> kinds = MakeRoomKinds();
  for (int f = 0; f < p.floors; ++f) {
    FloorGenerator generator(p, kinds, rng, builder, next_id);
    uint64_t corridor_id = 0;
    EntityIndex corridor_room = kNoEntity;
    uint32_t stairs_cell = 0;
    layouts.push_back(generator.Generate(f, &corridor_room, &corridor_id, &stairs_cell));
    corridor_ids.push_back(corridor_id);
    corridor_rooms.push_back(corridor_room);
    stairs_cells.push_back(stairs_cell);
  }
  // Stairs: corridor to corridor between consecutive floors; the rooms are connected too.
  std::vector<StairsLink> stairs;
  for (int f = 0; f + 1 < p.floors; ++f) {
    stairs.push_back(StairsLink{static_cast<size_t>(f), stairs_cells[f], static_cast<size_t>(f + 1),
                                stairs_cells[f + 1], p.stairs_cost});
  }
  for (int f = 0; f + 1 < p.floors; ++f) {
    builder.mutable_entity_spec(corridor_rooms[f]).connected_ids.push_back(corridor_ids[f + 1]);
  }
  return AssembleGridScene(std::move(builder), std::move(layouts), stairs);
}

}  // namespace sgplan::scene

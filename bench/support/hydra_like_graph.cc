#include "bench/support/hydra_like_graph.h"

#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace sgplan::bench {
namespace {

constexpr int kRoomSide = 20;     // places per room side
constexpr int kLevels = 2;        // place heights
constexpr double kSpacing = 0.5;  // metres between places

uint64_t Symbol(char category, uint64_t index) { return (static_cast<uint64_t>(category) << 56) | index; }

// Attributes every node carries in Spark-DSG's output, so that the text is as heavy as the real thing.
constexpr char kCommon[] =
    R"("bounding_box":{"max":[0.0,0.0,0.0],"min":[0.0,0.0,0.0],"type":"INVALID","world_P_center":[0.0,0.0,0.0],)"
    R"("world_R_center":{"w":1.0,"x":0.0,"y":0.0,"z":0.0}},"color":[0,0,0],"last_update_time_ns":44505039684,)";

class Writer {
 public:
  explicit Writer(uint64_t seed) : rng_(seed) {}
  void Node(uint64_t id, int layer, const std::string& attributes) {
    absl::StrAppend(&nodes_, nodes_.empty() ? "" : ",", R"({"attributes":{)", attributes, R"(},"id":)", id,
                    R"(,"layer":)", layer, "}");
  }
  void Edge(uint64_t a, uint64_t b) {
    absl::StrAppendFormat(&edges_,
                          R"(%s{"info":{"type":"EdgeAttributes","weight":%.6f,"weighted":true},)"
                          R"("source":%d,"target":%d})",
                          edges_.empty() ? "" : ",", Uniform(-3.0, 7.0), a, b);
    ++edge_count_;
  }
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  std::string Finish() {
    return absl::StrCat(R"({"directed":false,"edges":[)", edges_, R"(],"layer_ids":[2,3,4,5],"mesh_edges":[],)",
                        R"("mesh_layer_id":1,"multigraph":false,"nodes":[)", nodes_, "]}");
  }
  uint64_t edge_count() const { return edge_count_; }

 private:
  std::mt19937_64 rng_;
  std::string nodes_, edges_;
  uint64_t edge_count_ = 0;
};

std::string Point(double x, double y, double z) { return absl::StrFormat("[%.6f,%.6f,%.6f]", x, y, z); }

}  // namespace

std::string HydraLikeGraphJson(uint64_t places, uint64_t seed, HydraLikeCounts* counts) {
  const uint64_t per_room = kRoomSide * kRoomSide * kLevels;
  const uint64_t rooms = std::max<uint64_t>(1, (places + per_room - 1) / per_room);
  const uint64_t rooms_x = static_cast<uint64_t>(std::ceil(std::sqrt(static_cast<double>(rooms))));
  const uint64_t side_x = rooms_x * kRoomSide;
  Writer w(seed);
  *counts = {};
  w.Node(Symbol('B', 0), 5,
         absl::StrCat(kCommon, R"j("name":"B(0)","position":[0.0,0.0,3.0],)j",
                      R"("semantic_label":22,"type":"SemanticNodeAttributes")"));
  auto place_index = [&](uint64_t gx, uint64_t gy, int level) { return (gy * side_x + gx) * kLevels + level; };
  for (uint64_t r = 0; r < rooms; ++r) {
    const double cx = (r % rooms_x + 0.5) * kRoomSide * kSpacing, cy = (r / rooms_x + 0.5) * kRoomSide * kSpacing;
    w.Node(Symbol('R', r), 4,
           absl::StrCat(kCommon, R"j("name":"R()j", r, R"j()","position":)j", Point(cx, cy, 2.0),
                        R"(,"semantic_label":21,"type":"RoomNodeAttributes")"));
    w.Edge(Symbol('B', 0), Symbol('R', r));
    if (r % rooms_x + 1 < rooms_x && r + 1 < rooms) w.Edge(Symbol('R', r), Symbol('R', r + 1));
    ++counts->rooms;
    for (int dy = 0; dy < kRoomSide; ++dy) {
      for (int dx = 0; dx < kRoomSide; ++dx) {
        const uint64_t gx = (r % rooms_x) * kRoomSide + dx, gy = (r / rooms_x) * kRoomSide + dy;
        for (int level = 0; level < kLevels; ++level) {
          const uint64_t p = place_index(gx, gy, level);
          const std::string position =
              Point(gx * kSpacing + w.Uniform(-0.05, 0.05), gy * kSpacing + w.Uniform(-0.05, 0.05), 0.6 + 0.8 * level);
          w.Node(Symbol('p', p), 3,
                 absl::StrCat(kCommon, R"("distance":)", w.Uniform(0.3, 1.8),
                              R"(,"is_active":false,"name":"","num_basis_points":3,"pcl_mesh_connections":[0,0,3],)",
                              R"("position":)", position, R"(,"semantic_label":0,"type":"PlaceNodeAttributes",)",
                              R"("voxblox_mesh_connections":[{"block":[-10,-2,1],"vertex":671,"voxel_pos":)", position,
                              "}]"));
          w.Edge(Symbol('R', r), Symbol('p', p));
          if (gx > 0) w.Edge(Symbol('p', p), Symbol('p', place_index(gx - 1, gy, level)));
          if (gy > 0) w.Edge(Symbol('p', p), Symbol('p', place_index(gx, gy - 1, level)));
          if (level > 0 && (gx + gy) % 4 == 0) w.Edge(Symbol('p', p), Symbol('p', place_index(gx, gy, level - 1)));
          ++counts->places;
        }
        if ((dx * 7 + dy * 3) % 50 == 0) {  // an object every ~50 cells, next to its place
          const uint64_t o = counts->objects++;
          const double x = gx * kSpacing + 0.2, y = gy * kSpacing + 0.2;
          w.Node(Symbol('O', o), 2,
                 absl::StrCat(R"("bounding_box":{"max":)", Point(x + 0.4, y + 0.4, 1.0), R"(,"min":)",
                              Point(x - 0.2, y - 0.2, 0.2), R"(,"type":"AABB","world_P_center":)", Point(x, y, 0.6),
                              R"j(},"color":[219,128,223],"name":"O()j", o, R"j()","position":)j", Point(x, y, 0.6),
                              R"(,"registered":false,"semantic_label":)", 1 + o % 20,
                              R"(,"type":"ObjectNodeAttributes")"));
          w.Edge(Symbol('O', o), Symbol('p', place_index(gx, gy, 0)));
        }
        if ((dx + dy) % 10 == 0) {  // the robot's trajectory
          const uint64_t a = counts->agents++;
          w.Node(Symbol('a', a), 2,
                 absl::StrCat(R"("dbow_ids":null,"dbow_values":null,"last_update_time_ns":0,"position":)",
                              Point(gx * kSpacing, gy * kSpacing, 1.2), R"(,"type":"AgentNodeAttributes")"));
          if (a > 0) w.Edge(Symbol('a', a - 1), Symbol('a', a));
        }
      }
    }
  }
  counts->edges = w.edge_count();
  return w.Finish();
}

}  // namespace sgplan::bench

// The Spark-DSG JSON serialisation (what Hydra saves as dsg.json), read into plain records: the nodes of the
// layers sgplan uses (places, objects, rooms, buildings; agent poses and other kinds are counted and skipped)
// and all edges. Only the file's syntax is checked here — what the records mean is spark_dsg_import's job.
//
// Parsing is nlohmann-json's SAX interface (spark_dsg_sax.h): no DOM of the file is ever built; the input
// size and the nesting depth are bounded.
#ifndef SGPLAN_CORE_SCENE_SPARK_DSG_FORMAT_H_
#define SGPLAN_CORE_SCENE_SPARK_DSG_FORMAT_H_

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sgplan::scene {

// A Spark-DSG NodeSymbol: category character in the top byte, index in the low 56 bits. Printed "p(12)" as
// Spark-DSG does when the top byte is a letter, else as the plain number.
std::string FormatNodeSymbol(uint64_t symbol);

// In layer order: an edge's two kinds, sorted, say what it relates (place-room, room-floor, ...).
enum class DsgNodeKind : uint8_t { kPlace, kObject, kRoom, kFloor, kBuilding };

struct DsgNode {
  uint64_t id = 0;
  size_t file_index = 0;  // position in the file's "nodes" array, for messages
  DsgNodeKind kind = DsgNodeKind::kPlace;
  int layer = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double distance = 0.0;        // places: clearance to the nearest obstacle, metres
  int64_t semantic_label = -1;  // -1 when absent
  std::string name;             // may be empty
  bool has_box = false;         // objects: a valid axis-aligned bounding box
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d box_max = Eigen::Vector3d::Zero();
};

struct DsgEdge {
  uint64_t source = 0;
  uint64_t target = 0;
  size_t file_index = 0;
};

struct DsgFile {
  std::vector<DsgNode> nodes;         // file order
  std::vector<DsgEdge> edges;         // file order ("edges" only; "mesh_edges" link to the mesh and are skipped)
  size_t agent_nodes = 0;             // AgentNodeAttributes: the robot's trajectory
  size_t other_nodes = 0;             // attribute types sgplan does not map
  std::vector<uint64_t> skipped_ids;  // ids of those nodes: edges to them are not dangling
};

struct DsgParseLimits {
  size_t max_bytes = size_t{1} << 30;  // 1 GiB
  int max_depth = 32;                  // the format nests 5 deep
};

// True when `bytes` looks like a Spark-DSG file (a JSON object with "nodes" and "layer_ids" or "edges" near the
// start): cheap content detection, no full parse.
bool LooksLikeSparkDsgJson(absl::string_view bytes);

// InvalidArgument naming `source` and the node (by NodeSymbol and array index) or edge on: bytes that are not
// JSON (with the byte offset), JSON that is not a scene graph (no "nodes"/"edges" arrays), a node without
// an id, a layer or a type, a place/object/room without a 3-number position or a non-finite one (Spark-DSG writes
// NaN as null), a place without a finite clearance, an edge without source/target; over the limits.
absl::StatusOr<DsgFile> ParseSparkDsgJson(absl::string_view bytes, absl::string_view source,
                                          const DsgParseLimits& limits = {});

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SPARK_DSG_FORMAT_H_

// The Spark-DSG -> SceneGraph mapping. Records are addressed by their index in DsgFile::nodes; entity ids are
// handed out in order (floors, rooms, objects) starting at 1, as the other importers keep them small.
#include "core/scene/spark_dsg_import.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

constexpr uint32_t kNone = UINT32_MAX;
// Two places at one position still get a positive edge cost.
constexpr double kMinEdgeCost = 1e-6;

std::string Describe(const DsgNode& node) {
  return absl::StrCat("node ", FormatNodeSymbol(node.id), " (nodes[", node.file_index, "])");
}

int64_t ExternalId(uint64_t symbol) {
  return symbol <= static_cast<uint64_t>(std::numeric_limits<int64_t>::max()) ? static_cast<int64_t>(symbol) : -1;
}

std::string NameOf(const DsgNode& node, const LabelNames& labels) {
  if (auto it = labels.find(node.semantic_label); it != labels.end()) return it->second;
  return node.name.empty() ? FormatNodeSymbol(node.id) : node.name;
}

double DistanceToBox(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

// The relations the edges state, between record indices.
struct EdgeRelations {
  std::vector<std::pair<uint32_t, uint32_t>> place_links;
  std::vector<std::pair<uint32_t, uint32_t>> room_links;
  std::vector<uint32_t> room_of_place;                  // per record (places only): record of its room, or kNone
  std::vector<uint32_t> building_of_room;               // per record (rooms only)
  std::vector<uint32_t> floor_of_room;                  // per record (rooms only): a floors layer's room-floor edge
  std::vector<std::vector<uint32_t>> places_of_object;  // per record (objects only)
  uint64_t dangling = 0;
  std::string first_dangling;  // for the log
};

absl::StatusOr<absl::flat_hash_map<uint64_t, uint32_t>> IndexRecords(const DsgFile& file, absl::string_view source) {
  absl::flat_hash_map<uint64_t, uint32_t> index;
  index.reserve(file.nodes.size());
  for (uint32_t r = 0; r < file.nodes.size(); ++r) {
    auto [it, inserted] = index.try_emplace(file.nodes[r].id, r);
    if (!inserted) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": ", Describe(file.nodes[r]), " has the id of nodes[",
                                                     file.nodes[it->second].file_index, "]"));
    }
  }
  const absl::flat_hash_set<uint64_t> skipped(file.skipped_ids.begin(), file.skipped_ids.end());
  for (uint64_t id : file.skipped_ids) {
    if (index.contains(id)) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": node ", FormatNodeSymbol(id), " appears twice (also as a skipped agent/other node)"));
    }
  }
  if (skipped.size() != file.skipped_ids.size()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": an agent/other node id appears twice"));
  }
  return index;
}

EdgeRelations RelateEdges(const DsgFile& file, const absl::flat_hash_map<uint64_t, uint32_t>& index) {
  EdgeRelations rel;
  const size_t n = file.nodes.size();
  rel.room_of_place.assign(n, kNone);
  rel.building_of_room.assign(n, kNone);
  rel.floor_of_room.assign(n, kNone);
  rel.places_of_object.resize(n);
  const absl::flat_hash_set<uint64_t> skipped(file.skipped_ids.begin(), file.skipped_ids.end());
  for (const DsgEdge& edge : file.edges) {
    const auto a = index.find(edge.source);
    const auto b = index.find(edge.target);
    if (a == index.end() || b == index.end()) {
      const uint64_t missing = a == index.end() ? edge.source : edge.target;
      if (skipped.contains(missing)) continue;  // e.g. agent poses: not part of the building
      if (rel.dangling++ == 0) {
        rel.first_dangling = absl::StrCat("edges[", edge.file_index, "] (", FormatNodeSymbol(edge.source), " - ",
                                          FormatNodeSymbol(edge.target), ") names ", FormatNodeSymbol(missing),
                                          ", which is not in the file");
      }
      continue;
    }
    uint32_t u = a->second, v = b->second;
    DsgNodeKind ku = file.nodes[u].kind, kv = file.nodes[v].kind;
    if (ku > kv) {
      std::swap(u, v);
      std::swap(ku, kv);
    }
    if (ku == DsgNodeKind::kPlace && kv == DsgNodeKind::kPlace) {
      if (u != v) rel.place_links.emplace_back(u, v);
    } else if (ku == DsgNodeKind::kPlace && kv == DsgNodeKind::kObject) {
      rel.places_of_object[v].push_back(u);
    } else if (ku == DsgNodeKind::kPlace && kv == DsgNodeKind::kRoom) {
      if (rel.room_of_place[u] == kNone) rel.room_of_place[u] = v;  // a place has one room: the first edge's
    } else if (ku == DsgNodeKind::kRoom && kv == DsgNodeKind::kRoom) {
      if (u != v) rel.room_links.emplace_back(u, v);
    } else if (ku == DsgNodeKind::kRoom && kv == DsgNodeKind::kBuilding) {
      if (rel.building_of_room[u] == kNone) rel.building_of_room[u] = v;
    } else if (ku == DsgNodeKind::kRoom && kv == DsgNodeKind::kFloor) {
      if (rel.floor_of_room[u] == kNone) rel.floor_of_room[u] = v;
    }
  }
  return rel;
}

class Assembler {
 public:
  Assembler(const DsgFile& file, const EdgeRelations& rel, const SparkDsgImportOptions& options)
      : file_(file),
        rel_(rel),
        options_(options),
        entity_of_record_(file.nodes.size(), kNoEntity),
        node_of_record_(file.nodes.size(), kNoNode),
        floor_of_record_(file.nodes.size(), kNoEntity) {}

  absl::StatusOr<SceneGraph> Run(absl::string_view source);

 private:
  EntitySpec SpecFor(const DsgNode& record, EntityKind kind, uint64_t parent_id) {
    EntitySpec spec;
    spec.entity.id = next_id_++;
    spec.entity.kind = kind;
    spec.entity.name = NameOf(record, options_.label_names);
    spec.entity.centre = record.position;
    spec.entity.external_id = ExternalId(record.id);
    spec.parent_id = parent_id;
    return spec;
  }
  void AddFloors();
  // A room's floor: its room-floor edge, else the floor at its height (a floors layer), else its building's.
  EntityIndex FloorOfRoom(uint32_t room_record) const;
  // With a floors layer: the highest floor at or below `z` (the lowest when none is); else the first floor.
  EntityIndex FloorAtHeight(double z) const;
  void AddRooms();
  absl::Status AddPlaces(absl::string_view source);
  void AddPlaceEdges();
  void AddObjects();
  EntityIndex RoomNearest(const DsgNode& object) const;

  const DsgFile& file_;
  const EdgeRelations& rel_;
  const SparkDsgImportOptions& options_;
  SceneGraphBuilder builder_;
  uint64_t next_id_ = 1;
  std::vector<EntityIndex> entity_of_record_;
  std::vector<NodeIndex> node_of_record_;
  std::vector<EntityIndex> floor_of_record_;  // rooms: their floor
  EntityIndex first_floor_ = kNoEntity;
  std::vector<std::pair<double, EntityIndex>> floor_levels_;  // a floors layer's floors by height, lowest first
  uint64_t dropped_places_ = 0;
};

void Assembler::AddFloors() {
  // A floors layer (FloorNodeAttributes) gives the floors, lowest first; else each building is one floor.
  std::vector<uint32_t> floors;
  for (uint32_t r = 0; r < file_.nodes.size(); ++r) {
    if (file_.nodes[r].kind == DsgNodeKind::kFloor) floors.push_back(r);
  }
  std::stable_sort(floors.begin(), floors.end(),
                   [&](uint32_t a, uint32_t b) { return file_.nodes[a].position.z() < file_.nodes[b].position.z(); });
  for (uint32_t r : floors) {
    entity_of_record_[r] = builder_.AddEntity(SpecFor(file_.nodes[r], EntityKind::kFloor, 0));
    floor_levels_.emplace_back(file_.nodes[r].position.z(), entity_of_record_[r]);
  }
  if (!floors.empty()) {
    first_floor_ = floor_levels_.front().second;
    return;
  }
  for (uint32_t r = 0; r < file_.nodes.size(); ++r) {
    if (file_.nodes[r].kind != DsgNodeKind::kBuilding) continue;
    entity_of_record_[r] = builder_.AddEntity(SpecFor(file_.nodes[r], EntityKind::kFloor, 0));
    if (first_floor_ == kNoEntity) first_floor_ = entity_of_record_[r];
  }
  if (first_floor_ != kNoEntity) return;
  EntitySpec floor;  // no building in the graph: one floor holds everything
  floor.entity.id = next_id_++;
  floor.entity.kind = EntityKind::kFloor;
  floor.entity.name = "floor";
  first_floor_ = builder_.AddEntity(std::move(floor));
}

EntityIndex Assembler::FloorAtHeight(double z) const {
  EntityIndex floor = first_floor_;
  for (const auto& [level, entity] : floor_levels_) {
    if (level <= z) floor = entity;
  }
  return floor;
}

EntityIndex Assembler::FloorOfRoom(uint32_t room_record) const {
  if (const uint32_t f = rel_.floor_of_room[room_record]; f != kNone) return entity_of_record_[f];
  if (!floor_levels_.empty()) return FloorAtHeight(file_.nodes[room_record].position.z());
  const uint32_t building = rel_.building_of_room[room_record];
  return building == kNone ? first_floor_ : entity_of_record_[building];
}

void Assembler::AddRooms() {
  for (uint32_t r = 0; r < file_.nodes.size(); ++r) {
    if (file_.nodes[r].kind != DsgNodeKind::kRoom) continue;
    const EntityIndex floor = FloorOfRoom(r);
    entity_of_record_[r] =
        builder_.AddEntity(SpecFor(file_.nodes[r], EntityKind::kRoom, builder_.entity_spec(floor).entity.id));
    floor_of_record_[r] = floor;
  }
  for (const auto& [a, b] : rel_.room_links) {
    builder_.mutable_entity_spec(entity_of_record_[a])
        .connected_ids.push_back(builder_.entity_spec(entity_of_record_[b]).entity.id);
  }
}

absl::Status Assembler::AddPlaces(absl::string_view source) {
  common::DenseHugeVector<uint64_t> symbols;
  size_t places = 0;
  for (uint32_t r = 0; r < file_.nodes.size(); ++r) {
    const DsgNode& place = file_.nodes[r];
    if (place.kind != DsgNodeKind::kPlace) continue;
    ++places;
    if (place.distance < options_.robot_radius) {
      ++dropped_places_;
      continue;
    }
    const uint32_t room_record = rel_.room_of_place[r];
    const EntityIndex room = room_record == kNone ? kNoEntity : entity_of_record_[room_record];
    const EntityIndex floor = room == kNoEntity ? FloorAtHeight(place.position.z()) : floor_of_record_[room_record];
    node_of_record_[r] = builder_.AddNode(place.position, floor, room);
    symbols.push_back(place.id);
  }
  if (places == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": the graph has no places (layer 3 PlaceNodeAttributes): nothing to plan on"));
  }
  if (symbols.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": robot_radius ", options_.robot_radius, " m drops all ",
                                                   places, " places (clearance below it)"));
  }
  builder_.SetNodeExternalIds(std::move(symbols));
  return absl::OkStatus();
}

void Assembler::AddPlaceEdges() {
  builder_.ReserveEdges(2 * rel_.place_links.size());
  absl::flat_hash_set<std::pair<EntityIndex, EntityIndex>> crossings;
  for (const auto& [a, b] : rel_.place_links) {
    const NodeIndex u = node_of_record_[a], v = node_of_record_[b];
    if (u == kNoNode || v == kNoNode) continue;  // a dropped place
    builder_.AddUndirectedEdge(u, v,
                               std::max(kMinEdgeCost, (file_.nodes[a].position - file_.nodes[b].position).norm()));
    const uint32_t ra = rel_.room_of_place[a], rb = rel_.room_of_place[b];
    if (ra != kNone && rb != kNone && ra != rb) crossings.emplace(entity_of_record_[ra], entity_of_record_[rb]);
  }
  for (const auto& [ra, rb] : crossings) {
    builder_.mutable_entity_spec(ra).connected_ids.push_back(builder_.entity_spec(rb).entity.id);
  }
}

// The room of the kept place nearest to the object's box (or position), for objects linked to no roomed place.
EntityIndex Assembler::RoomNearest(const DsgNode& object) const {
  double best = std::numeric_limits<double>::infinity();
  EntityIndex room = kNoEntity;
  const Eigen::Vector3d lo = object.has_box ? object.box_min : object.position;
  const Eigen::Vector3d hi = object.has_box ? object.box_max : object.position;
  for (uint32_t r = 0; r < file_.nodes.size(); ++r) {
    if (node_of_record_[r] == kNoNode || rel_.room_of_place[r] == kNone) continue;
    const double d = DistanceToBox(file_.nodes[r].position, lo, hi);
    if (d < best) best = d, room = entity_of_record_[rel_.room_of_place[r]];
  }
  return room;
}

void Assembler::AddObjects() {
  for (uint32_t r = 0; r < file_.nodes.size(); ++r) {
    const DsgNode& object = file_.nodes[r];
    if (object.kind != DsgNodeKind::kObject) continue;
    std::vector<NodeIndex> members;
    EntityIndex room = kNoEntity;
    for (uint32_t place : rel_.places_of_object[r]) {
      if (node_of_record_[place] == kNoNode) continue;
      members.push_back(node_of_record_[place]);
      if (room == kNoEntity && rel_.room_of_place[place] != kNone) room = entity_of_record_[rel_.room_of_place[place]];
    }
    if (room == kNoEntity) room = RoomNearest(object);
    if (room == kNoEntity) continue;  // a graph without rooms: objects have nowhere to belong
    std::sort(members.begin(), members.end());
    members.erase(std::unique(members.begin(), members.end()), members.end());
    EntitySpec spec = SpecFor(object, EntityKind::kObject, builder_.entity_spec(room).entity.id);
    if (object.has_box) {
      spec.entity.centre = (object.box_min + object.box_max) / 2;
      spec.entity.size = object.box_max - object.box_min;
    }
    spec.member_nodes = std::move(members);
    builder_.AddEntity(std::move(spec));
  }
}

absl::StatusOr<SceneGraph> Assembler::Run(absl::string_view source) {
  builder_.set_name(std::filesystem::path(std::string(source)).stem().string());
  builder_.set_default_reach_distance(options_.default_reach_distance);
  AddFloors();
  AddRooms();
  SGPLAN_RETURN_IF_ERROR(AddPlaces(source));
  AddPlaceEdges();
  AddObjects();
  builder_.set_import_report({.dropped_edges = rel_.dangling, .dropped_nodes = dropped_places_});
  absl::StatusOr<SceneGraph> graph = std::move(builder_).Build();
  if (!graph.ok()) return absl::InvalidArgumentError(absl::StrCat(source, ": ", graph.status().message()));
  return graph;
}

}  // namespace

absl::StatusOr<SceneGraph> BuildSceneFromDsg(const DsgFile& file, absl::string_view source,
                                             const SparkDsgImportOptions& options) {
  if (!(options.robot_radius >= 0) || !(options.default_reach_distance >= 0)) {
    return absl::InvalidArgumentError("robot_radius and reach distance must be >= 0");
  }
  SGPLAN_ASSIGN_OR_RETURN(auto index, IndexRecords(file, source));
  const EdgeRelations relations = RelateEdges(file, index);
  return Assembler(file, relations, options).Run(source);
}

absl::StatusOr<SceneGraph> ImportSparkDsg(absl::string_view bytes, absl::string_view source,
                                          const SparkDsgImportOptions& options) {
  SGPLAN_ASSIGN_OR_RETURN(DsgFile file, ParseSparkDsgJson(bytes, source, options.limits));
  return BuildSceneFromDsg(file, source, options);
}

absl::StatusOr<SceneGraph> ImportSparkDsgFile(const std::string& path, const SparkDsgImportOptions& options) {
  common::FileAccess access = options.files;
  access.max_file_bytes = std::min<uint64_t>(access.max_file_bytes, options.limits.max_bytes);
  SGPLAN_ASSIGN_OR_RETURN(std::string bytes, common::ReadRegularFile(path, access, path, options.interrupt));
  return ImportSparkDsg(bytes, path, options);
}

}  // namespace sgplan::scene

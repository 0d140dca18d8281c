// SceneGraph <-> sgplan.v1.SceneGraph, and the message <-> binary / JSON bytes and files.
#include "core/scene/native_format.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <sstream>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

void SetVector(const Eigen::Vector3d& v, sgplan::v1::Vector3* out) {
  out->set_x(v.x());
  out->set_y(v.y());
  out->set_z(v.z());
}

Eigen::Vector3d GetVector(const sgplan::v1::Vector3& v) { return {v.x(), v.y(), v.z()}; }

sgplan::v1::EntityKind KindToProto(EntityKind kind) {
  switch (kind) {
    case EntityKind::kFloor:
      return sgplan::v1::ENTITY_KIND_FLOOR;
    case EntityKind::kRoom:
      return sgplan::v1::ENTITY_KIND_ROOM;
    case EntityKind::kObject:
      return sgplan::v1::ENTITY_KIND_OBJECT;
    case EntityKind::kCustom:
      return sgplan::v1::ENTITY_KIND_CUSTOM;
  }
  return sgplan::v1::ENTITY_KIND_CUSTOM;
}

absl::StatusOr<EntityKind> KindFromProto(sgplan::v1::EntityKind kind, int index, uint64_t id) {
  switch (kind) {
    case sgplan::v1::ENTITY_KIND_FLOOR:
      return EntityKind::kFloor;
    case sgplan::v1::ENTITY_KIND_ROOM:
      return EntityKind::kRoom;
    case sgplan::v1::ENTITY_KIND_OBJECT:
      return EntityKind::kObject;
    case sgplan::v1::ENTITY_KIND_CUSTOM:
      return EntityKind::kCustom;
    default:
      return absl::InvalidArgumentError(
          absl::StrCat("entities[", index, "] (id ", id, "): kind is unspecified or unknown"));
  }
}

}  // namespace

void ToProto(const SceneGraph& graph, sgplan::v1::SceneGraph* out) {
  out->Clear();
  out->set_name(graph.name());
  out->set_default_reach_distance(graph.default_reach_distance());
  out->mutable_nodes()->Reserve(static_cast<int>(graph.num_nodes()));
  for (NodeIndex n = 0; n < graph.num_nodes(); ++n) {
    sgplan::v1::SceneNode* node = out->add_nodes();
    SetVector(graph.position(n), node->mutable_position());
    node->set_floor_id(graph.entity(graph.node_floor(n)).id);
    if (graph.node_room(n) != kNoEntity) node->set_room_id(graph.entity(graph.node_room(n)).id);
    if (auto external = graph.FindNodeExternalId(n)) node->set_external_id(*external);
  }
  out->mutable_edges()->Reserve(static_cast<int>(graph.num_edges()));
  for (NodeIndex n = 0; n < graph.num_nodes(); ++n) {
    const auto targets = graph.out_targets(n);
    const auto costs = graph.out_costs(n);
    for (size_t k = 0; k < targets.size(); ++k) {
      sgplan::v1::SceneEdge* edge = out->add_edges();
      edge->set_source(n);
      edge->set_target(targets[k]);
      edge->set_cost(costs[k]);
    }
  }
  for (size_t e = 0; e < graph.num_entities(); ++e) {
    if (graph.removed(static_cast<EntityIndex>(e))) continue;
    const Entity& entity = graph.entity(static_cast<EntityIndex>(e));
    sgplan::v1::SceneEntity* m = out->add_entities();
    m->set_id(entity.id);
    m->set_kind(KindToProto(entity.kind));
    if (entity.kind_name != EntityKindName(entity.kind)) m->set_kind_name(entity.kind_name);
    m->set_name(entity.name);
    if (entity.parent != kNoEntity) m->set_parent_id(graph.entity(entity.parent).id);
    SetVector(entity.centre, m->mutable_centre());
    SetVector(entity.size, m->mutable_size());
    if (entity.kind == EntityKind::kObject || entity.kind == EntityKind::kCustom) {
      for (NodeIndex n : graph.members(static_cast<EntityIndex>(e))) m->add_node_indices(n);
    }
    for (EntityIndex c : graph.connected(static_cast<EntityIndex>(e))) m->add_connected_ids(graph.entity(c).id);
    for (const std::string& a : entity.affordances) m->add_affordances(a);
    for (const auto& [key, value] : entity.properties) (*m->mutable_properties())[key] = value;
    if (entity.external_id != -1) m->set_external_id(entity.external_id);
  }
  for (const GridFloor& grid : graph.grid_floors()) {
    sgplan::v1::GridFloorInfo* m = out->add_grid_floors();
    m->set_floor_id(graph.entity(grid.floor).id);
    m->set_rows(grid.rows);
    m->set_cols(grid.cols);
    m->set_origin_x(grid.origin.x());
    m->set_origin_y(grid.origin.y());
    m->set_resolution_x(grid.resolution.x());
    m->set_resolution_y(grid.resolution.y());
    m->set_ground_z(grid.ground_z);
    std::string* status = m->mutable_cell_status();
    status->resize(grid.cell_status.size());
    for (size_t cell = 0; cell < grid.cell_status.size(); ++cell) {
      (*status)[cell] = static_cast<char>(grid.cell_status[cell]);
      if (grid.cell_node[cell] != kNoNode) m->add_free_cell_nodes(grid.cell_node[cell]);
    }
    for (size_t k = 0; k < grid.footprint_entity.size(); ++k) {
      sgplan::v1::ObjectFootprint* fp = m->add_footprints();
      fp->set_object_id(graph.entity(grid.footprint_entity[k]).id);
      for (uint32_t i = grid.footprint_offsets[k]; i < grid.footprint_offsets[k + 1]; ++i) {
        fp->add_cells(grid.footprint_cells[i]);
      }
    }
  }
}

namespace {

// The message's entity ids -> builder indices (the first entity of each id: Build() reports duplicates).
struct EntityIds {
  const SceneGraphBuilder& builder;
  absl::flat_hash_map<uint64_t, EntityIndex> index_of_id;

  // Id 0 is kNoEntity; false when the id is not an entity of `kind`.
  bool Resolve(uint64_t id, EntityKind kind, EntityIndex* out) const {
    if (id == 0) {
      *out = kNoEntity;
      return true;
    }
    auto it = index_of_id.find(id);
    if (it == index_of_id.end() || builder.entity_spec(it->second).entity.kind != kind) return false;
    *out = it->second;
    return true;
  }
};

// entities[index] as the builder takes it; links stay ids, resolved by Build().
absl::StatusOr<EntitySpec> EntitySpecFromProto(const sgplan::v1::SceneEntity& m, int index) {
  SGPLAN_ASSIGN_OR_RETURN(const EntityKind kind, KindFromProto(m.kind(), index, m.id()));
  EntitySpec spec;
  spec.entity.id = m.id();
  spec.entity.kind = kind;
  spec.entity.kind_name = m.kind_name();
  spec.entity.name = m.name();
  spec.entity.centre = GetVector(m.centre());
  spec.entity.size = GetVector(m.size());
  spec.entity.affordances.assign(m.affordances().begin(), m.affordances().end());
  for (const auto& [key, value] : m.properties()) spec.entity.properties.emplace_back(key, value);
  spec.entity.external_id = m.has_external_id() ? m.external_id() : -1;
  spec.parent_id = m.parent_id();
  spec.connected_ids.assign(m.connected_ids().begin(), m.connected_ids().end());
  spec.member_nodes.assign(m.node_indices().begin(), m.node_indices().end());
  return spec;
}

// Entities in message order (entities[e] is the builder's entity e), indexed by id.
absl::Status AddEntities(const sgplan::v1::SceneGraph& message, SceneGraphBuilder& builder, EntityIds& ids) {
  for (int e = 0; e < message.entities_size(); ++e) {
    SGPLAN_ASSIGN_OR_RETURN(EntitySpec spec, EntitySpecFromProto(message.entities(e), e));
    ids.index_of_id.try_emplace(message.entities(e).id(), builder.AddEntity(std::move(spec)));
  }
  return absl::OkStatus();
}

// Nodes with their floor and room; external ids for every node or for none.
absl::Status AddNodes(const sgplan::v1::SceneGraph& message, const EntityIds& ids, SceneGraphBuilder& builder) {
  builder.ReserveNodes(message.nodes_size());
  common::DenseHugeVector<uint64_t> external_ids;
  for (int n = 0; n < message.nodes_size(); ++n) {
    const sgplan::v1::SceneNode& m = message.nodes(n);
    EntityIndex floor, room;
    if (!ids.Resolve(m.floor_id(), EntityKind::kFloor, &floor)) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": floor_id ", m.floor_id(), " is not a floor"));
    }
    if (!ids.Resolve(m.room_id(), EntityKind::kRoom, &room)) {
      return absl::InvalidArgumentError(absl::StrCat("node ", n, ": room_id ", m.room_id(), " is not a room"));
    }
    builder.AddNode(GetVector(m.position()), floor, room);
    if (m.has_external_id() != (n == 0 ? m.has_external_id() : !external_ids.empty())) {
      return absl::InvalidArgumentError(
          absl::StrCat("node ", n, ": external_id must be given for every node or for none"));
    }
    if (m.has_external_id()) external_ids.push_back(m.external_id());
  }
  builder.SetNodeExternalIds(std::move(external_ids));
  return absl::OkStatus();
}

// Edges as given (Build() checks them); cost 0 between two nodes stands for their Euclidean distance.
void AddEdges(const sgplan::v1::SceneGraph& message, SceneGraphBuilder& builder) {
  builder.ReserveEdges(message.edges_size());
  const uint32_t num_nodes = static_cast<uint32_t>(message.nodes_size());
  for (int k = 0; k < message.edges_size(); ++k) {
    const sgplan::v1::SceneEdge& m = message.edges(k);
    double cost = m.cost();
    if (cost == 0.0 && m.source() < num_nodes && m.target() < num_nodes) {
      cost = (GetVector(message.nodes(m.source()).position()) - GetVector(message.nodes(m.target()).position())).norm();
    }
    if (m.bidirectional()) {
      builder.AddUndirectedEdge(m.source(), m.target(), cost);
    } else {
      builder.AddEdge(m.source(), m.target(), cost);
    }
  }
}

// Cell statuses (one byte each, a known CellStatus) and the free cells' nodes, one per free cell in row-major
// order.
absl::Status ReadGridCells(const sgplan::v1::GridFloorInfo& m, uint64_t cells, const std::string& where,
                           GridFloor& grid) {
  grid.cell_status.resize(cells);
  grid.cell_node.assign(cells, kNoNode);
  int next_free = 0;
  for (uint64_t cell = 0; cell < cells; ++cell) {
    const uint8_t s = static_cast<uint8_t>(m.cell_status()[cell]);
    if (s > static_cast<uint8_t>(CellStatus::kNoRoom)) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": cell ", cell, " has unknown status ", s));
    }
    grid.cell_status[cell] = static_cast<CellStatus>(s);
    if (grid.cell_status[cell] != CellStatus::kFree) continue;
    if (next_free >= m.free_cell_nodes_size()) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": more free cells than free_cell_nodes"));
    }
    grid.cell_node[cell] = m.free_cell_nodes(next_free++);
  }
  if (next_free != m.free_cell_nodes_size()) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": more free_cell_nodes than free cells"));
  }
  return absl::OkStatus();
}

// Object footprints as CSR; each footprint's object_id must be an object.
absl::Status ReadFootprints(const sgplan::v1::GridFloorInfo& m, const std::string& where, const EntityIds& ids,
                            GridFloor& grid) {
  grid.footprint_offsets.push_back(0);
  for (const sgplan::v1::ObjectFootprint& fp : m.footprints()) {
    EntityIndex object;
    if (!ids.Resolve(fp.object_id(), EntityKind::kObject, &object) || object == kNoEntity) {
      return absl::InvalidArgumentError(
          absl::StrCat(where, ": footprint object_id ", fp.object_id(), " is not an object"));
    }
    grid.footprint_entity.push_back(object);
    grid.footprint_cells.insert(grid.footprint_cells.end(), fp.cells().begin(), fp.cells().end());
    grid.footprint_offsets.push_back(static_cast<uint32_t>(grid.footprint_cells.size()));
  }
  return absl::OkStatus();
}

// grid_floors[index]: its floor, a cell_status byte per cell, then the cells' nodes and the footprints.
absl::StatusOr<GridFloor> GridFloorFromProto(const sgplan::v1::GridFloorInfo& m, int index, const EntityIds& ids) {
  const std::string where = absl::StrCat("grid_floors[", index, "]");
  GridFloor grid;
  if (!ids.Resolve(m.floor_id(), EntityKind::kFloor, &grid.floor) || grid.floor == kNoEntity) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": floor_id ", m.floor_id(), " is not a floor"));
  }
  const uint64_t cells = static_cast<uint64_t>(std::max(m.rows(), 0)) * static_cast<uint64_t>(std::max(m.cols(), 0));
  if (m.rows() <= 0 || m.cols() <= 0 || m.cell_status().size() != cells) {
    return absl::InvalidArgumentError(absl::StrCat(where, ": ", m.rows(), "x", m.cols(), " grid needs ", cells,
                                                   " cell_status bytes, has ", m.cell_status().size()));
  }
  grid.rows = m.rows();
  grid.cols = m.cols();
  grid.origin = Eigen::Vector2d(m.origin_x(), m.origin_y());
  grid.resolution = Eigen::Vector2d(m.resolution_x(), m.resolution_y());
  grid.ground_z = m.ground_z();
  SGPLAN_RETURN_IF_ERROR(ReadGridCells(m, cells, where, grid));
  SGPLAN_RETURN_IF_ERROR(ReadFootprints(m, where, ids, grid));
  return grid;
}

}  // namespace

absl::StatusOr<SceneGraph> FromProto(const sgplan::v1::SceneGraph& message, double reach_distance) {
  SceneGraphBuilder builder;
  builder.set_name(message.name());
  builder.set_default_reach_distance(reach_distance > 0 ? reach_distance : message.default_reach_distance());
  EntityIds ids{builder, {}};
  SGPLAN_RETURN_IF_ERROR(AddEntities(message, builder, ids));
  SGPLAN_RETURN_IF_ERROR(AddNodes(message, ids, builder));
  AddEdges(message, builder);
  for (int g = 0; g < message.grid_floors_size(); ++g) {
    SGPLAN_ASSIGN_OR_RETURN(GridFloor grid, GridFloorFromProto(message.grid_floors(g), g, ids));
    builder.AddGridFloor(std::move(grid));
  }
  return std::move(builder).Build();
}

absl::StatusOr<std::string> SerializeScene(const SceneGraph& graph, NativeEncoding encoding) {
  sgplan::v1::SceneGraph message;
  ToProto(graph, &message);
  std::string out;
  if (encoding == NativeEncoding::kBinary) {
    if (message.ByteSizeLong() > static_cast<size_t>(INT32_MAX)) {
      return absl::ResourceExhaustedError(
          absl::StrCat("scene '", graph.name(), "' is ", message.ByteSizeLong(), " bytes; protobuf's limit is 2 GiB"));
    }
    // Deterministic: map fields in key order, so equal graphs give equal bytes.
    {
      google::protobuf::io::StringOutputStream stream(&out);
      google::protobuf::io::CodedOutputStream coded(&stream);
      coded.SetSerializationDeterministic(true);
      if (!message.SerializeToCodedStream(&coded)) return absl::InternalError("protobuf serialization failed");
    }
    return out;
  }
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = false;
  options.preserve_proto_field_names = true;
  const auto status = google::protobuf::util::MessageToJsonString(message, &out, options);
  if (!status.ok()) return absl::InternalError(absl::StrCat("JSON serialization failed: ", status.ToString()));
  return out;
}

absl::StatusOr<SceneGraph> ParseScene(absl::string_view bytes, NativeEncoding encoding, absl::string_view source) {
  sgplan::v1::SceneGraph message;
  if (encoding == NativeEncoding::kBinary) {
    if (bytes.size() > static_cast<size_t>(INT32_MAX) ||
        !message.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": not a valid binary sgplan.v1.SceneGraph"));
    }
  } else {
    google::protobuf::util::JsonParseOptions options;
    const auto status = google::protobuf::util::JsonStringToMessage(
        google::protobuf::StringPiece(bytes.data(), bytes.size()), &message, options);
    if (!status.ok()) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ": not a valid JSON sgplan.v1.SceneGraph: ", status.message().as_string()));
    }
  }
  absl::StatusOr<SceneGraph> graph = FromProto(message);
  if (!graph.ok()) return absl::Status(graph.status().code(), absl::StrCat(source, ": ", graph.status().message()));
  return graph;
}

namespace {
NativeEncoding EncodingOfPath(const std::string& path) {
  return absl::EndsWith(path, ".json") ? NativeEncoding::kJson : NativeEncoding::kBinary;
}
}  // namespace

absl::Status WriteSceneFile(const SceneGraph& graph, const std::string& path) {
  return WriteSceneFile(graph, path, EncodingOfPath(path));
}

absl::Status WriteSceneFile(const SceneGraph& graph, const std::string& path, NativeEncoding encoding) {
  absl::StatusOr<std::string> bytes = SerializeScene(graph, encoding);
  if (!bytes.ok()) return bytes.status();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return absl::PermissionDeniedError(absl::StrCat(path, ": cannot open for writing"));
  out.write(bytes->data(), static_cast<std::streamsize>(bytes->size()));
  if (!out) return absl::DataLossError(absl::StrCat(path, ": write failed"));
  return absl::OkStatus();
}

absl::StatusOr<SceneGraph> ReadSceneFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open"));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return ParseScene(buffer.str(), EncodingOfPath(path), path);
}

}  // namespace sgplan::scene

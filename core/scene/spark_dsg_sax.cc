#include "core/scene/spark_dsg_sax.h"

#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sgplan::scene {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool IsNumber(int kind_value) { return kind_value >= 1 && kind_value <= 3; }  // signed, unsigned, float

std::string PointText(const std::vector<double>& p) {
  return absl::StrCat(
      "[",
      absl::StrJoin(p, ", ",
                    [](std::string* out, double v) { absl::StrAppend(out, std::isnan(v) ? "null" : absl::StrCat(v)); }),
      "]");
}

// Checks an [x, y, z] array read into `p`.
std::string CheckPoint(const std::vector<double>& p, bool seen, const std::string& where, const char* key) {
  if (!seen || p.size() != 3) return absl::StrCat(where, ": '", key, "' is not an [x, y, z] array");
  for (double v : p) {
    if (!std::isfinite(v)) return absl::StrCat(where, ": '", key, "' is not finite (", PointText(p), ")");
  }
  return "";
}

}  // namespace

bool DsgSaxReader::Fail(std::string message) {
  if (error_.empty()) error_ = std::move(message);
  return false;
}

std::string DsgSaxReader::Where() const {
  for (Ctx c : stack_) {
    if (c == Ctx::kNodes) return absl::StrCat(" (in nodes[", node_index_, "])");
    if (c == Ctx::kEdges) return absl::StrCat(" (in edges[", edge_index_, "])");
  }
  return "";
}

bool DsgSaxReader::parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
  return Fail(absl::StrCat("not JSON", Where(), ": ", e.what()));
}

bool DsgSaxReader::Scalar(Value kind, int64_t integer, double number, const std::string* text,
                          uint64_t unsigned_value) {
  if (stack_.empty()) return Fail("the JSON is not an object");
  const bool numeric = IsNumber(static_cast<int>(kind));
  switch (stack_.back()) {
    case Ctx::kTop:
      if (key_ == "nodes" || key_ == "edges") {
        (key_ == "nodes" ? saw_nodes_ : saw_edges_) = true;
        return Fail(absl::StrCat("'", key_, "' is not an array"));
      }
      return true;
    case Ctx::kNodes:
      return Fail(absl::StrCat("nodes[", node_index_, "] is not a JSON object"));
    case Ctx::kEdges:
      return Fail(absl::StrCat("edges[", edge_index_, "] is not a JSON object"));
    case Ctx::kNode:
      if (key_ == "id") {
        node_.id_ok = kind == Value::kUnsigned;
        node_.id = unsigned_value;
      } else if (key_ == "layer") {
        node_.layer_ok = kind == Value::kSigned || kind == Value::kUnsigned;
        node_.layer = integer;
      }
      return true;
    case Ctx::kEdge:
      if (key_ == "source") {
        edge_.source_ok = kind == Value::kUnsigned;
        edge_.source = unsigned_value;
      } else if (key_ == "target") {
        edge_.target_ok = kind == Value::kUnsigned;
        edge_.target = unsigned_value;
      }
      return true;
    case Ctx::kAttributes:
      if (key_ == "type" && text != nullptr) {
        node_.type = *text;
        node_.type_ok = true;
      } else if (key_ == "distance") {
        node_.distance_seen = true;
        node_.distance = numeric ? number : kNaN;
      } else if (key_ == "semantic_label" && (kind == Value::kSigned || kind == Value::kUnsigned)) {
        node_.label = integer;
      } else if (key_ == "name" && text != nullptr) {
        node_.name = *text;
      }
      return true;
    case Ctx::kBox:
      if (key_ == "type" && text != nullptr) node_.box_type = *text;
      return true;
    case Ctx::kPosition:
      node_.position.push_back(numeric ? number : kNaN);
      return true;
    case Ctx::kBoxMin:
      node_.box_min.push_back(numeric ? number : kNaN);
      return true;
    case Ctx::kBoxMax:
      node_.box_max.push_back(numeric ? number : kNaN);
      return true;
    case Ctx::kSkip:
      return true;
  }
  return true;
}

bool DsgSaxReader::Open(bool object) {
  if (stack_.empty()) {
    if (!object) return Fail("the JSON is not an object");
    stack_.push_back(Ctx::kTop);
    return true;
  }
  if (static_cast<int>(stack_.size()) >= max_depth_) {
    return Fail(absl::StrCat("JSON nests deeper than ", max_depth_, " levels"));
  }
  Ctx child = Ctx::kSkip;
  switch (stack_.back()) {
    case Ctx::kTop:
      if (key_ == "nodes" || key_ == "edges") {
        (key_ == "nodes" ? saw_nodes_ : saw_edges_) = true;
        if (object) return Fail(absl::StrCat("'", key_, "' is not an array"));
        child = key_ == "nodes" ? Ctx::kNodes : Ctx::kEdges;
      }
      break;
    case Ctx::kNodes:
      if (!object) return Fail(absl::StrCat("nodes[", node_index_, "] is not a JSON object"));
      node_.Reset();
      child = Ctx::kNode;
      break;
    case Ctx::kEdges:
      if (!object) return Fail(absl::StrCat("edges[", edge_index_, "] is not a JSON object"));
      edge_ = PendingEdge();
      child = Ctx::kEdge;
      break;
    case Ctx::kNode:
      if (key_ == "attributes" && object) {
        node_.attributes_ok = true;
        child = Ctx::kAttributes;
      }
      break;
    case Ctx::kAttributes:
      if (key_ == "position" && !object) {
        node_.position_seen = true;
        child = Ctx::kPosition;
      } else if (key_ == "bounding_box" && object) {
        node_.box_seen = true;
        child = Ctx::kBox;
      }
      break;
    case Ctx::kBox:
      if (key_ == "min" && !object) {
        node_.box_min_seen = true;
        child = Ctx::kBoxMin;
      } else if (key_ == "max" && !object) {
        node_.box_max_seen = true;
        child = Ctx::kBoxMax;
      }
      break;
    case Ctx::kPosition:  // a container where a coordinate belongs
      node_.position.push_back(kNaN);
      break;
    case Ctx::kBoxMin:
      node_.box_min.push_back(kNaN);
      break;
    case Ctx::kBoxMax:
      node_.box_max.push_back(kNaN);
      break;
    case Ctx::kEdge:
    case Ctx::kSkip:
      break;
  }
  stack_.push_back(child);
  return true;
}

bool DsgSaxReader::Close() {
  const Ctx closed = stack_.back();
  stack_.pop_back();
  if (closed == Ctx::kNode) return FinishNode();
  if (closed == Ctx::kEdge) return FinishEdge();
  return true;
}

bool DsgSaxReader::FinishNode() {
  const size_t index = node_index_++;
  const std::string where = node_.id_ok ? absl::StrCat("node ", FormatNodeSymbol(node_.id), " (nodes[", index, "])")
                                        : absl::StrCat("nodes[", index, "]");
  if (!node_.id_ok) return Fail(where + ": 'id' is not a 64-bit unsigned integer");
  if (!node_.layer_ok) return Fail(where + ": no integer 'layer'");
  if (!node_.attributes_ok) return Fail(where + ": no 'attributes' object");
  if (!node_.type_ok) return Fail(where + ": attributes have no 'type'");
  DsgNode node;
  if (node_.type == "PlaceNodeAttributes") {
    node.kind = DsgNodeKind::kPlace;
  } else if (node_.type == "ObjectNodeAttributes") {
    node.kind = DsgNodeKind::kObject;
  } else if (node_.type == "RoomNodeAttributes") {
    node.kind = DsgNodeKind::kRoom;
  } else if (node_.type == "FloorNodeAttributes") {
    node.kind = DsgNodeKind::kFloor;  // newer Spark-DSG: a floors layer between rooms and buildings
  } else if (node_.type == "SemanticNodeAttributes" && node_.layer >= 5) {
    node.kind = DsgNodeKind::kBuilding;  // layer 5, or above the floors layer where the graph has one
  } else {
    ++(node_.type == "AgentNodeAttributes" ? file_->agent_nodes : file_->other_nodes);
    file_->skipped_ids.push_back(node_.id);
    return true;
  }
  node.id = node_.id;
  node.file_index = index;
  node.layer = static_cast<int>(node_.layer);
  if (std::string e = CheckPoint(node_.position, node_.position_seen, where, "position"); !e.empty()) {
    return Fail(std::move(e));
  }
  node.position = Eigen::Vector3d(node_.position[0], node_.position[1], node_.position[2]);
  node.semantic_label = node_.label;
  node.name = node_.name;
  if (node.kind == DsgNodeKind::kPlace) {
    if (!node_.distance_seen || !std::isfinite(node_.distance) || node_.distance < 0) {
      return Fail(where + ": place has no finite clearance 'distance' >= 0");
    }
    node.distance = node_.distance;
  }
  if (node.kind == DsgNodeKind::kObject && node_.box_seen && node_.box_type != "INVALID") {
    const std::string box_where = where + " bounding_box";
    for (const auto& [values, seen, key] : {std::tuple(&node_.box_min, node_.box_min_seen, "min"),
                                            std::tuple(&node_.box_max, node_.box_max_seen, "max")}) {
      if (std::string e = CheckPoint(*values, seen, box_where, key); !e.empty()) return Fail(std::move(e));
    }
    node.box_min = Eigen::Vector3d(node_.box_min[0], node_.box_min[1], node_.box_min[2]);
    node.box_max = Eigen::Vector3d(node_.box_max[0], node_.box_max[1], node_.box_max[2]);
    if ((node.box_max - node.box_min).minCoeff() < 0) return Fail(where + ": bounding_box min is above max");
    node.has_box = true;
  }
  file_->nodes.push_back(std::move(node));
  return true;
}

bool DsgSaxReader::FinishEdge() {
  const size_t index = edge_index_++;
  if (!edge_.source_ok || !edge_.target_ok) {
    return Fail(absl::StrCat("edges[", index, "]: 'source' and 'target' must be node ids (64-bit unsigned integers)"));
  }
  file_->edges.push_back({edge_.source, edge_.target, index});
  return true;
}

}  // namespace sgplan::scene

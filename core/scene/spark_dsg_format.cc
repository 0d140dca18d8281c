// Streaming Spark-DSG JSON reader: each element of "nodes" and "edges" is converted when the parser closes it
// and then discarded, so memory stays proportional to the records kept, not to the DOM.
#include "core/scene/spark_dsg_format.h"

#include <cctype>
#include <cmath>
#include <utility>

#include <nlohmann/json.hpp>
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace sgplan::scene {
namespace {

using json = nlohmann::json;

constexpr uint64_t kIndexMask = (uint64_t{1} << 56) - 1;

// Thrown from the parser callback to stop at the first bad record.
struct RecordError {
  std::string message;
};

std::string DescribeNode(size_t index, const json& element) {
  const auto id = element.find("id");
  if (id != element.end() && id->is_number_unsigned()) {
    return absl::StrCat("node ", FormatNodeSymbol(id->get<uint64_t>()), " (nodes[", index, "])");
  }
  return absl::StrCat("nodes[", index, "]");
}

Eigen::Vector3d GetPoint(const json& attributes, const char* key, const std::string& where) {
  const auto it = attributes.find(key);
  if (it == attributes.end() || !it->is_array() || it->size() != 3) {
    throw RecordError{absl::StrCat(where, ": '", key, "' is not an [x, y, z] array")};
  }
  Eigen::Vector3d p;
  for (int k = 0; k < 3; ++k) {
    const json& v = (*it)[k];
    // Spark-DSG writes NaN and infinities as null.
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw RecordError{absl::StrCat(where, ": '", key, "' is not finite (", it->dump(), ")")};
    }
    p[k] = v.get<double>();
  }
  return p;
}

void ReadObjectBox(const json& attributes, const std::string& where, DsgNode* node) {
  const auto box = attributes.find("bounding_box");
  if (box == attributes.end() || !box->is_object()) return;
  const auto type = box->find("type");
  if (type != box->end() && type->is_string() && type->get<std::string>() == "INVALID") return;
  node->box_min = GetPoint(*box, "min", where + " bounding_box");
  node->box_max = GetPoint(*box, "max", where + " bounding_box");
  if ((node->box_max - node->box_min).minCoeff() < 0) {
    throw RecordError{absl::StrCat(where, ": bounding_box min is above max")};
  }
  node->has_box = true;
}

// One "nodes" element -> record; false for kinds sgplan does not map (agents and others).
bool ReadNode(const json& element, size_t index, DsgFile* file, DsgNode* node) {
  const std::string where = DescribeNode(index, element);
  if (!element.is_object()) throw RecordError{absl::StrCat(where, " is not a JSON object")};
  const auto id = element.find("id");
  if (id == element.end() || !id->is_number_unsigned()) {
    throw RecordError{absl::StrCat(where, ": 'id' is not a 64-bit unsigned integer")};
  }
  const auto layer = element.find("layer");
  const auto attributes = element.find("attributes");
  if (layer == element.end() || !layer->is_number_integer()) throw RecordError{where + ": no integer 'layer'"};
  if (attributes == element.end() || !attributes->is_object()) throw RecordError{where + ": no 'attributes' object"};
  const auto type = attributes->find("type");
  if (type == attributes->end() || !type->is_string()) throw RecordError{where + ": attributes have no 'type'"};
  const std::string& type_name = type->get_ref<const std::string&>();
  if (type_name == "PlaceNodeAttributes") {
    node->kind = DsgNodeKind::kPlace;
  } else if (type_name == "ObjectNodeAttributes") {
    node->kind = DsgNodeKind::kObject;
  } else if (type_name == "RoomNodeAttributes") {
    node->kind = DsgNodeKind::kRoom;
  } else if (type_name == "SemanticNodeAttributes" && layer->get<int>() == 5) {
    node->kind = DsgNodeKind::kBuilding;
  } else {
    ++(type_name == "AgentNodeAttributes" ? file->agent_nodes : file->other_nodes);
    file->skipped_ids.push_back(id->get<uint64_t>());
    return false;
  }
  node->id = id->get<uint64_t>();
  node->file_index = index;
  node->layer = layer->get<int>();
  node->position = GetPoint(*attributes, "position", where);
  const auto label = attributes->find("semantic_label");
  if (label != attributes->end() && label->is_number_integer()) node->semantic_label = label->get<int64_t>();
  const auto name = attributes->find("name");
  if (name != attributes->end() && name->is_string()) node->name = name->get<std::string>();
  if (node->kind == DsgNodeKind::kPlace) {
    const auto distance = attributes->find("distance");
    if (distance == attributes->end() || !distance->is_number() || !std::isfinite(distance->get<double>()) ||
        distance->get<double>() < 0) {
      throw RecordError{absl::StrCat(where, ": place has no finite clearance 'distance' >= 0")};
    }
    node->distance = distance->get<double>();
  }
  if (node->kind == DsgNodeKind::kObject) ReadObjectBox(*attributes, where, node);
  return true;
}

DsgEdge ReadEdge(const json& element, size_t index) {
  const std::string where = absl::StrCat("edges[", index, "]");
  if (!element.is_object()) throw RecordError{where + " is not a JSON object"};
  const auto source = element.find("source");
  const auto target = element.find("target");
  if (source == element.end() || !source->is_number_unsigned() || target == element.end() ||
      !target->is_number_unsigned()) {
    throw RecordError{where + ": 'source' and 'target' must be node ids (64-bit unsigned integers)"};
  }
  return {source->get<uint64_t>(), target->get<uint64_t>(), index};
}

// Parser-callback state: which top-level array we are in and how far it got.
class StreamingReader {
 public:
  StreamingReader(DsgFile* file, int max_depth) : file_(file), max_depth_(max_depth) {}

  bool operator()(int depth, json::parse_event_t event, json& parsed) {
    if (depth > max_depth_) throw RecordError{absl::StrCat("JSON nests deeper than ", max_depth_, " levels")};
    if (depth == 0 && event == json::parse_event_t::value) throw RecordError{"the JSON is not an object"};
    if (depth == 1 && event == json::parse_event_t::key) {
      key_ = parsed.get<std::string>();
      if (key_ == "nodes") saw_nodes_ = true;
      if (key_ == "edges") saw_edges_ = true;
      return true;
    }
    if (depth == 1 && event == json::parse_event_t::array_end) {
      return key_ != "nodes" && key_ != "edges" && key_ != "mesh_edges";  // already converted (or not needed)
    }
    const bool scalar_or_object = event == json::parse_event_t::value || event == json::parse_event_t::object_start;
    if (depth == 1 && scalar_or_object && (key_ == "nodes" || key_ == "edges")) {
      throw RecordError{absl::StrCat("'", key_, "' is not an array")};
    }
    if (depth != 2) return true;
    const bool element_done = event == json::parse_event_t::object_end || event == json::parse_event_t::array_end ||
                              event == json::parse_event_t::value;
    if (!element_done) return true;
    if (key_ == "nodes") {
      DsgNode node;
      if (ReadNode(parsed, node_index_++, file_, &node)) file_->nodes.push_back(std::move(node));
    } else if (key_ == "edges") {
      file_->edges.push_back(ReadEdge(parsed, edge_index_++));
    }
    return key_ != "nodes" && key_ != "edges" && key_ != "mesh_edges";
  }

  // Where the parser is, for errors the JSON library reports.
  std::string Where() const {
    if (key_ == "nodes") return absl::StrCat(" (in nodes[", node_index_, "])");
    if (key_ == "edges") return absl::StrCat(" (in edges[", edge_index_, "])");
    return "";
  }
  bool saw_nodes() const { return saw_nodes_; }
  bool saw_edges() const { return saw_edges_; }

 private:
  DsgFile* file_;
  int max_depth_;
  std::string key_;
  size_t node_index_ = 0;
  size_t edge_index_ = 0;
  bool saw_nodes_ = false;
  bool saw_edges_ = false;
};

}  // namespace

std::string FormatNodeSymbol(uint64_t symbol) {
  const unsigned char category = static_cast<unsigned char>(symbol >> 56);
  if (std::isalpha(category))
    return absl::StrCat(std::string(1, static_cast<char>(category)), "(", symbol & kIndexMask, ")");
  return absl::StrCat(symbol);
}

bool LooksLikeSparkDsgJson(absl::string_view bytes) {
  size_t start = 0;
  while (start < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[start]))) ++start;
  if (start >= bytes.size() || bytes[start] != '{') return false;
  // Spark-DSG writes its keys sorted, so "directed", "edges" and "layer_ids" open the file; the native JSON
  // format has none of them.
  const absl::string_view head = bytes.substr(start, 4096);
  return absl::StrContains(head, "\"layer_ids\"") ||
         (absl::StrContains(head, "\"edges\"") && absl::StrContains(head, "\"directed\""));
}

absl::StatusOr<DsgFile> ParseSparkDsgJson(absl::string_view bytes, absl::string_view source,
                                          const DsgParseLimits& limits) {
  if (bytes.size() > limits.max_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(source, ": ", bytes.size(), " bytes, over the Spark-DSG limit of ", limits.max_bytes));
  }
  DsgFile file;
  StreamingReader reader(&file, limits.max_depth);
  try {
    // What is left is the top level without the (already converted) arrays: a few flags.
    const json rest = json::parse(bytes.begin(), bytes.end(), std::ref(reader));
    if (!rest.is_object()) throw RecordError{"the JSON is not an object"};
  } catch (const RecordError& e) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", e.message));
  } catch (const json::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not JSON", reader.Where(), ": ", e.what()));
  }
  if (!reader.saw_nodes() || !reader.saw_edges()) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": not a Spark-DSG scene graph (no top-level \"",
                                                   reader.saw_nodes() ? "edges" : "nodes", "\" array)"));
  }
  return file;
}

}  // namespace sgplan::scene

// building.yaml -> ReferenceBuilding with yaml-cpp; a context path ("floor 1 / room 7 / field uuid") is kept so
// conversion errors name the entity.
#include "core/scene/reference_building.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace sgplan::scene {
namespace {

// Thrown inside this file only; caught in ParseReferenceBuilding.
struct FieldError {
  std::string message;
  int line;
};

class Reader {
 public:
  explicit Reader(std::string context) : context_(std::move(context)) {}

  YAML::Node Required(const YAML::Node& node, const char* key) const {
    YAML::Node value = node[key];
    if (!value.IsDefined() || value.IsNull()) {
      throw FieldError{absl::StrCat(context_, ": missing field '", key, "'"), node.Mark().line};
    }
    return value;
  }

  template <typename T>
  T As(const YAML::Node& value, const char* key) const {
    try {
      return value.as<T>();
    } catch (const YAML::Exception&) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' has an unexpected value"), value.Mark().line};
    }
  }

  template <typename T>
  T Get(const YAML::Node& node, const char* key) const {
    return As<T>(Required(node, key), key);
  }

  double GetCost(const YAML::Node& node, const char* key) const {
    YAML::Node value = node[key];
    if (!value.IsDefined() || value.IsNull()) return std::numeric_limits<double>::infinity();
    return As<double>(value, key);
  }

  template <int N>
  Eigen::Matrix<double, N, 1> GetVector(const YAML::Node& node, const char* key) const {
    YAML::Node value = Required(node, key);
    if (!value.IsSequence() || value.size() != N) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' must be a list of ", N, " numbers"),
                       value.Mark().line};
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = As<double>(value[i], key);
    return out;
  }

  std::optional<GridPortal> GetPortal(const YAML::Node& node, const char* key) const {
    YAML::Node value = node[key];
    if (!value.IsDefined() || value.IsNull()) return std::nullopt;
    if (!value.IsSequence() || value.size() != 2) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' must be [row, col] or null"), value.Mark().line};
    }
    return GridPortal{As<int32_t>(value[0], key), As<int32_t>(value[1], key)};
  }

  std::vector<std::string> GetStrings(const YAML::Node& node, const char* key) const {
    std::vector<std::string> out;
    YAML::Node value = node[key];
    if (!value.IsDefined() || value.IsNull()) return out;
    if (!value.IsSequence())
      throw FieldError{absl::StrCat(context_, ": field '", key, "' must be a list"), value.Mark().line};
    for (const YAML::Node& item : value) {
      if (!item.IsNull()) out.push_back(As<std::string>(item, key));
    }
    return out;
  }

  // Iterates a mapping (or a sequence) of children, with a context per child.
  template <typename F>
  void ForEachChild(const YAML::Node& node, const char* key, const char* child_kind, F&& f) const {
    YAML::Node children = node[key];
    if (!children.IsDefined() || children.IsNull()) return;
    if (!children.IsMap() && !children.IsSequence()) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' must be a mapping"), children.Mark().line};
    }
    for (auto it = children.begin(); it != children.end(); ++it) {
      const YAML::Node child = children.IsMap() ? it->second : *it;
      const std::string label = children.IsMap() ? it->first.Scalar() : std::string("?");
      f(Reader(absl::StrCat(context_, " / ", child_kind, " ", label)), child);
    }
  }

 private:
  std::string context_;
};

ReferenceObject ParseObject(const Reader& r, const YAML::Node& node) {
  ReferenceObject o;
  o.id = r.Get<int64_t>(node, "id");
  o.uuid = r.Get<uint64_t>(node, "uuid");
  o.name = r.Get<std::string>(node, "name");
  o.location = r.GetVector<3>(node, "location");
  if (node["size"].IsDefined() && !node["size"].IsNull()) o.size = r.GetVector<3>(node, "size");
  o.affordances = r.GetStrings(node, "action_affordance");
  o.materials = r.GetStrings(node, "material");
  return o;
}

ReferenceRoom ParseRoom(const Reader& r, const YAML::Node& node) {
  ReferenceRoom room;
  room.id = r.Get<int64_t>(node, "id");
  room.uuid = r.Get<uint64_t>(node, "uuid");
  room.name = r.Get<std::string>(node, "name");
  room.location = r.GetVector<3>(node, "location");
  if (node["size"].IsDefined() && !node["size"].IsNull()) room.size = r.GetVector<3>(node, "size");
  YAML::Node connected = node["connected_room_uuids"];
  if (connected.IsDefined() && connected.IsSequence()) {
    for (const YAML::Node& c : connected) room.connected_uuids.push_back(r.As<uint64_t>(c, "connected_room_uuids"));
  }
  r.ForEachChild(node, "objects", "object",
                 [&room](const Reader& child, const YAML::Node& n) { room.objects.push_back(ParseObject(child, n)); });
  return room;
}

ReferenceFloor ParseFloor(const Reader& r, const YAML::Node& node) {
  ReferenceFloor f;
  f.id = r.Get<int64_t>(node, "id");
  f.uuid = r.Get<uint64_t>(node, "uuid");
  f.name = node["name"].IsDefined() ? r.Get<std::string>(node, "name") : std::string();
  f.origin = r.GetVector<2>(node, "grid_map_origin");
  f.resolution = r.GetVector<2>(node, "grid_map_resolution");
  const Eigen::Vector2d size = r.GetVector<2>(node, "grid_map_size");
  f.rows = static_cast<int64_t>(size[0]);
  f.cols = static_cast<int64_t>(size[1]);
  f.ground_z = r.Get<double>(node, "ground_z");
  f.room_map = r.Get<std::string>(node, "room_map");
  f.cat_map = r.Get<std::string>(node, "cat_map");
  f.up_portal = r.GetPortal(node, "up_stairs_portal");
  f.down_portal = r.GetPortal(node, "down_stairs_portal");
  f.up_cost = r.GetCost(node, "up_stairs_cost");
  f.down_cost = r.GetCost(node, "down_stairs_cost");
  if (node["up_stairs_id"].IsDefined()) f.up_stairs_id = r.Get<int64_t>(node, "up_stairs_id");
  if (node["down_stairs_id"].IsDefined()) f.down_stairs_id = r.Get<int64_t>(node, "down_stairs_id");
  r.ForEachChild(node, "rooms", "room",
                 [&f](const Reader& child, const YAML::Node& n) { f.rooms.push_back(ParseRoom(child, n)); });
  return f;
}

}  // namespace

absl::StatusOr<ReferenceBuilding> ParseReferenceBuilding(const std::string& yaml_text, const std::string& file) {
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap()) return absl::InvalidArgumentError(absl::StrCat(file, ": top level is not a mapping"));
    Reader r(file);
    ReferenceBuilding b;
    b.name = root["name"].IsDefined() ? r.Get<std::string>(root, "name") : std::string();
    b.uuid = root["uuid"].IsDefined() ? r.Get<uint64_t>(root, "uuid") : 0;
    r.Required(root, "floors");
    r.ForEachChild(root, "floors", "floor",
                   [&b](const Reader& child, const YAML::Node& n) { b.floors.push_back(ParseFloor(child, n)); });
    if (b.floors.empty()) return absl::InvalidArgumentError(absl::StrCat(file, ": no floors"));
    return b;
  } catch (const FieldError& e) {
    return absl::InvalidArgumentError(absl::StrCat(e.message, " (line ", e.line + 1, ")"));
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(
        absl::StrCat(file, ":", e.mark.line + 1, ":", e.mark.column + 1, ": bad YAML: ", e.msg));
  } catch (const std::exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(file, ": ", e.what()));
  }
}

}  // namespace sgplan::scene

// building.yaml -> ReferenceBuilding with yaml-cpp; a context path ("floor 1 / room 7 / field uuid") is kept so
// conversion errors name the entity.
#include "core/scene/reference_building.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/bounded_yaml.h"
#include "core/common/status_macros.h"

namespace sgplan::scene {
namespace {

// Thrown inside this file only; caught in ParseReferenceBuilding.
struct FieldError {
  std::string message;
  int line;
};
struct WalkStopped {
  absl::Status status;
};

// Shared by every Reader of one parse: the stop condition, polled once per entity.
struct Walk {
  const common::Interrupt* interrupt = nullptr;
  uint32_t poll_counter = 0;
  uint64_t entities = 0;
};

// Grid dimensions are whole cell counts; beyond 2^31 no index type holds them.
constexpr double kMaxGridSide = 2147483647.0;

class Reader {
 public:
  Reader(std::string context, Walk* walk) : context_(std::move(context)), walk_(walk) {}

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

  // Finite, as every coordinate and size is: .nan and .inf are refused.
  double Finite(const YAML::Node& value, const char* key) const {
    const double x = As<double>(value, key);
    if (!std::isfinite(x)) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' is ", value.Scalar(), ", not a finite number"),
                       value.Mark().line};
    }
    return x;
  }

  double GetFinite(const YAML::Node& node, const char* key) const { return Finite(Required(node, key), key); }

  // A stairs cost: positive, or .inf (as the reference scenes write it) or absent for no stairs.
  double GetCost(const YAML::Node& node, const char* key) const {
    YAML::Node value = node[key];
    if (!value.IsDefined() || value.IsNull()) return std::numeric_limits<double>::infinity();
    const double cost = As<double>(value, key);
    if (!(cost > 0)) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' is ", value.Scalar(),
                                    "; a stairs cost must be positive, or .inf for no stairs"),
                       value.Mark().line};
    }
    return cost;
  }

  // [rows, cols]: whole numbers in 1..2^31-1.
  std::pair<int64_t, int64_t> GetGridSize(const YAML::Node& node, const char* key) const {
    const Eigen::Vector2d size = GetVector<2>(node, key);
    for (int i = 0; i < 2; ++i) {
      if (!(size[i] >= 1 && size[i] <= kMaxGridSide && size[i] == std::floor(size[i]))) {
        throw FieldError{absl::StrCat(context_, ": field '", key, "' must be two whole numbers in 1..", kMaxGridSide),
                         node[key].Mark().line};
      }
    }
    return {static_cast<int64_t>(size[0]), static_cast<int64_t>(size[1])};
  }

  // A size: finite and >= 0 in each axis.
  Eigen::Vector3d GetExtent(const YAML::Node& node, const char* key) const {
    const Eigen::Vector3d size = GetVector<3>(node, key);
    if (!(size.minCoeff() >= 0)) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' has a negative extent"), node[key].Mark().line};
    }
    return size;
  }

  template <int N>
  Eigen::Matrix<double, N, 1> GetVector(const YAML::Node& node, const char* key) const {
    YAML::Node value = Required(node, key);
    if (!value.IsSequence() || value.size() != N) {
      throw FieldError{absl::StrCat(context_, ": field '", key, "' must be a list of ", N, " numbers"),
                       value.Mark().line};
    }
    Eigen::Matrix<double, N, 1> out;
    for (int i = 0; i < N; ++i) out[i] = Finite(value[i], key);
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
      if (walk_->interrupt != nullptr && walk_->interrupt->Poll(walk_->poll_counter)) {
        throw WalkStopped{
            walk_->interrupt->ToStatus(absl::StrCat(walk_->entities, " entities of building.yaml"), "scene import")};
      }
      ++walk_->entities;
      const YAML::Node child = children.IsMap() ? it->second : *it;
      const std::string label = children.IsMap() ? it->first.Scalar() : std::string("?");
      f(Reader(absl::StrCat(context_, " / ", child_kind, " ", label), walk_), child);
    }
  }

 private:
  std::string context_;
  Walk* walk_;
};

ReferenceObject ParseObject(const Reader& r, const YAML::Node& node) {
  ReferenceObject o;
  o.id = r.Get<int64_t>(node, "id");
  o.uuid = r.Get<uint64_t>(node, "uuid");
  o.name = r.Get<std::string>(node, "name");
  o.location = r.GetVector<3>(node, "location");
  if (node["size"].IsDefined() && !node["size"].IsNull()) o.size = r.GetExtent(node, "size");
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
  if (node["size"].IsDefined() && !node["size"].IsNull()) room.size = r.GetExtent(node, "size");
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
  std::tie(f.rows, f.cols) = r.GetGridSize(node, "grid_map_size");
  f.ground_z = r.GetFinite(node, "ground_z");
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

absl::StatusOr<ReferenceBuilding> ParseReferenceBuilding(const std::string& yaml_text, const std::string& file,
                                                         const common::YamlLimits& limits,
                                                         const common::Interrupt* interrupt) {
  SGPLAN_ASSIGN_OR_RETURN(YAML::Node loaded, common::LoadBoundedYaml(yaml_text, file, limits, interrupt));
  Walk walk{interrupt};
  try {
    const YAML::Node& root = loaded;
    if (!root.IsMap()) return absl::InvalidArgumentError(absl::StrCat(file, ": top level is not a mapping"));
    Reader r(file, &walk);
    ReferenceBuilding b;
    b.name = root["name"].IsDefined() ? r.Get<std::string>(root, "name") : std::string();
    b.uuid = root["uuid"].IsDefined() ? r.Get<uint64_t>(root, "uuid") : 0;
    r.Required(root, "floors");
    r.ForEachChild(root, "floors", "floor",
                   [&b](const Reader& child, const YAML::Node& n) { b.floors.push_back(ParseFloor(child, n)); });
    if (b.floors.empty()) return absl::InvalidArgumentError(absl::StrCat(file, ": no floors"));
    return b;
  } catch (const WalkStopped& e) {
    return e.status;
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

// The native scene format: sgplan.v1.SceneGraph (proto/sgplan/v1/scene_graph.proto), converted losslessly to
// and from the core SceneGraph, and read/written as binary protobuf or as protobuf JSON.
#ifndef SGPLAN_CORE_SCENE_NATIVE_FORMAT_H_
#define SGPLAN_CORE_SCENE_NATIVE_FORMAT_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/scene/scene_graph.h"
#include "sgplan/v1/scene_graph.pb.h"

namespace sgplan::scene {

enum class NativeEncoding { kBinary, kJson };

// Core -> message. Always succeeds.
void ToProto(const SceneGraph& graph, sgplan::v1::SceneGraph* out);
// Message -> core, validated like SceneGraphBuilder::Build (errors name the node/edge/entity).
// `reach_distance` > 0 replaces the message's default_reach_distance (a load request's own, without a copy of
// the message).
absl::StatusOr<SceneGraph> FromProto(const sgplan::v1::SceneGraph& message, double reach_distance = 0);

// Bytes <-> graph. Parse errors name `source` (a file name or "request").
absl::StatusOr<std::string> SerializeScene(const SceneGraph& graph, NativeEncoding encoding);
absl::StatusOr<SceneGraph> ParseScene(absl::string_view bytes, NativeEncoding encoding, absl::string_view source);

// Files: encoding from the extension (".json" = JSON, anything else binary) unless given.
absl::Status WriteSceneFile(const SceneGraph& graph, const std::string& path);
absl::Status WriteSceneFile(const SceneGraph& graph, const std::string& path, NativeEncoding encoding);
absl::StatusOr<SceneGraph> ReadSceneFile(const std::string& path);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_NATIVE_FORMAT_H_

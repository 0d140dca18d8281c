// Loads a scene from a path of any supported form: a reference-grid directory (or its building.yaml), or a
// native file (binary protobuf, or JSON when the name ends in .json), or a Spark-DSG JSON file (detected by content;
// robot radius 0 there: Spark-DSG places carry their own clearance).
#ifndef SGPLAN_CORE_SCENE_SCENE_LOADER_H_
#define SGPLAN_CORE_SCENE_SCENE_LOADER_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/scene/grid_import.h"
#include "core/scene/scene_graph.h"

namespace sgplan::scene {

bool IsReferenceGridPath(const std::string& path);
bool IsSparkDsgPath(const std::string& path);  // a .json file whose start looks like Spark-DSG
absl::StatusOr<SceneGraph> LoadSceneFromPath(const std::string& path, const GridImportOptions& grid_options);

}  // namespace sgplan::scene

#endif  // SGPLAN_CORE_SCENE_SCENE_LOADER_H_

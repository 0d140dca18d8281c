// Loading a local scene for `sgplan scene inspect|convert`: any format scene_loader reads, with the options a
// Spark-DSG file takes (--labels label space, --robot-radius as clearance filter) applied when it is one.
#ifndef SGPLAN_CLI_LOCAL_SCENE_H_
#define SGPLAN_CLI_LOCAL_SCENE_H_

#include <optional>
#include <string>

#include "absl/status/statusor.h"
#include "core/scene/grid_import.h"
#include "core/scene/scene_graph.h"

namespace sgplan::cli {

struct LocalSceneOptions {
  scene::GridImportOptions grid;
  std::optional<double> robot_radius;  // as given on the command line (Spark-DSG: none = keep every place)
  std::string labels_path;             // Spark-DSG label space YAML; "" = the graph's own names
};

absl::StatusOr<scene::SceneGraph> LoadLocalScene(const std::string& path, const LocalSceneOptions& options);

}  // namespace sgplan::cli

#endif  // SGPLAN_CLI_LOCAL_SCENE_H_

#include "cli/local_scene.h"

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "core/scene/scene_loader.h"
#include "core/scene/spark_dsg_import.h"

namespace sgplan::cli {

absl::StatusOr<scene::SceneGraph> LoadLocalScene(const std::string& path, const LocalSceneOptions& options) {
  if (!scene::IsSparkDsgPath(path)) {
    if (!options.labels_path.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("--labels applies to Spark-DSG files; ", path, " is not one"));
    }
    scene::GridImportOptions grid = options.grid;
    if (options.robot_radius) grid.robot_radius = *options.robot_radius;
    return scene::LoadSceneFromPath(path, grid);
  }
  scene::SparkDsgImportOptions dsg;
  dsg.robot_radius = options.robot_radius.value_or(0.0);
  dsg.default_reach_distance = options.grid.default_reach_distance;
  if (!options.labels_path.empty()) {
    std::ifstream in(options.labels_path, std::ios::binary);
    if (!in) return absl::NotFoundError(absl::StrCat("cannot read label space ", options.labels_path));
    std::stringstream yaml;
    yaml << in.rdbuf();
    absl::StatusOr<scene::LabelNames> names = scene::ParseLabelSpace(yaml.str(), options.labels_path);
    if (!names.ok()) return names.status();
    dsg.label_names = *std::move(names);
  }
  return scene::ImportSparkDsgFile(path, dsg);
}

}  // namespace sgplan::cli

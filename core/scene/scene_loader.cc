// Chooses the importer by what the path is.
#include "core/scene/scene_loader.h"

#include <filesystem>

#include "absl/strings/match.h"
#include "core/scene/native_format.h"

namespace sgplan::scene {

bool IsReferenceGridPath(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return true;
  return absl::EndsWith(path, ".yaml") || absl::EndsWith(path, ".yml");
}

absl::StatusOr<SceneGraph> LoadSceneFromPath(const std::string& path, const GridImportOptions& grid_options) {
  if (IsReferenceGridPath(path)) return ImportReferenceGrid(path, grid_options);
  return ReadSceneFile(path);
}

}  // namespace sgplan::scene

// Chooses the importer by what the path is.
#include "core/scene/scene_loader.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/match.h"
#include "core/scene/native_format.h"
#include "core/scene/spark_dsg_import.h"

namespace sgplan::scene {

bool IsReferenceGridPath(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return true;
  return absl::EndsWith(path, ".yaml") || absl::EndsWith(path, ".yml");
}

bool IsSparkDsgPath(const std::string& path) {
  std::error_code error;  // a FIFO or a device would block or never end: only regular files are sniffed
  if (!absl::EndsWith(path, ".json") || !std::filesystem::is_regular_file(path, error)) return false;
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  return LooksLikeSparkDsgJson(head);
}

absl::StatusOr<SceneGraph> LoadSceneFromPath(const std::string& path, const GridImportOptions& grid_options) {
  if (IsReferenceGridPath(path)) return ImportReferenceGrid(path, grid_options);
  if (IsSparkDsgPath(path)) {
    SparkDsgImportOptions options;
    options.default_reach_distance = grid_options.default_reach_distance;
    return ImportSparkDsgFile(path, options);
  }
  return ReadSceneFile(path);
}

}  // namespace sgplan::scene

// LoadScene's scene sources beyond the native inline message: Spark-DSG files (under a data root or sent
// inline, with an optional label space) and inline native files; and the SceneInfo fields an import fills in
// (dropped edges and places, components, the source's node symbols).
#ifndef SGPLAN_SERVER_SCENE_SOURCES_H_
#define SGPLAN_SERVER_SCENE_SOURCES_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/scene/scene_graph.h"
#include "core/scene/spark_dsg_import.h"
#include "server/scene_registry.h"
#include "server/server_config.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

// The format of inline bytes or of a resolved path when the request leaves it unspecified: by content first
// (Spark-DSG), then by name.
sgplan::v1::SceneFormat DetectFileFormat(const std::string& resolved_path);
sgplan::v1::SceneFormat DetectBytesFormat(const std::string& bytes);

// Import options of a SPARK_DSG_JSON request: robot_radius and object_reach_distance as given (0 = keep every
// place / default reach), the label space from label_space_yaml or label_space_path (under a data root).
absl::StatusOr<scene::SparkDsgImportOptions> SparkDsgOptions(const sgplan::v1::LoadSceneRequest& request,
                                                             const ServerConfig& config);
// What identifies the label space in a load's deduplication key ("" when none).
std::string LabelSpaceKey(const sgplan::v1::LoadSceneRequest& request);

// Loads a Spark-DSG file (already resolved under a data root), logging what the import dropped.
absl::StatusOr<scene::SceneGraph> LoadSparkDsgPath(const std::string& path,
                                                   const scene::SparkDsgImportOptions& options);
// Loads LoadSceneRequest.file_content in the request's (or the detected) format; REFERENCE_GRID is refused.
SceneRegistry::Loader FileContentLoader(const sgplan::v1::LoadSceneRequest& request, const ServerConfig& config);

// SceneInfo fields from the graph itself (LoadScene, GetScene): dropped counts, components (scenes with source
// node ids); with_symbols adds every node's and entity's source id as the source prints it (GetScene).
void FillImportInfo(const scene::SceneGraph& graph, bool with_symbols, sgplan::v1::SceneInfo* info);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_SCENE_SOURCES_H_

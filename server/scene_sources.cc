#include "server/scene_sources.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/confined_files.h"
#include "core/common/status_macros.h"
#include "core/scene/native_format.h"
#include "core/scene/scene_loader.h"
#include "core/scene/spark_dsg_format.h"
#include "server/data_roots.h"
#include "server/log.h"
#include "server/request_limits.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// A label space is a few kB; anything much larger is not one.
constexpr uint64_t kMaxLabelSpaceBytes = 1 << 20;

scene::DsgParseLimits LimitsFor(const ServerConfig& config) {
  scene::DsgParseLimits limits;
  limits.max_bytes = config.max_message_bytes * 4;  // as for native files under a data root
  return limits;
}

void LogDropped(const scene::SceneGraph& graph, absl::string_view source) {
  const scene::ImportReport& report = graph.import_report();
  if (report.dropped_edges == 0 && report.dropped_nodes == 0) return;
  Log(LogLevel::kInfo, "scene import dropped parts of the source",
      {{"source", std::string(source)},
       {"dropped_edges", absl::StrCat(report.dropped_edges)},
       {"dropped_places", absl::StrCat(report.dropped_nodes)}});
}

}  // namespace

v1::SceneFormat DetectFileFormat(const std::string& resolved_path) {
  if (scene::IsReferenceGridPath(resolved_path)) return v1::REFERENCE_GRID;
  if (scene::IsSparkDsgPath(resolved_path)) return v1::SPARK_DSG_JSON;
  return absl::EndsWith(resolved_path, ".json") ? v1::NATIVE_JSON : v1::NATIVE_BINARY;
}

v1::SceneFormat DetectBytesFormat(const std::string& bytes) {
  if (scene::LooksLikeSparkDsgJson(bytes)) return v1::SPARK_DSG_JSON;
  const size_t first = bytes.find_first_not_of(" \t\r\n");
  return first != std::string::npos && bytes[first] == '{' ? v1::NATIVE_JSON : v1::NATIVE_BINARY;
}

absl::StatusOr<scene::SparkDsgImportOptions> SparkDsgOptions(const v1::LoadSceneRequest& request,
                                                             const ServerConfig& config) {
  scene::SparkDsgImportOptions options;
  options.robot_radius = request.robot_radius();
  if (request.object_reach_distance() > 0) options.default_reach_distance = request.object_reach_distance();
  options.limits = LimitsFor(config);
  std::string yaml, source;
  switch (request.label_space_case()) {
    case v1::LoadSceneRequest::kLabelSpaceYaml:
      yaml = request.label_space_yaml();
      source = "LoadSceneRequest.label_space_yaml";
      break;
    case v1::LoadSceneRequest::kLabelSpacePath: {
      SGPLAN_ASSIGN_OR_RETURN(
          const std::string path,
          ResolveUnderDataRoots(request.label_space_path(), config.data_roots, "LoadSceneRequest.label_space_path"));
      common::FileAccess access = SceneFileAccessOf(config);  // confined, regular files only
      access.max_file_bytes = kMaxLabelSpaceBytes;
      SGPLAN_ASSIGN_OR_RETURN(yaml, common::ReadRegularFile(path, access, "LoadSceneRequest.label_space_path"));
      source = request.label_space_path();
      break;
    }
    default:
      return options;
  }
  SGPLAN_ASSIGN_OR_RETURN(options.label_names, scene::ParseLabelSpace(yaml, source));
  return options;
}

std::string LabelSpaceKey(const v1::LoadSceneRequest& request) {
  switch (request.label_space_case()) {
    case v1::LoadSceneRequest::kLabelSpaceYaml:
      return absl::StrCat("|labels-inline=", std::hash<std::string>{}(request.label_space_yaml()));
    case v1::LoadSceneRequest::kLabelSpacePath:
      return absl::StrCat("|labels=", request.label_space_path());
    default:
      return "";
  }
}

absl::StatusOr<scene::SceneGraph> LoadSparkDsgPath(const std::string& path,
                                                   const scene::SparkDsgImportOptions& options) {
  absl::StatusOr<scene::SceneGraph> graph = scene::ImportSparkDsgFile(path, options);
  if (graph.ok()) LogDropped(*graph, path);
  return graph;
}

SceneRegistry::Loader FileContentLoader(const v1::LoadSceneRequest& request, const ServerConfig& config) {
  return [&request, &config]() -> absl::StatusOr<scene::SceneGraph> {
    const std::string& bytes = request.file_content();
    const v1::SceneFormat format =
        request.format() == v1::SCENE_FORMAT_UNSPECIFIED ? DetectBytesFormat(bytes) : request.format();
    if (format == v1::REFERENCE_GRID) {
      return absl::InvalidArgumentError(
          "LoadSceneRequest.format = REFERENCE_GRID is a directory of maps: give it as LoadSceneRequest.path");
    }
    if (format == v1::SPARK_DSG_JSON) {
      SGPLAN_ASSIGN_OR_RETURN(const scene::SparkDsgImportOptions options, SparkDsgOptions(request, config));
      absl::StatusOr<scene::SceneGraph> graph = scene::ImportSparkDsg(bytes, "LoadSceneRequest.file_content", options);
      if (graph.ok()) LogDropped(*graph, "LoadSceneRequest.file_content");
      return graph;
    }
    absl::StatusOr<scene::SceneGraph> graph = scene::ParseScene(
        bytes, format == v1::NATIVE_JSON ? scene::NativeEncoding::kJson : scene::NativeEncoding::kBinary,
        "LoadSceneRequest.file_content");
    if (!graph.ok() || request.object_reach_distance() <= 0) return graph;
    v1::SceneGraph message;
    scene::ToProto(*graph, &message);
    message.set_default_reach_distance(request.object_reach_distance());
    return scene::FromProto(message);
  };
}

void FillImportInfo(const scene::SceneGraph& graph, bool with_symbols, v1::SceneInfo* info) {
  info->set_dropped_edges(graph.import_report().dropped_edges);
  info->set_dropped_nodes(graph.import_report().dropped_nodes);
  // Graphs from robots often fall apart; grid scenes are connected by construction and can have 10^7 nodes,
  // so their components are not counted on every call.
  if (graph.has_node_external_ids()) {
    info->set_num_components(static_cast<uint32_t>(graph.CountConnectedComponents()));
  }
  if (!with_symbols) return;
  if (graph.has_node_external_ids()) {
    info->mutable_node_symbols()->Reserve(static_cast<int>(graph.num_nodes()));
    for (scene::NodeIndex n = 0; n < graph.num_nodes(); ++n) {
      info->add_node_symbols(scene::FormatNodeSymbol(*graph.FindNodeExternalId(n)));
    }
  }
  for (size_t e = 0; e < graph.num_entities(); ++e) {
    const scene::Entity& entity = graph.entity(static_cast<scene::EntityIndex>(e));
    if (entity.external_id >= 0 && graph.has_node_external_ids()) {
      (*info->mutable_entity_symbols())[entity.id] = scene::FormatNodeSymbol(static_cast<uint64_t>(entity.external_id));
    }
  }
}

}  // namespace sgplan::server

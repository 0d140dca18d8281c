#include "tests/fuzz/input_checks.h"

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "core/guide/guide_yaml.h"
#include "core/scene/grid_import.h"
#include "core/scene/native_format.h"
#include "core/scene/spark_dsg_import.h"
#include "llm_client/chat_json.h"
#include "llm_client/entity_mentions.h"
#include "llm_client/guidance_parser.h"
#include "llm_client/mission_translator.h"
#include "tests/scene/scene_test_util.h"

namespace sgplan::fuzz {
namespace {

using scene::NativeEncoding;

std::string RoundTrip(absl::string_view bytes, NativeEncoding encoding) {
  absl::StatusOr<scene::SceneGraph> graph = scene::ParseScene(bytes, encoding, "fuzz");
  if (!graph.ok()) return graph.status().message().empty() ? "error without a message" : "";
  for (NativeEncoding again : {NativeEncoding::kBinary, NativeEncoding::kJson}) {
    absl::StatusOr<std::string> encoded = scene::SerializeScene(*graph, again);
    if (!encoded.ok()) return absl::StrCat("accepted scene does not serialize: ", encoded.status().message());
    absl::StatusOr<scene::SceneGraph> decoded = scene::ParseScene(*encoded, again, "fuzz round trip");
    if (!decoded.ok()) return absl::StrCat("re-encoded scene is rejected: ", decoded.status().message());
    if (decoded->num_nodes() != graph->num_nodes() || decoded->num_edges() != graph->num_edges() ||
        decoded->num_entities() != graph->num_entities()) {
      return "round trip changed the node, edge or entity count";
    }
  }
  return "";
}

// The synthetic building's directory, written once per process and removed at exit; each input replaces one
// of its files.
struct BuildingDir {
  scene::testing::SyntheticBuilding building = scene::testing::WriteSyntheticBuilding("fuzz-grid");
  ~BuildingDir() {
    std::error_code ignored;
    std::filesystem::remove_all(building.dir, ignored);
  }
};

const scene::testing::SyntheticBuilding& Building() {
  static BuildingDir dir;
  return dir.building;
}

absl::StatusOr<scene::SceneGraph> ImportReplacing(const std::filesystem::path& file, absl::string_view contents) {
  const auto& building = Building();
  scene::testing::WriteSyntheticFiles(building);  // undo the previous input
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  }
  return scene::ImportReferenceGrid(building.dir.string(), {});
}

std::string ImportWith(const std::filesystem::path& file, absl::string_view contents) {
  absl::StatusOr<scene::SceneGraph> graph = ImportReplacing(file, contents);
  if (!graph.ok()) return graph.status().message().empty() ? "error without a message" : "";
  if (graph->num_nodes() == 0) return "accepted grid without nodes";
  return "";
}

}  // namespace

std::string CheckSceneBinary(absl::string_view bytes) { return RoundTrip(bytes, NativeEncoding::kBinary); }
std::string CheckSceneJson(absl::string_view text) { return RoundTrip(text, NativeEncoding::kJson); }

std::string CheckSparkDsgJson(absl::string_view text) {
  absl::StatusOr<scene::SceneGraph> graph = scene::ImportSparkDsg(text, "fuzz.json", {});
  if (!graph.ok()) {
    return graph.status().message().find("fuzz.json") == std::string::npos ? "error not naming the input" : "";
  }
  if (graph->num_nodes() == 0 || !graph->has_node_external_ids()) return "accepted graph without places or symbols";
  absl::StatusOr<std::string> native = scene::SerializeScene(*graph, NativeEncoding::kBinary);
  if (!native.ok()) return absl::StrCat("accepted graph does not serialize: ", native.status().message());
  absl::StatusOr<scene::SceneGraph> back = scene::ParseScene(*native, NativeEncoding::kBinary, "fuzz round trip");
  if (!back.ok()) return absl::StrCat("converted graph is rejected: ", back.status().message());
  if (back->num_nodes() != graph->num_nodes() || back->num_edges() != graph->num_edges() ||
      back->num_entities() != graph->num_entities()) {
    return "conversion changed the node, edge or entity count";
  }
  for (scene::NodeIndex n = 0; n < graph->num_nodes(); ++n) {
    if (back->FindNodeExternalId(n) != graph->FindNodeExternalId(n)) return "conversion changed a node symbol";
  }
  return "";
}

std::string CheckGridYaml(absl::string_view text) { return ImportWith(Building().dir / "building.yaml", text); }
std::string CheckGridPng(absl::string_view png) { return ImportWith(Building().dir / "room_maps" / "0.png", png); }

absl::Status ImportGridYaml(absl::string_view text) {
  return ImportReplacing(Building().dir / "building.yaml", text).status();
}

absl::Status DecodeScene(absl::string_view bytes, bool json) {
  return scene::ParseScene(bytes, json ? NativeEncoding::kJson : NativeEncoding::kBinary, "seed").status();
}

std::string CheckGuideYaml(absl::string_view text) {
  const absl::StatusOr<guide::GuideTable> table = guide::ParseGuideTableYaml(text, "fuzz");
  if (!table.ok()) return table.status().message().empty() ? "error without a message" : "";
  const std::string exported = guide::GuideTableToYaml(*table);
  const absl::StatusOr<guide::GuideTable> again = guide::ParseGuideTableYaml(exported, "fuzz round trip");
  if (!again.ok()) return absl::StrCat("exported table is rejected: ", again.status().message());
  if (again->entries() != table->entries()) return "export and re-import changed the table";
  return "";
}

absl::Status ImportGuideYaml(absl::string_view text) { return guide::ParseGuideTableYaml(text, "seed").status(); }

std::string CheckLlmAnswer(absl::string_view answer) {
  llm::SceneContext scene;
  scene.floor_ids = {0, 1};
  // Some ids of the seeds (Allensville mission 1 among them), so kept calls are exercised too.
  scene.room_ids = {1, 2, 3, 4, 9, 10};
  scene.object_ids = {5, 7, 21, 22, 41};
  scene.object_room = {{5, 1}, {7, 10}, {21, 10}, {22, 10}, {41, 2}};
  const llm::ParsedGuidance parsed = llm::ParseGuidanceAnswer(answer, scene);
  for (const auto& call : parsed.calls) {
    const bool known = call.kind == guide::GuideCall::Kind::kMove
                           ? scene.room_ids.contains(call.first) && scene.room_ids.contains(call.second)
                           : scene.object_ids.contains(call.second);
    if (!known) return absl::StrCat("kept a call naming an unknown id: ", call.first, ", ", call.second);
  }
  if (parsed.dropped_invalid < 0 || parsed.dropped_unknown < 0) return "negative drop count";
  (void)llm::ExtractFormulaCandidate(answer);
  (void)llm::ExtractEntityMentions(answer);
  (void)llm::StripCodeFences(answer);
  (void)llm::ParseChatResponseJson(answer);
  return "";
}

}  // namespace sgplan::fuzz

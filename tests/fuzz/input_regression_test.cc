// Replays the saved inputs of the scene, grid and LLM-answer fuzz targets (seeds and every input that once
// broke a property) through the same checks, in every build.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "core/common/limit_status.h"
#include "core/scene/spark_dsg_import.h"
#include "tests/fuzz/input_checks.h"
#include "tests/support/corpus_replay.h"

namespace sgplan::fuzz {
namespace {

namespace fs = std::filesystem;

void Replay(const std::string& kind, const std::function<std::string(absl::string_view)>& check) {
  testing::ReplayCorpus(std::string(SGPLAN_SOURCE_DIR) + "/tests/fuzz/corpus/" + kind, check);
}

TEST(InputFuzzRegressions, SceneBinary) { Replay("scene_binary", CheckSceneBinary); }
TEST(InputFuzzRegressions, SceneJson) { Replay("scene_json", CheckSceneJson); }
TEST(InputFuzzRegressions, GridYaml) { Replay("grid_yaml", CheckGridYaml); }
TEST(InputFuzzRegressions, GridPng) { Replay("grid_png", CheckGridPng); }
TEST(InputFuzzRegressions, LlmAnswer) { Replay("llm_answer", CheckLlmAnswer); }
TEST(InputFuzzRegressions, GuideYaml) { Replay("guide_yaml", CheckGuideYaml); }
TEST(InputFuzzRegressions, SparkDsg) { Replay("spark_dsg", CheckSparkDsgJson); }

std::string ReadSeed(const std::string& kind, const std::string& name) {
  std::ifstream in(fs::path(SGPLAN_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / kind / name, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

// The seeds must reach the accepting paths too, not only the error paths.
TEST(InputFuzzRegressions, SeedsIncludeAcceptedScenesAndGrids) {
  EXPECT_TRUE(ImportGridYaml(ReadSeed("grid_yaml", "synthetic.yaml")).ok());
  EXPECT_FALSE(ImportGridYaml(ReadSeed("grid_yaml", "truncated.yaml")).ok());
  EXPECT_TRUE(DecodeScene(ReadSeed("scene_binary", "generated_1room.pb"), /*json=*/false).ok());
  EXPECT_TRUE(DecodeScene(ReadSeed("scene_json", "generated_1room.json"), /*json=*/true).ok());
  const absl::Status tiny = DecodeScene(ReadSeed("scene_json", "tiny.json"), /*json=*/true);
  EXPECT_TRUE(tiny.ok()) << tiny;
}

// The alias seeds: the bombs are refused at the expansion limit within milliseconds, the cycles as invalid, and
// the aliases PyYAML writes for shared lists are accepted.
TEST(InputFuzzRegressions, AliasSeedsAreBoundedNotExpanded) {
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(common::ExceededLimit(ImportGuideYaml(ReadSeed("guide_yaml", "alias_bomb_650.yaml"))), "yaml_nodes");
  EXPECT_EQ(common::ExceededLimit(ImportGridYaml(ReadSeed("grid_yaml", "alias_bomb_150.yaml"))), "yaml_nodes");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  EXPECT_EQ(ImportGuideYaml(ReadSeed("guide_yaml", "alias_cycle.yaml")).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(ImportGridYaml(ReadSeed("grid_yaml", "alias_cycle.yaml")).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(ImportGuideYaml(ReadSeed("guide_yaml", "shared_lists.yaml")).ok());
  EXPECT_TRUE(ImportGridYaml(ReadSeed("grid_yaml", "synthetic.yaml")).ok());  // its affordances are an anchor
}

TEST(InputFuzzRegressions, SparkDsgSeedsIncludeAnAcceptedGraphAndEachRefusal) {
  EXPECT_TRUE(scene::ImportSparkDsg(ReadSeed("spark_dsg", "two_rooms.json"), "seed", {}).ok());
  for (const char* bad : {"duplicate_id.json", "null_position.json", "truncated.json"}) {
    EXPECT_EQ(scene::ImportSparkDsg(ReadSeed("spark_dsg", bad), "seed", {}).status().code(),
              absl::StatusCode::kInvalidArgument)
        << bad;
  }
}

}  // namespace
}  // namespace sgplan::fuzz

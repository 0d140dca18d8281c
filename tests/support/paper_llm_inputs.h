// The paper's scenes and missions from ../shared as LLM client inputs — the SceneContext of a
// scene (ids from building.yaml, hierarchy text from a mission's building_desc.yaml) and a mission's
// recorded GPT-4 files.
#ifndef SGPLAN_TESTS_SUPPORT_PAPER_LLM_INPUTS_H_
#define SGPLAN_TESTS_SUPPORT_PAPER_LLM_INPUTS_H_

#include <optional>
#include <string>

#include "llm_client/scene_context.h"

namespace sgplan::llm::testing {

struct PaperMission {
  std::string scene;
  int number = 0;
  std::string dir;
  std::string nl_instructions;       // NL_instructions.txt
  std::string nl_instructions_uuid;  // NL_instructions_uuid.txt
  std::string gpt_formula;           // GPT_LTL_formula.txt
  std::string spot_formula;          // Spot_LTL_formula.txt
  std::string ap_dict;               // ap_dict.txt
};

std::string PaperScenesDir();  // empty when ../shared is absent
std::string ReadFileText(const std::string& path);
std::optional<PaperMission> LoadPaperMission(const std::string& scene, int number);
// Ids and room names from building.yaml; hierarchy from missions/1/building_desc.yaml.
std::optional<SceneContext> LoadPaperSceneContext(const std::string& scene);

}  // namespace sgplan::llm::testing

#endif  // SGPLAN_TESTS_SUPPORT_PAPER_LLM_INPUTS_H_

#include "tests/support/paper_llm_inputs.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/ascii.h"
#include "yaml-cpp/yaml.h"

namespace sgplan::llm::testing {

std::string PaperScenesDir() {
  std::string dir = std::string(SGPLAN_SHARED_DIR) + "/data/paper-scenes";
  return std::filesystem::exists(dir) ? dir : "";
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<PaperMission> LoadPaperMission(const std::string& scene, int number) {
  const std::string root = PaperScenesDir();
  if (root.empty()) return std::nullopt;
  PaperMission m;
  m.scene = scene;
  m.number = number;
  m.dir = root + "/" + scene + "/missions/" + std::to_string(number);
  auto read = [&](const char* name) {
    return std::string(absl::StripAsciiWhitespace(ReadFileText(m.dir + "/" + name)));
  };
  m.nl_instructions = read("NL_instructions.txt");
  m.nl_instructions_uuid = read("NL_instructions_uuid.txt");
  m.gpt_formula = read("GPT_LTL_formula.txt");
  m.spot_formula = read("Spot_LTL_formula.txt");
  m.ap_dict = read("ap_dict.txt");
  if (m.nl_instructions.empty() || m.gpt_formula.empty()) return std::nullopt;
  return m;
}

std::optional<SceneContext> LoadPaperSceneContext(const std::string& scene) {
  const std::string root = PaperScenesDir();
  if (root.empty()) return std::nullopt;
  SceneContext context;
  try {
    YAML::Node building = YAML::LoadFile(root + "/" + scene + "/building.yaml");
    for (const auto& floor : building["floors"]) {
      if (floor.second["uuid"]) context.floor_ids.insert(floor.second["uuid"].as<int64_t>());
      if (floor.second["id"]) context.floor_ids.insert(floor.second["id"].as<int64_t>());
      for (const auto& room : floor.second["rooms"]) {
        const int64_t room_uuid = room.second["uuid"].as<int64_t>();
        context.room_ids.insert(room_uuid);
        if (room.second["name"]) context.room_names[room_uuid] = room.second["name"].as<std::string>();
        if (!room.second["objects"] || !room.second["objects"].IsMap()) continue;
        for (const auto& object : room.second["objects"]) {
          const int64_t object_uuid = object.second["uuid"].as<int64_t>();
          context.object_ids.insert(object_uuid);
          context.object_room[object_uuid] = room_uuid;
        }
      }
    }
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
  context.hierarchy_yaml = ReadFileText(root + "/" + scene + "/missions/1/building_desc.yaml");
  return context;
}

}  // namespace sgplan::llm::testing

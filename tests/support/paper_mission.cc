#include "tests/support/paper_mission.h"

#include <fstream>
#include <sstream>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "core/guide/guide_yaml.h"
#include "core/ltl/hoa.h"

namespace sgplan::plan {
namespace {

absl::StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", path));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

using JsonFields = google::protobuf::Map<std::string, google::protobuf::Value>;

absl::StatusOr<google::protobuf::Struct> LoadJsonStruct(const std::string& path) {
  SGPLAN_ASSIGN_OR_RETURN(auto text, ReadFile(path));
  google::protobuf::Struct root;
  const auto st = google::protobuf::util::JsonStringToMessage(text, &root);
  if (!st.ok()) return absl::InvalidArgumentError(absl::StrCat(path, ": ", st.ToString()));
  return root;
}

absl::StatusOr<const google::protobuf::RepeatedPtrField<google::protobuf::Value>*> ArrayField(const JsonFields& fields,
                                                                                              const std::string& key,
                                                                                              const std::string& path) {
  const auto it = fields.find(key);
  if (it == fields.end() || !it->second.has_list_value()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": no '", key, "' array"));
  }
  return &it->second.list_value().values();
}

double NumberField(const JsonFields& fields, const std::string& key) {
  const auto it = fields.find(key);
  return it == fields.end() ? 0.0 : it->second.number_value();
}

std::optional<double> OptionalNumberField(const JsonFields& fields, const std::string& key) {
  const auto it = fields.find(key);
  if (it == fields.end() || !it->second.has_number_value()) return std::nullopt;
  return it->second.number_value();
}

std::string StringField(const JsonFields& fields, const std::string& key) {
  const auto it = fields.find(key);
  return it == fields.end() ? std::string() : it->second.string_value();
}

absl::StatusOr<YAML::Node> LoadYaml(const std::string& path) {
  SGPLAN_ASSIGN_OR_RETURN(auto text, ReadFile(path));
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ":", e.mark.line + 1, ": ", e.what()));
  }
}

}  // namespace

absl::StatusOr<PaperMission> LoadPaperMission(const std::string& mission_dir, int number) {
  PaperMission m;
  m.number = number;
  m.dir = mission_dir;
  SGPLAN_ASSIGN_OR_RETURN(auto formula, ReadFile(mission_dir + "/Spot_LTL_formula.txt"));
  m.spot_formula = std::string(absl::StripAsciiWhitespace(formula));
  const std::string aut_path = mission_dir + "/automaton.aut";
  SGPLAN_ASSIGN_OR_RETURN(auto aut, ReadFile(aut_path));
  SGPLAN_ASSIGN_OR_RETURN(m.hoa_dfa, ltl::ParseHoa(aut, aut_path));
  m.aliases = m.hoa_dfa.propositions();

  const std::string desc_path = mission_dir + "/ap_desc.yaml";
  SGPLAN_ASSIGN_OR_RETURN(auto desc, LoadYaml(desc_path));
  try {
    // Every described proposition, also those Spot simplified out of the automaton (Allensville 3's p3).
    for (const auto& entry : desc) {
      const std::string alias = entry.first.as<std::string>();
      const YAML::Node& d = entry.second;
      const std::string type = d["type"].as<std::string>();
      scene::Proposition p;
      p.entity_id = d["uuid"].as<uint64_t>();
      if (type == "kReachObject") {
        p.kind = scene::PropositionKind::kReachObject;
        if (d["reach_distance"] && d["reach_distance"].as<double>() >= 0.0) {
          p.reach_distance = d["reach_distance"].as<double>();
        }
      } else if (type == "kEnterRoom") {
        p.kind = scene::PropositionKind::kEnterRoom;
      } else {
        return absl::InvalidArgumentError(absl::StrCat(desc_path, ": ", alias, " has unknown type '", type, "'"));
      }
      m.described[alias] = p;
    }
    for (const std::string& alias : m.aliases) {
      auto it = m.described.find(alias);
      if (it == m.described.end()) {
        return absl::NotFoundError(absl::StrCat(desc_path, ": no entry for proposition ", alias));
      }
      m.propositions.push_back(scene::FormatProposition(it->second));
      m.scene_propositions.push_back(it->second);
    }
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(desc_path, ":", e.mark.line + 1, ": ", e.what()));
  }
  SGPLAN_ASSIGN_OR_RETURN(m.guide, guide::ReadGuideTableFile(mission_dir + "/llm_heuristic.yaml"));
  return m;
}

absl::StatusOr<std::vector<std::array<int32_t, 3>>> LoadPaperStarts(const std::string& path) {
  SGPLAN_ASSIGN_OR_RETURN(auto y, LoadYaml(path));
  std::vector<std::array<int32_t, 3>> starts;
  try {
    for (const YAML::Node& s : y) starts.push_back({s[0].as<int32_t>(), s[1].as<int32_t>(), s[2].as<int32_t>()});
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ":", e.mark.line + 1, ": ", e.what()));
  }
  return starts;
}

PaperRadii PaperRadiiFor(const std::string& scene_name) {
  if (scene_name == "Allensville") return {0.15, 0.7};
  return {0.2, 0.7};
}

absl::StatusOr<std::vector<ExactResult>> LoadExactResults(const std::string& path) {
  SGPLAN_ASSIGN_OR_RETURN(auto root, LoadJsonStruct(path));
  std::vector<ExactResult> out;
  SGPLAN_ASSIGN_OR_RETURN(auto runs, ArrayField(root.fields(), "runs", path));
  for (const auto& v : *runs) {
    const JsonFields& f = v.struct_value().fields();
    ExactResult r;
    r.scene = StringField(f, "scene");
    r.mission = static_cast<int>(NumberField(f, "mission"));
    r.start = static_cast<int>(NumberField(f, "start"));
    r.status = StringField(f, "status");
    r.optimal_cost = OptionalNumberField(f, "optimal_cost");
    r.dijkstra_ms = NumberField(f, "dijkstra_ms");
    r.settled_states = static_cast<uint64_t>(NumberField(f, "settled_states"));
    out.push_back(r);
  }
  return out;
}

absl::StatusOr<std::vector<HardMission>> LoadHardMissions(const std::string& path) {
  SGPLAN_ASSIGN_OR_RETURN(auto root, LoadJsonStruct(path));
  SGPLAN_ASSIGN_OR_RETURN(auto missions, ArrayField(root.fields(), "missions", path));
  std::vector<HardMission> out;
  for (const auto& v : *missions) {
    const JsonFields& f = v.struct_value().fields();
    HardMission m;
    m.scene = StringField(f, "scene");
    m.mission = static_cast<int>(NumberField(f, "mission"));
    m.shape = StringField(f, "shape");
    m.formula_infix = StringField(f, "formula_infix");
    m.radii = {NumberField(f, "robot_radius"), NumberField(f, "reach")};
    if (m.scene.empty() || m.formula_infix.empty() || !(m.radii.robot_radius >= 0) || !(m.radii.reach_distance > 0)) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, ": mission ", out.size() + 1, " lacks its scene, formula_infix, robot_radius or reach"));
    }
    SGPLAN_ASSIGN_OR_RETURN(auto runs, ArrayField(f, "runs", path));
    for (const auto& rv : *runs) {
      const JsonFields& rf = rv.struct_value().fields();
      m.runs.push_back({static_cast<int>(NumberField(rf, "start")), StringField(rf, "status"),
                        OptionalNumberField(rf, "optimal_cost"), static_cast<uint64_t>(NumberField(rf, "settled"))});
    }
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace sgplan::plan

#include "core/plan/paper_mission.h"

#include <fstream>
#include <sstream>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>
#include <yaml-cpp/yaml.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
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

absl::StatusOr<YAML::Node> LoadYaml(const std::string& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  try {
    return YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(path, ":", e.mark.line + 1, ": ", e.what()));
  }
}

}  // namespace

absl::StatusOr<PaperMission> LoadPaperMission(const std::string& mission_dir, int number) {
  PaperMission m;
  m.number = number;
  m.dir = mission_dir;
  auto formula = ReadFile(mission_dir + "/Spot_LTL_formula.txt");
  if (!formula.ok()) return formula.status();
  m.spot_formula = std::string(absl::StripAsciiWhitespace(*formula));
  const std::string aut_path = mission_dir + "/automaton.aut";
  auto aut = ReadFile(aut_path);
  if (!aut.ok()) return aut.status();
  auto dfa = ltl::ParseHoa(*aut, aut_path);
  if (!dfa.ok()) return dfa.status();
  m.hoa_dfa = *std::move(dfa);
  m.aliases = m.hoa_dfa.propositions();

  const std::string desc_path = mission_dir + "/ap_desc.yaml";
  auto desc = LoadYaml(desc_path);
  if (!desc.ok()) return desc.status();
  try {
    // Every described proposition, also those Spot simplified out of the automaton (Allensville 3's p3).
    for (const auto& entry : *desc) {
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
  auto guide = guide::ReadGuideTableFile(mission_dir + "/llm_heuristic.yaml");
  if (!guide.ok()) return guide.status();
  m.guide = *std::move(guide);
  return m;
}

absl::StatusOr<std::vector<std::array<int32_t, 3>>> LoadPaperStarts(const std::string& path) {
  auto y = LoadYaml(path);
  if (!y.ok()) return y.status();
  std::vector<std::array<int32_t, 3>> starts;
  try {
    for (const YAML::Node& s : *y) starts.push_back({s[0].as<int32_t>(), s[1].as<int32_t>(), s[2].as<int32_t>()});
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
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  google::protobuf::Struct root;
  const auto st = google::protobuf::util::JsonStringToMessage(*text, &root);
  if (!st.ok()) return absl::InvalidArgumentError(absl::StrCat(path, ": ", st.ToString()));
  std::vector<ExactResult> out;
  const auto it = root.fields().find("runs");
  if (it == root.fields().end()) return absl::InvalidArgumentError(absl::StrCat(path, ": no 'runs' array"));
  for (const auto& v : it->second.list_value().values()) {
    const auto& f = v.struct_value().fields();
    ExactResult r;
    auto num = [&](const char* key) {
      const auto i = f.find(key);
      return i == f.end() ? 0.0 : i->second.number_value();
    };
    r.scene = f.count("scene") ? f.at("scene").string_value() : "";
    r.mission = static_cast<int>(num("mission"));
    r.start = static_cast<int>(num("start"));
    r.status = f.count("status") ? f.at("status").string_value() : "";
    if (f.count("optimal_cost") && f.at("optimal_cost").has_number_value()) {
      r.optimal_cost = f.at("optimal_cost").number_value();
    }
    r.dijkstra_ms = num("dijkstra_ms");
    r.settled_states = static_cast<uint64_t>(num("settled_states"));
    out.push_back(r);
  }
  return out;
}

}  // namespace sgplan::plan

// `sgplan scene inspect|convert|generate`: local scene tools over core/scene (no server needed).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "cli/cli_command.h"
#include "cli/local_scene.h"
#include "core/scene/attribute_hierarchy.h"
#include "core/scene/generator.h"
#include "core/scene/native_format.h"
#include "core/scene/scene_loader.h"
#include "core/scene/spark_dsg_format.h"

namespace sgplan::cli {
namespace {

// Splits args into positionals and --name VALUE / --name=VALUE options (flags listed in `flags` take no value).
struct ParsedArgs {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;
  std::string error;
};

ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<std::string>& flags) {
  ParsedArgs out;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) != 0) {
      out.positional.push_back(a);
      continue;
    }
    const size_t eq = a.find('=');
    std::string name = a.substr(2, eq == std::string::npos ? std::string::npos : eq - 2);
    if (std::find(flags.begin(), flags.end(), name) != flags.end()) {
      out.options.emplace_back(name, "1");
    } else if (eq != std::string::npos) {
      out.options.emplace_back(name, a.substr(eq + 1));
    } else if (i + 1 < args.size()) {
      out.options.emplace_back(name, args[++i]);
    } else {
      out.error = "option --" + name + " needs a value";
    }
  }
  return out;
}

bool ReadSceneOptions(const ParsedArgs& parsed, const char* command, LocalSceneOptions* scene_options,
                      std::vector<std::string>* unknown) {
  for (const auto& [name, value] : parsed.options) {
    if (name == "labels") {
      scene_options->labels_path = value;
      continue;
    }
    double number = 0;
    if (name != "robot-radius" && name != "reach") {
      unknown->push_back(name);
      continue;
    }
    if (!absl::SimpleAtod(value, &number)) {
      std::fprintf(stderr, "sgplan %s: --%s needs a number, got '%s'\n", command, name.c_str(), value.c_str());
      return false;
    }
    if (name == "robot-radius") {
      scene_options->robot_radius = number;
    } else {
      scene_options->grid.default_reach_distance = number;
    }
  }
  return true;
}

int RunInspect(const GlobalOptions&, const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {"hierarchy"});
  LocalSceneOptions scene_options;
  std::vector<std::string> rest;
  if (!parsed.error.empty() || parsed.positional.size() != 1 ||
      !ReadSceneOptions(parsed, "scene inspect", &scene_options, &rest)) {
    std::fprintf(stderr,
                 "usage: sgplan scene inspect PATH [--robot-radius M] [--reach M] [--labels YAML] [--hierarchy]\n");
    return kExitUsage;
  }
  bool print_hierarchy = false;
  for (const std::string& name : rest) {
    if (name != "hierarchy") {
      std::fprintf(stderr, "sgplan scene inspect: unknown option --%s\n", name.c_str());
      return kExitUsage;
    }
    print_hierarchy = true;
  }
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<scene::SceneGraph> graph = LoadLocalScene(parsed.positional[0], scene_options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!graph.ok()) {
    std::fprintf(stderr, "sgplan scene inspect: %s\n", std::string(graph.status().message()).c_str());
    return kExitFailure;
  }
  const scene::AttributeHierarchy hierarchy = scene::BuildAttributeHierarchy(*graph);
  std::printf("scene:                %s\n", graph->name().c_str());
  std::printf("floors:               %zu\n", graph->floors().size());
  std::printf("rooms:                %zu\n", graph->rooms().size());
  std::printf("objects:              %zu\n", graph->objects().size());
  if (!graph->customs().empty()) std::printf("other entities:       %zu\n", graph->customs().size());
  std::printf("nodes:                %zu\n", graph->num_nodes());
  std::printf("edges (directed):     %zu\n", graph->num_edges());
  std::printf("connected components: %zu\n", graph->CountConnectedComponents());
  if (graph->has_node_external_ids()) {
    std::printf("source node ids:      %s .. %s\n", scene::FormatNodeSymbol(*graph->FindNodeExternalId(0)).c_str(),
                scene::FormatNodeSymbol(*graph->FindNodeExternalId(graph->num_nodes() - 1)).c_str());
  }
  std::printf("dropped edges:        %llu (an end not in the source)\n",
              static_cast<unsigned long long>(graph->import_report().dropped_edges));
  std::printf("dropped nodes:        %llu (robot radius)\n",
              static_cast<unsigned long long>(graph->import_report().dropped_nodes));
  std::printf("memory:               %.1f MB\n", graph->MemoryBytes() / 1e6);
  std::printf("import time:          %.1f ms\n", ms);
  std::printf("default reach:        %.3f m\n", graph->default_reach_distance());
  std::printf("attribute hierarchy:  %zu bytes, ~%zu tokens\n", hierarchy.bytes, hierarchy.approx_tokens);
  for (const scene::GridFloor& g : graph->grid_floors()) {
    const scene::Entity& floor = graph->entity(g.floor);
    std::printf(
        "grid floor %llu (%s): %d x %d cells, resolution %.4f x %.4f m, origin (%.3f, %.3f), z %.3f, %zu nodes\n",
        static_cast<unsigned long long>(floor.id), floor.name.c_str(), g.rows, g.cols, g.resolution.x(),
        g.resolution.y(), g.origin.x(), g.origin.y(), g.ground_z, graph->members(g.floor).size());
  }
  if (print_hierarchy) std::printf("---\n%s", hierarchy.yaml.c_str());
  return kExitOk;
}

int RunConvert(const GlobalOptions&, const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {});
  LocalSceneOptions scene_options;
  std::vector<std::string> rest;
  if (!parsed.error.empty() || parsed.positional.size() != 2 ||
      !ReadSceneOptions(parsed, "scene convert", &scene_options, &rest) || !rest.empty()) {
    std::fprintf(stderr,
                 "usage: sgplan scene convert PATH OUT(.pb|.json) [--robot-radius M] [--reach M] [--labels YAML]\n");
    return kExitUsage;
  }
  absl::StatusOr<scene::SceneGraph> graph = LoadLocalScene(parsed.positional[0], scene_options);
  if (!graph.ok()) {
    std::fprintf(stderr, "sgplan scene convert: %s\n", std::string(graph.status().message()).c_str());
    return kExitFailure;
  }
  if (absl::Status s = scene::WriteSceneFile(*graph, parsed.positional[1]); !s.ok()) {
    std::fprintf(stderr, "sgplan scene convert: %s\n", std::string(s.message()).c_str());
    return kExitFailure;
  }
  std::printf("wrote %s: %zu nodes, %zu edges, %zu entities\n", parsed.positional[1].c_str(), graph->num_nodes(),
              graph->num_edges(), graph->num_entities());
  return kExitOk;
}

int RunGenerate(const GlobalOptions&, const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, {"demo"});
  const char* usage =
      "usage: sgplan scene generate [--demo] [--seed N] [--floors F] [--rooms-per-floor R] [--room-cells C]\n"
      "         [--corridor-cells W] [--objects-per-room K] [--resolution M] [--nodes N] OUT(.pb|.json)\n";
  if (!parsed.error.empty() || parsed.positional.size() != 1) {
    std::fprintf(stderr, "%s", usage);
    return kExitUsage;
  }
  scene::GeneratorParams p;
  uint64_t nodes = 0;
  for (const auto& [name, value] : parsed.options) {
    if (name == "demo") {
      p = scene::DemoSceneParams();
      continue;
    }
    bool ok = true;
    if (name == "seed") {
      ok = absl::SimpleAtoi(value, &p.seed);
    } else if (name == "floors") {
      ok = absl::SimpleAtoi(value, &p.floors);
    } else if (name == "rooms-per-floor") {
      ok = absl::SimpleAtoi(value, &p.rooms_per_floor);
    } else if (name == "room-cells") {
      ok = absl::SimpleAtoi(value, &p.room_cells);
    } else if (name == "corridor-cells") {
      ok = absl::SimpleAtoi(value, &p.corridor_cells);
    } else if (name == "objects-per-room") {
      ok = absl::SimpleAtoi(value, &p.objects_per_room);
    } else if (name == "resolution") {
      ok = absl::SimpleAtod(value, &p.resolution);
    } else if (name == "nodes") {
      ok = absl::SimpleAtoi(value, &nodes);
    } else {
      std::fprintf(stderr, "sgplan scene generate: unknown option --%s\n%s", name.c_str(), usage);
      return kExitUsage;
    }
    if (!ok) {
      std::fprintf(stderr, "sgplan scene generate: bad value '%s' for --%s\n", value.c_str(), name.c_str());
      return kExitUsage;
    }
  }
  if (nodes > 0) {
    const scene::GeneratorParams sized = scene::GeneratorParams::ForNodeCount(nodes, p.floors, p.seed);
    p.room_cells = sized.room_cells;
    p.corridor_cells = sized.corridor_cells;
    p.rooms_per_floor = sized.rooms_per_floor;
  }
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<scene::SceneGraph> graph = scene::GenerateBuilding(p);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (!graph.ok()) {
    std::fprintf(stderr, "sgplan scene generate: %s\n", std::string(graph.status().message()).c_str());
    return kExitFailure;
  }
  if (absl::Status s = scene::WriteSceneFile(*graph, parsed.positional[0]); !s.ok()) {
    std::fprintf(stderr, "sgplan scene generate: %s\n", std::string(s.message()).c_str());
    return kExitFailure;
  }
  std::printf("wrote %s: %zu floors, %zu rooms, %zu objects, %zu nodes, %zu edges (generated in %.1f ms)\n",
              parsed.positional[0].c_str(), graph->floors().size(), graph->rooms().size(), graph->objects().size(),
              graph->num_nodes(), graph->num_edges(), ms);
  return kExitOk;
}

}  // namespace

std::vector<CliCommand> SceneCommands() {
  return {
      {{"scene", "inspect"},
       "PATH [--robot-radius M] [--reach M] [--labels YAML]",
       "summarise a scene (grid dir, native file or Spark-DSG JSON)",
       RunInspect},
      {{"scene", "convert"},
       "PATH OUT [--labels YAML]",
       "convert a scene (grid dir, native or Spark-DSG) to native (.pb binary, .json JSON)",
       RunConvert},
      {{"scene", "generate"}, "[--demo] [--seed N] [--floors F] ... OUT", "generate a building scene", RunGenerate},
  };
}

}  // namespace sgplan::cli

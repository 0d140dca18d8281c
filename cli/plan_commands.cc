// Remote commands for paths: plan (prints the stream live, then the path room by room), validate, render.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "cli/cli_args.h"
#include "cli/rpc_client.h"
#include "core/common/status_macros.h"

namespace sgplan::cli {
namespace {

namespace v1 = ::sgplan::v1;

// "kitchen (room_4) -> corridor (room_1) -> ..." from the waypoints' rooms, runs collapsed.
std::string RoomSummary(const v1::PlanUpdate& update) {
  std::vector<std::string> rooms;
  uint64_t last_room = UINT64_MAX;
  uint64_t last_floor = UINT64_MAX;
  for (const auto& waypoint : update.path()) {
    if (waypoint.room_id() == last_room && waypoint.floor_id() == last_floor) continue;
    std::string name = waypoint.room_id() == 0 ? std::string("(no room)")
                                               : absl::StrCat(waypoint.room_name(), " (room_", waypoint.room_id(), ")");
    if (waypoint.floor_id() != last_floor && last_floor != UINT64_MAX) {
      name = absl::StrCat("[floor_", waypoint.floor_id(), "] ", name);
    }
    rooms.push_back(std::move(name));
    last_room = waypoint.room_id();
    last_floor = waypoint.floor_id();
  }
  return absl::StrJoin(rooms, " -> ");
}

std::vector<uint64_t> PathNodes(const v1::PlanUpdate& update) {
  std::vector<uint64_t> nodes;
  for (const auto& waypoint : update.path()) nodes.push_back(waypoint.node());
  return nodes;
}

int WriteRenders(const GlobalOptions& options, const std::string& scene, const std::string& mission,
                 const std::vector<uint64_t>& nodes, const std::string& format, const std::string& out_dir) {
  v1::RenderPlanRequest request;
  request.set_scene_id(scene);
  request.set_mission_id(mission);
  for (uint64_t n : nodes) request.add_nodes(n);
  request.set_image_format(format);
  grpc::ClientContext context;
  v1::RenderPlanResponse response;
  const grpc::Status status = PlannerStub(options)->RenderPlan(&context, request, &response);
  if (!status.ok()) return ReportRpcError("render", status);
  std::error_code error;
  std::filesystem::create_directories(out_dir, error);
  for (const auto& floor : response.floors()) {
    const std::string path = absl::StrCat(out_dir, "/", scene, "_floor_", floor.floor_id(), ".",
                                          floor.mime_type() == "image/png" ? "png" : "svg");
    std::ofstream out(path, std::ios::binary);
    out << floor.image();
    if (!out) {
      std::fprintf(stderr, "sgplan render: cannot write %s\n", path.c_str());
      return kExitFailure;
    }
    std::printf("wrote %s\n", path.c_str());
  }
  return kExitOk;
}

absl::Status SetStart(const ParsedArgs& args, v1::PlanRequest* request) {
  int given = 0;
  if (auto node = args.Get("start-node")) {
    uint64_t value = 0;
    if (!absl::SimpleAtoi(*node, &value)) return absl::InvalidArgumentError("--start-node takes a node index");
    request->set_start_node(value);
    ++given;
  }
  if (auto cell = args.Get("start-cell")) {
    auto values = ParseUintList(*cell, "--start-cell");
    if (!values.ok() || values->size() != 3) return absl::InvalidArgumentError("--start-cell takes ROW,COL,FLOOR");
    request->mutable_start_cell()->set_row(static_cast<int32_t>((*values)[0]));
    request->mutable_start_cell()->set_col(static_cast<int32_t>((*values)[1]));
    request->mutable_start_cell()->set_floor(static_cast<int32_t>((*values)[2]));
    ++given;
  }
  if (auto position = args.Get("start-position")) {
    auto values = ParseDoubleList(*position, "--start-position");
    if (!values.ok() || values->size() != 3) return absl::InvalidArgumentError("--start-position takes X,Y,Z");
    request->mutable_start_position()->set_x((*values)[0]);
    request->mutable_start_position()->set_y((*values)[1]);
    request->mutable_start_position()->set_z((*values)[2]);
    ++given;
  }
  // A travelled path stands for the start: the plan goes on from its last node.
  if (given == 0 && args.Has("travelled")) return absl::OkStatus();
  if (given != 1) {
    return absl::InvalidArgumentError("give exactly one of --start-node, --start-cell, --start-position");
  }
  return absl::OkStatus();
}

// --from-state Q (an automaton state, as the waypoints report it) or --travelled N1,N2,... (the nodes driven so far).
absl::Status SetProgress(const ParsedArgs& args, v1::PlanRequest* request) {
  const auto state = args.Get("from-state");
  const auto travelled = args.Get("travelled");
  if (state && travelled) return absl::InvalidArgumentError("give at most one of --from-state, --travelled");
  if (state) {
    uint32_t q = 0;
    if (!absl::SimpleAtoi(*state, &q)) return absl::InvalidArgumentError("--from-state takes an automaton state");
    request->mutable_progress()->set_automaton_state(q);
  }
  if (travelled) {
    SGPLAN_ASSIGN_OR_RETURN(const std::vector<uint64_t> nodes, ParseUintList(*travelled, "--travelled"));
    for (uint64_t n : nodes) request->mutable_progress()->mutable_travelled()->add_nodes(n);
  }
  return absl::OkStatus();
}

int Plan(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw,
                        {"start-node", "start-cell", "start-position", "from-state", "travelled", "config",
                         "time-limit", "render", "render-format", "deadline"},
                        {"json", "quiet", "waypoints"});
  if (!args.ok()) return ReportUsage("plan", std::string(args.status().message()));
  if (args->positionals.size() != 2) return ReportUsage("plan", "give SCENE_ID and MISSION_ID");
  v1::PlanRequest request;
  request.set_scene_id(args->positionals[0]);
  request.set_mission_id(args->positionals[1]);
  if (absl::Status s = SetStart(*args, &request); !s.ok()) return ReportUsage("plan", std::string(s.message()));
  if (absl::Status s = SetProgress(*args, &request); !s.ok()) return ReportUsage("plan", std::string(s.message()));
  if (auto config = args->Get("config")) {
    v1::PlannerConfig value;
    if (!v1::PlannerConfig_Parse(*config, &value)) {
      return ReportUsage("plan", "--config is one of ALL, NO_LLM, ASTAR, OCC, OBJ, ROOM, FLR");
    }
    request.set_config(value);
  }
  double seconds = 0;
  if (auto limit = args->Get("time-limit")) {
    if (!absl::SimpleAtod(*limit, &seconds)) return ReportUsage("plan", "--time-limit takes seconds");
    request.set_time_limit_s(seconds);
  }
  grpc::ClientContext context;
  if (auto deadline = args->Get("deadline")) {
    if (!absl::SimpleAtod(*deadline, &seconds)) return ReportUsage("plan", "--deadline takes seconds");
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::microseconds(static_cast<int64_t>(seconds * 1e6)));
  }
  const bool json = args->Has("json");
  auto reader = PlannerStub(options)->Plan(&context, request);
  v1::PlanUpdate update, last;
  bool any = false;
  if (!json) std::printf("%5s %12s %8s %10s %12s  %s\n", "iter", "cost", "bound", "elapsed_s", "expansions", "status");
  while (reader->Read(&update)) {
    any = true;
    if (json) {
      std::printf("%s\n", ToJsonLine(update).c_str());
    } else {
      std::printf("%5u %12.4f %8.3f %10.4f %12llu  %s%s%s\n", update.iteration(), update.cost(),
                  update.suboptimality_bound(), update.elapsed_s(),
                  static_cast<unsigned long long>(update.expansions()), v1::PlanStatus_Name(update.status()).c_str(),
                  update.message().empty() ? "" : ": ", update.message().c_str());
    }
    std::fflush(stdout);
    if (update.path_size() > 0) last = update;
    if (update.status() != v1::IMPROVED) last.set_status(update.status());
  }
  const grpc::Status status = reader->Finish();
  if (!status.ok()) {
    if (any && last.path_size() > 0 && !json) std::printf("best path so far: %s\n", RoomSummary(last).c_str());
    return ReportRpcError("plan", status);
  }
  if (last.path_size() == 0) return kExitFailure;  // INFEASIBLE (printed above)
  if (!json && !args->Has("quiet")) {
    std::printf("path: %d waypoints, cost %.4f\n  %s\n", last.path_size(), last.cost(), RoomSummary(last).c_str());
  }
  if (args->Has("waypoints")) {
    // One line per waypoint, for scripts that drive the path: node, room id (0: none), automaton state.
    for (const v1::Waypoint& w : last.path()) {
      std::printf("waypoint %llu %llu %u\n", static_cast<unsigned long long>(w.node()),
                  static_cast<unsigned long long>(w.room_id()), w.automaton_state());
    }
  }
  if (auto dir = args->Get("render")) {
    return WriteRenders(options, request.scene_id(), request.mission_id(), PathNodes(last),
                        args->Get("render-format").value_or("svg"), *dir);
  }
  return kExitOk;
}

int Validate(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"nodes", "cost"});
  if (!args.ok() || args->positionals.size() != 2 || !args->Has("nodes")) {
    return ReportUsage("validate", "give SCENE_ID MISSION_ID --nodes N1,N2,... [--cost C]");
  }
  auto nodes = ParseUintList(*args->Get("nodes"), "--nodes");
  if (!nodes.ok()) return ReportUsage("validate", std::string(nodes.status().message()));
  v1::ValidatePathRequest request;
  request.set_scene_id(args->positionals[0]);
  request.set_mission_id(args->positionals[1]);
  for (uint64_t n : *nodes) request.add_nodes(n);
  double cost = 0;
  if (auto c = args->Get("cost")) {
    if (!absl::SimpleAtod(*c, &cost)) return ReportUsage("validate", "--cost takes a number");
    request.set_claimed_cost(cost);
  }
  grpc::ClientContext context;
  v1::ValidatePathResponse response;
  const grpc::Status status = PlannerStub(options)->ValidatePath(&context, request, &response);
  if (!status.ok()) return ReportRpcError("validate", status);
  std::printf("%s: cost %.6f, mission %s%s%s\n", response.valid() ? "valid" : "INVALID", response.cost(),
              response.accepted() ? "accomplished" : "not accomplished", response.reason().empty() ? "" : "; ",
              response.reason().c_str());
  return response.valid() ? kExitOk : kExitFailure;
}

int Render(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw, {"nodes", "format", "out"});
  if (!args.ok() || args->positionals.size() != 2) {
    return ReportUsage("render", "give SCENE_ID MISSION_ID [--nodes N1,N2,...] [--format svg|png] [--out DIR]");
  }
  std::vector<uint64_t> nodes;
  if (auto list = args->Get("nodes")) {
    auto parsed = ParseUintList(*list, "--nodes");
    if (!parsed.ok()) return ReportUsage("render", std::string(parsed.status().message()));
    nodes = *parsed;
  }
  return WriteRenders(options, args->positionals[0], args->positionals[1], nodes, args->Get("format").value_or("svg"),
                      args->Get("out").value_or("."));
}

}  // namespace

std::vector<CliCommand> PlanCommands() {
  return {
      {{"plan"},
       "SCENE_ID MISSION_ID --start-node N|--start-cell R,C,F|--start-position X,Y,Z "
       "[--from-state Q|--travelled N1,N2,...] [--config C] [--time-limit S] [--deadline S] [--render DIR] [--json] "
       "[--waypoints]",
       "plan (the rest of a mission part-way done: --from-state, or --travelled with or without a start); prints each "
       "improved solution as it streams, then the path room by room (--waypoints: and each node, room and state)",
       Plan},
      {{"validate"}, "SCENE_ID MISSION_ID --nodes N1,N2,... [--cost C]", "check a path independently", Validate},
      {{"render"}, "SCENE_ID MISSION_ID [--nodes ...] [--format svg|png] [--out DIR]", "draw a path per floor", Render},
  };
}

}  // namespace sgplan::cli

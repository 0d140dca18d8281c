// `sgplan scene update`: one UpdateScene call from command-line flags — each flag one change, all applied as one
// atomic update in the order block, unblock, close, open, scale, move-object, add-object, remove-object.
#include <cstdio>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "cli/cli_args.h"
#include "cli/cli_command.h"
#include "cli/rpc_client.h"

namespace sgplan::cli {
namespace {

namespace v1 = ::sgplan::v1;

constexpr const char* kCommand = "scene update";

// "FLOOR:X,Y,R" (a disk) or "FLOOR:X0,Y0,X1,Y1" (a box).
absl::StatusOr<v1::Region> ParseRegion(const std::string& text, const std::string& flag) {
  const std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits(':', 1));
  uint64_t floor = 0;
  if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &floor)) {
    return absl::InvalidArgumentError(absl::StrCat(flag, " takes FLOOR_ID:X,Y,RADIUS or FLOOR_ID:X0,Y0,X1,Y1"));
  }
  absl::StatusOr<std::vector<double>> v = ParseDoubleList(parts[1], flag);
  if (!v.ok()) return v.status();
  v1::Region region;
  region.set_floor_id(floor);
  if (v->size() == 3) {
    region.mutable_disk()->set_x((*v)[0]);
    region.mutable_disk()->set_y((*v)[1]);
    region.mutable_disk()->set_radius((*v)[2]);
  } else if (v->size() == 4) {
    region.mutable_box()->set_min_x((*v)[0]);
    region.mutable_box()->set_min_y((*v)[1]);
    region.mutable_box()->set_max_x((*v)[2]);
    region.mutable_box()->set_max_y((*v)[3]);
  } else {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": a disk has 3 numbers, a box 4"));
  }
  return region;
}

// --block / --unblock: node ids "N1,N2,..." or a region "@FLOOR:...".
absl::Status AddNodeSet(const std::string& text, const std::string& flag, v1::NodeSet* set) {
  if (!text.empty() && text[0] == '@') {
    absl::StatusOr<v1::Region> region = ParseRegion(text.substr(1), flag);
    if (!region.ok()) return region.status();
    *set->mutable_region() = *std::move(region);
    return absl::OkStatus();
  }
  absl::StatusOr<std::vector<uint64_t>> ids = ParseUintList(text, flag);
  if (!ids.ok()) return ids.status();
  for (uint64_t id : *ids) set->add_nodes(id);
  return absl::OkStatus();
}

absl::Status AddPassage(const std::string& text, const std::string& flag, v1::Passage* passage) {
  absl::StatusOr<std::vector<uint64_t>> ids = ParseUintList(text, flag);
  if (!ids.ok()) return ids.status();
  if (ids->size() != 2) return absl::InvalidArgumentError(absl::StrCat(flag, " takes ROOM_A,ROOM_B"));
  passage->set_room_a((*ids)[0]);
  passage->set_room_b((*ids)[1]);
  return absl::OkStatus();
}

// --scale FACTOR@FLOOR:...
absl::Status AddScale(const std::string& text, v1::CostScale* scale) {
  const std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits('@', 1));
  double factor = 0;
  if (parts.size() != 2 || !absl::SimpleAtod(parts[0], &factor)) {
    return absl::InvalidArgumentError("--scale takes FACTOR@FLOOR_ID:X,Y,RADIUS or FACTOR@FLOOR_ID:X0,Y0,X1,Y1");
  }
  scale->set_factor(factor);
  absl::StatusOr<v1::Region> region = ParseRegion(parts[1], "--scale");
  if (!region.ok()) return region.status();
  *scale->mutable_region() = *std::move(region);
  return absl::OkStatus();
}

absl::StatusOr<v1::Point> ParsePoint(const std::string& text, const std::string& flag, const char* what) {
  absl::StatusOr<std::vector<double>> v = ParseDoubleList(text, flag);
  if (!v.ok()) return v.status();
  if (v->size() != 3) return absl::InvalidArgumentError(absl::StrCat(flag, ": ", what, " takes X,Y,Z in metres"));
  v1::Point point;
  point.set_x((*v)[0]);
  point.set_y((*v)[1]);
  point.set_z((*v)[2]);
  return point;
}

// --move-object ID@X,Y,Z
absl::Status AddObjectMove(const std::string& text, v1::ObjectMove* move) {
  const std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits('@', 1));
  uint64_t id = 0;
  if (parts.size() != 2 || !absl::SimpleAtoi(parts[0], &id)) {
    return absl::InvalidArgumentError("--move-object takes OBJECT_ID@X,Y,Z");
  }
  move->set_object_id(id);
  absl::StatusOr<v1::Point> position = ParsePoint(parts[1], "--move-object", "the position");
  if (!position.ok()) return position.status();
  *move->mutable_position() = *position;
  return absl::OkStatus();
}

// --add-object ID:NAME@X,Y,Z[:SX,SY,SZ]
absl::Status AddNewObject(const std::string& text, v1::NewObject* added) {
  const std::vector<std::string> parts = absl::StrSplit(text, absl::MaxSplits('@', 1));
  const std::vector<std::string> head = absl::StrSplit(parts[0], absl::MaxSplits(':', 1));
  uint64_t id = 0;
  if (parts.size() != 2 || head.size() != 2 || !absl::SimpleAtoi(head[0], &id) || head[1].empty()) {
    return absl::InvalidArgumentError("--add-object takes OBJECT_ID:NAME@X,Y,Z or OBJECT_ID:NAME@X,Y,Z:SX,SY,SZ");
  }
  added->set_object_id(id);
  added->set_name(head[1]);
  const std::vector<std::string> place = absl::StrSplit(parts[1], absl::MaxSplits(':', 1));
  absl::StatusOr<v1::Point> position = ParsePoint(place[0], "--add-object", "the position");
  if (!position.ok()) return position.status();
  *added->mutable_position() = *position;
  if (place.size() == 2) {
    absl::StatusOr<v1::Point> size = ParsePoint(place[1], "--add-object", "the size");
    if (!size.ok()) return size.status();
    *added->mutable_size() = *size;
  }
  return absl::OkStatus();
}

absl::Status AddObjectRemoval(const std::string& text, v1::SceneChange* change) {
  uint64_t id = 0;
  if (!absl::SimpleAtoi(text, &id)) return absl::InvalidArgumentError("--remove-object takes OBJECT_ID");
  change->set_remove_object(id);
  return absl::OkStatus();
}

absl::Status AddChanges(const ParsedArgs& args, v1::UpdateSceneRequest& request) {
  absl::Status status;
  if (auto v = args.Get("block")) status.Update(AddNodeSet(*v, "--block", request.add_changes()->mutable_block()));
  if (auto v = args.Get("unblock")) {
    status.Update(AddNodeSet(*v, "--unblock", request.add_changes()->mutable_unblock()));
  }
  if (auto v = args.Get("close")) {
    status.Update(AddPassage(*v, "--close", request.add_changes()->mutable_close_passage()));
  }
  if (auto v = args.Get("open")) status.Update(AddPassage(*v, "--open", request.add_changes()->mutable_open_passage()));
  if (auto v = args.Get("scale")) status.Update(AddScale(*v, request.add_changes()->mutable_scale_costs()));
  if (auto v = args.Get("move-object")) {
    status.Update(AddObjectMove(*v, request.add_changes()->mutable_move_object()));
  }
  if (auto v = args.Get("add-object")) status.Update(AddNewObject(*v, request.add_changes()->mutable_add_object()));
  if (auto v = args.Get("remove-object")) status.Update(AddObjectRemoval(*v, request.add_changes()));
  if (status.ok() && request.changes().empty()) {
    return absl::InvalidArgumentError(
        "give at least one of --block, --unblock, --close, --open, --scale, --move-object, --add-object, "
        "--remove-object");
  }
  return status;
}

void PrintUpdate(const v1::SceneInfo& info) {
  std::printf("scene %s  version %llu  digest %.12s  edges %llu\n", info.scene_id().c_str(),
              static_cast<unsigned long long>(info.version()), info.digest().c_str(),
              static_cast<unsigned long long>(info.num_edges()));
  if (info.updates().empty()) return;
  const v1::SceneUpdate& last = info.updates(info.updates_size() - 1);
  std::printf("  in all: %llu nodes blocked, %llu edges removed, %llu edges cost more than as loaded\n",
              static_cast<unsigned long long>(last.nodes_blocked()),
              static_cast<unsigned long long>(last.edges_removed()),
              static_cast<unsigned long long>(last.edges_scaled()));
}

int SceneUpdate(const GlobalOptions& options, const std::vector<std::string>& raw) {
  auto args = ParseArgs(raw,
                        {"block", "unblock", "close", "open", "scale", "move-object", "add-object", "remove-object",
                         "note", "expect-version"},
                        {"json"});
  if (!args.ok()) return ReportUsage(kCommand, std::string(args.status().message()));
  if (args->positionals.size() != 1) return ReportUsage(kCommand, "give one SCENE_ID");
  v1::UpdateSceneRequest request;
  request.set_scene_id(args->positionals[0]);
  if (auto note = args->Get("note")) request.set_note(*note);
  if (auto expected = args->Get("expect-version")) {
    uint64_t version = 0;
    if (!absl::SimpleAtoi(*expected, &version)) return ReportUsage(kCommand, "--expect-version takes a number");
    request.set_expected_version(version);
  }
  if (absl::Status s = AddChanges(*args, request); !s.ok()) return ReportUsage(kCommand, std::string(s.message()));
  grpc::ClientContext context;
  v1::SceneInfo info;
  const grpc::Status status = PlannerStub(options)->UpdateScene(&context, request, &info);
  if (!status.ok()) return ReportRpcError(kCommand, status);
  if (args->Has("json")) {
    std::printf("%s\n", ToJsonLine(info).c_str());
  } else {
    PrintUpdate(info);
  }
  return kExitOk;
}

}  // namespace

std::vector<CliCommand> SceneUpdateCommands() {
  return {
      {{"scene", "update"},
       "SCENE_ID [--block N,..|@FLOOR:X,Y,R|@FLOOR:X0,Y0,X1,Y1] [--unblock ..] [--close ROOM,ROOM] [--open ROOM,ROOM] "
       "[--scale F@FLOOR:..] [--move-object ID@X,Y,Z] [--add-object ID:NAME@X,Y,Z[:SX,SY,SZ]] "
       "[--remove-object ID] [--note T] [--expect-version V] [--json]",
       "change a loaded scene (one atomic update: a new scene version)",
       SceneUpdate}};
}

}  // namespace sgplan::cli

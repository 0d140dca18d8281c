// The reference-grid importer on hostile input: building.yaml aliases cannot amplify the parse; non-finite or
// negative numbers are refused naming the field and line; with confined file access no file outside the root
// is read and no error tells whether one exists; special files (a symlink to /dev/zero, FIFOs) are refused at
// once; size limits refuse a grid before its maps are decoded and before its graph is assembled; a cancel or
// deadline stops a long import.
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "absl/strings/str_replace.h"
#include "core/common/limit_status.h"
#include "core/scene/grid_import.h"
#include "tests/scene/scene_test_util.h"
#include "tests/support/hostile_inputs.h"

namespace sgplan::scene {
namespace {

namespace fs = std::filesystem;
using testing::SyntheticBuilding;
using testing::WriteSyntheticBuilding;
using testing::WriteSyntheticFiles;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

absl::Status Import(const fs::path& dir, const GridImportOptions& options = {}) {
  return ImportReferenceGrid(dir.string(), options).status();
}

// Access confined to `root` (made canonical).
GridImportOptions Confined(const fs::path& root) {
  GridImportOptions options;
  options.files.confined = true;
  options.files.roots = {fs::canonical(root).string()};
  return options;
}

SyntheticBuilding WithYaml(const std::string& tag, const std::string& from, const std::string& to) {
  SyntheticBuilding b = WriteSyntheticBuilding(tag);
  b.yaml = absl::StrReplaceAll(b.yaml, {{from, to}});
  WriteSyntheticFiles(b);
  return b;
}

TEST(HostileGridImport, BuildingAliasBombIsRefusedBeforeItExpands) {
  const SyntheticBuilding b = WriteSyntheticBuilding("alias_bomb");
  const std::string bomb = sgplan::testing::BuildingAliasBomb(150);  // 150^3 affordances
  ASSERT_LT(bomb.size(), 9000u);
  testing::WriteText(b.dir / "building.yaml", bomb);
  const Clock::time_point start = Clock::now();
  const absl::Status s = Import(b.dir);
  EXPECT_LT(SecondsSince(start), 1.0);
  EXPECT_EQ(common::ExceededLimit(s), "yaml_nodes") << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "building.yaml:")) << s;
  // The same shape within the limit gets past the parse and on to the maps (whose room 2 it lacks).
  testing::WriteText(b.dir / "building.yaml", sgplan::testing::BuildingAliasBomb(3));
  const absl::Status small = Import(b.dir);
  EXPECT_EQ(small.code(), absl::StatusCode::kInvalidArgument) << small;
  EXPECT_TRUE(absl::StrContains(small.message(), "room_maps/0.png")) << small;
}

TEST(HostileGridImport, NanStairsCostIsRefusedNamingFieldAndLine) {
  const absl::Status s = Import(WithYaml("nan_cost", "up_stairs_cost: 3.5", "up_stairs_cost: .nan").dir);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "up_stairs_cost")) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "floor 0")) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "line 14")) << s;
}

TEST(HostileGridImport, NegativeCostsAndNonFiniteNumbersAreRefused) {
  for (const auto& [from, to, field] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"up_stairs_cost: 3.5", "up_stairs_cost: -4.4", "up_stairs_cost"},
           {"down_stairs_cost: 3.5", "down_stairs_cost: .nan", "down_stairs_cost"},
           {"up_stairs_cost: 3.5", "up_stairs_cost: -.inf", "up_stairs_cost"},
           {"ground_z: 3.0", "ground_z: .inf", "ground_z"},
           {"location: [1.0, 0.75, 0.5]", "location: [1.0, .nan, 0.5]", "location"},
           {"size: [2.0, 1.5, 1.0]", "size: [2.0, -1.5, 1.0]", "size"},
           {"grid_map_size: [20, 30]\n    ground_z: 3.0", "grid_map_size: [20, .nan]\n    ground_z: 3.0",
            "grid_map_size"},
           {"grid_map_size: [20, 30]\n    ground_z: 3.0", "grid_map_size: [20, 1e30]\n    ground_z: 3.0",
            "grid_map_size"},
           {"grid_map_resolution: [0.1, 0.1]", "grid_map_resolution: [0.1, .inf]", "grid_map_resolution"}}) {
    SCOPED_TRACE(to);
    const absl::Status s = Import(WithYaml("bad_number", from, to).dir);
    EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
    EXPECT_TRUE(absl::StrContains(s.message(), field)) << s;
    EXPECT_TRUE(absl::StrContains(s.message(), "line ")) << s;
  }
  // .inf is the reference scenes' "no stairs" and stays accepted.
  EXPECT_TRUE(Import(WithYaml("inf_cost", "down_stairs_cost: 3.5", "down_stairs_cost: .inf").dir).ok());
}

// The error for a path outside the root, with the path text blanked: it must not depend on what is there.
std::string RefusalFor(const SyntheticBuilding& b, const std::string& map_path, absl::StatusCode* code) {
  SyntheticBuilding copy = b;
  copy.yaml = absl::StrReplaceAll(b.yaml, {{"room_map: room_maps/0.png", "room_map: " + map_path}});
  WriteSyntheticFiles(copy);
  const absl::Status s = Import(b.dir, Confined(b.dir));
  *code = s.code();
  return absl::StrReplaceAll(s.message(), {{map_path, "<path>"}});
}

TEST(HostileGridImport, MapPathsOutsideTheRootAreRefusedWhetherOrNotTheyExist) {
  const SyntheticBuilding b = WriteSyntheticBuilding("escape");
  const fs::path outside = testing::MakeTempDir("outside");
  testing::WriteGrayPng(outside / "x.png", SyntheticBuilding::kCols, SyntheticBuilding::kRows, b.rooms[0]);
  const std::string existing = (outside / "x.png").string(), missing = (outside / "nope.png").string();
  absl::StatusCode code_existing, code_missing;
  const std::string refusal_existing = RefusalFor(b, existing, &code_existing);
  EXPECT_EQ(code_existing, absl::StatusCode::kPermissionDenied) << refusal_existing;
  EXPECT_EQ(refusal_existing, RefusalFor(b, missing, &code_missing));
  EXPECT_EQ(code_missing, code_existing);
  EXPECT_EQ(RefusalFor(b, "/etc/passwd", &code_existing), RefusalFor(b, "/etc/no-such-file", &code_missing));
  const std::string dotdot = RefusalFor(b, "../" + outside.filename().string() + "/x.png", &code_existing);
  EXPECT_EQ(code_existing, absl::StatusCode::kPermissionDenied) << dotdot;
  EXPECT_TRUE(absl::StrContains(dotdot, "'..'")) << dotdot;
  // Unconfined (a local tool), the same building reads the outside map.
  SyntheticBuilding copy = b;
  copy.yaml = absl::StrReplaceAll(b.yaml, {{"room_map: room_maps/0.png", "room_map: " + existing}});
  WriteSyntheticFiles(copy);
  EXPECT_TRUE(Import(b.dir).ok());
  fs::remove_all(outside);
}

TEST(HostileGridImport, SymlinksLeadingOutAreRefusedWithoutLookingAtTheTarget) {
  const SyntheticBuilding b = WriteSyntheticBuilding("symlink_out");
  const fs::path outside = testing::MakeTempDir("outside_link");
  fs::copy_file(b.dir / "room_maps" / "0.png", outside / "0.png");
  fs::remove(b.dir / "room_maps" / "0.png");
  fs::create_symlink(outside / "0.png", b.dir / "room_maps" / "0.png");
  const absl::Status to_existing = Import(b.dir, Confined(b.dir));
  fs::remove(outside / "0.png");
  const absl::Status to_missing = Import(b.dir, Confined(b.dir));
  EXPECT_EQ(to_existing.code(), absl::StatusCode::kPermissionDenied) << to_existing;
  EXPECT_EQ(to_existing, to_missing);
  fs::remove_all(outside);
}

TEST(HostileGridImport, BuildingYamlLinkedToDevZeroIsRefusedAtOnce) {
  const SyntheticBuilding b = WriteSyntheticBuilding("dev_zero");
  fs::remove(b.dir / "building.yaml");
  fs::create_symlink("/dev/zero", b.dir / "building.yaml");
  const Clock::time_point start = Clock::now();
  EXPECT_EQ(Import(b.dir, Confined(b.dir)).code(), absl::StatusCode::kPermissionDenied);
  const absl::Status unconfined = Import(b.dir);  // a local tool follows the link, then refuses the device
  EXPECT_EQ(unconfined.code(), absl::StatusCode::kInvalidArgument) << unconfined;
  EXPECT_TRUE(absl::StrContains(unconfined.message(), "not a regular file")) << unconfined;
  EXPECT_LT(SecondsSince(start), 1.0);
}

TEST(HostileGridImport, FifosAreRefusedWithoutBlocking) {
  const SyntheticBuilding b = WriteSyntheticBuilding("fifo");
  fs::remove(b.dir / "cat_maps" / "1.png");
  ASSERT_EQ(mkfifo((b.dir / "cat_maps" / "1.png").c_str(), 0600), 0);
  const Clock::time_point start = Clock::now();
  const absl::Status map = Import(b.dir, Confined(b.dir));
  EXPECT_EQ(map.code(), absl::StatusCode::kInvalidArgument) << map;
  EXPECT_TRUE(absl::StrContains(map.message(), "cat_map")) << map;
  fs::remove(b.dir / "building.yaml");
  ASSERT_EQ(mkfifo((b.dir / "building.yaml").c_str(), 0600), 0);
  EXPECT_EQ(Import(b.dir, Confined(b.dir)).code(), absl::StatusCode::kInvalidArgument);
  EXPECT_LT(SecondsSince(start), 1.0);
}

TEST(HostileGridImport, FilesOverTheSizeCapAreRefusedBeforeReading) {
  const SyntheticBuilding b = WriteSyntheticBuilding("file_cap");
  GridImportOptions options = Confined(b.dir);
  options.files.max_file_bytes = 1000;  // building.yaml has about 1.9 KB
  EXPECT_EQ(common::ExceededLimit(Import(b.dir, options)), "file_bytes");
  options.files.max_file_bytes = 4000;
  EXPECT_TRUE(Import(b.dir, options).ok());
}

TEST(HostileGridImport, GridCellsOverTheLimitAreRefusedBeforeAnyMapIsRead) {
  const fs::path dir = testing::MakeTempDir("cells");
  testing::WriteOpenGridBuilding(dir, 4096, 4096);
  fs::remove(dir / "room_maps" / "0.png");  // never read: the limit comes first
  GridImportOptions options;
  options.limits.max_grid_cells = 4'000'000;
  const absl::Status s = Import(dir, options);
  EXPECT_EQ(common::ExceededLimit(s), "grid_cells") << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "16777216")) << s;
  fs::remove_all(dir);
}

TEST(HostileGridImport, NodeEdgeAndEntityLimitsAreCheckedBeforeAssembly) {
  const SyntheticBuilding b = WriteSyntheticBuilding("counts");
  absl::StatusOr<SceneGraph> full = ImportReferenceGrid(b.dir.string(), {});
  ASSERT_TRUE(full.ok()) << full.status();
  GridImportOptions options;
  options.limits.max_nodes = full->num_nodes() - 1;
  EXPECT_EQ(common::ExceededLimit(Import(b.dir, options)), "scene_nodes");
  options.limits = {};
  options.limits.max_edges = full->num_edges() - 1;
  EXPECT_EQ(common::ExceededLimit(Import(b.dir, options)), "scene_edges");
  options.limits = {};
  options.limits.max_entities = full->num_entities() - 1;
  EXPECT_EQ(common::ExceededLimit(Import(b.dir, options)), "scene_entities");
  // At the limits exactly, the counts before assembly agree with the graph built.
  options.limits.max_nodes = full->num_nodes();
  options.limits.max_edges = full->num_edges();
  options.limits.max_entities = full->num_entities();
  EXPECT_TRUE(Import(b.dir, options).ok());
}

TEST(HostileGridImport, CancelAndDeadlineStopALongImport) {
  const fs::path dir = testing::MakeTempDir("long_import");
  testing::WriteOpenGridBuilding(dir, 1000, 1000);  // 1e6 nodes: about a second to import
  std::atomic<bool> cancelled{true};
  const common::Interrupt cancel(&cancelled, 0.0);
  GridImportOptions options;
  options.interrupt = &cancel;
  EXPECT_EQ(Import(dir, options).code(), absl::StatusCode::kCancelled);
  const common::Interrupt deadline(nullptr, 0.03);
  options.interrupt = &deadline;
  Clock::time_point start = Clock::now();
  const absl::Status late = Import(dir, options);
  EXPECT_EQ(late.code(), absl::StatusCode::kDeadlineExceeded) << late;
  EXPECT_TRUE(absl::StrContains(late.message(), "scene import") || absl::StrContains(late.message(), "map decoding"))
      << late;
  EXPECT_LT(SecondsSince(start), 0.25);
  options.interrupt = nullptr;
  start = Clock::now();
  EXPECT_TRUE(Import(dir, options).ok());
  EXPECT_GT(SecondsSince(start), 0.06);  // twice the deadline: it fired mid-import
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sgplan::scene

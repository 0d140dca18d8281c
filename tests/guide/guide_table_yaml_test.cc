// The guide table's llm_heuristic.yaml I/O: the reference files import, export byte-identically and
// re-import to the same table; malformed input is rejected with the file and line.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/guide/guide_yaml.h"
#include "gtest/gtest.h"

namespace sgplan::guide {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> ReferenceGuideFiles() {
  std::vector<fs::path> files;
  const fs::path root = fs::path(SGPLAN_SHARED_DIR) / "data" / "paper-scenes";
  if (!fs::exists(root)) return files;
  for (const char* scene : {"Allensville", "Benevolence"}) {
    for (int mission = 1; mission <= 5; ++mission) {
      fs::path file = root / scene / "missions" / std::to_string(mission) / "llm_heuristic.yaml";
      if (fs::exists(file)) files.push_back(file);
    }
  }
  return files;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(GuideTableYamlTest, ReferenceFilesRoundTripLosslessly) {
  std::vector<fs::path> files = ReferenceGuideFiles();
  if (files.empty()) GTEST_SKIP() << "paper scenes not found under " << SGPLAN_SHARED_DIR << "/data/paper-scenes";
  ASSERT_EQ(files.size(), 10u);
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    absl::StatusOr<GuideTable> first = ReadGuideTableFile(file.string());
    ASSERT_TRUE(first.ok()) << first.status();
    EXPECT_GT(first->size(), 0u);
    const std::string exported = GuideTableToYaml(*first);
    EXPECT_EQ(exported, ReadText(file));  // the reference layout, byte for byte
    absl::StatusOr<GuideTable> second = ParseGuideTableYaml(exported, "<exported>");
    ASSERT_TRUE(second.ok()) << second.status();
    EXPECT_EQ(*first, *second);
  }
}

TEST(GuideTableYamlTest, ReadsCallsEmptyAndUnansweredGuides) {
  const fs::path file = fs::path(SGPLAN_SHARED_DIR) / "data/paper-scenes/Allensville/missions/5/llm_heuristic.yaml";
  if (!fs::exists(file)) GTEST_SKIP() << "paper scenes not found: " << file;
  absl::StatusOr<GuideTable> table = ReadGuideTableFile(file.string());
  ASSERT_TRUE(table.ok()) << table.status();
  const Guide* guide = table->Find(2, 1);
  ASSERT_NE(guide, nullptr);
  EXPECT_TRUE(guide->answered);
  EXPECT_EQ(guide->calls,
            (std::vector<GuideCall>{GuideCall::Move(2, 9), GuideCall::Move(9, 11), GuideCall::Reach(11, 14)}));
  EXPECT_EQ(table->Find(99, 1), nullptr);
}

TEST(GuideTableYamlTest, DistinguishesEmptyFromUnanswered) {
  absl::StatusOr<GuideTable> table = ParseGuideTableYaml("2:\n  1:\n  3: []\n  4:\n  - reach(2, 41)\n", "t.yaml");
  ASSERT_TRUE(table.ok()) << table.status();
  ASSERT_EQ(table->size(), 3u);
  EXPECT_FALSE(table->Find(2, 1)->answered);
  EXPECT_TRUE(table->Find(2, 3)->answered);
  EXPECT_TRUE(table->Find(2, 3)->calls.empty());
  EXPECT_EQ(GuideTableToYaml(*table), "2:\n  1:\n  3: []\n  4:\n  - reach(2, 41)\n");
}

TEST(GuideTableYamlTest, ProgrammaticTableExportsInRoomThenStateOrder) {
  GuideTable table;
  table.Set(10, 2, Guide{true, {GuideCall::Move(10, 9)}});
  table.Set(2, 7, Guide{true, {GuideCall::Reach(2, 41)}});
  table.Set(2, 1, Guide{true, {}});
  EXPECT_EQ(GuideTableToYaml(table), "2:\n  1: []\n  7:\n  - reach(2, 41)\n10:\n  2:\n  - move(10, 9)\n");
}

TEST(GuideTableYamlTest, RejectsMalformedCallsNamingTheLine) {
  absl::StatusOr<GuideTable> table = ParseGuideTableYaml("2:\n  1:\n  - move(2, 9)\n  - fly(2, 9)\n", "bad.yaml");
  ASSERT_FALSE(table.ok());
  EXPECT_NE(table.status().message().find("bad.yaml:4"), std::string::npos) << table.status();
  EXPECT_NE(table.status().message().find("fly(2, 9)"), std::string::npos);
}

TEST(GuideTableYamlTest, RejectsNonIntegerKeysAndBrokenYaml) {
  EXPECT_FALSE(ParseGuideTableYaml("kitchen:\n  1: []\n", "k.yaml").ok());
  EXPECT_FALSE(ParseGuideTableYaml("2:\n  first: []\n", "s.yaml").ok());
  absl::StatusOr<GuideTable> broken = ParseGuideTableYaml("2:\n  1: [move(2, 9)\n", "broken.yaml");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find("broken.yaml"), std::string::npos);
}

TEST(GuideTableYamlTest, ParsesCallTextForms) {
  EXPECT_EQ(*ParseGuideCall("move(2, 9)"), GuideCall::Move(2, 9));
  EXPECT_EQ(*ParseGuideCall(" reach( room_4 , object_42 ) "), GuideCall::Reach(4, 42));
  EXPECT_FALSE(ParseGuideCall("move(2)").ok());
  EXPECT_FALSE(ParseGuideCall("reach(4, room_42)").ok());
  EXPECT_EQ(FormatGuideCall(GuideCall::Reach(4, 42)), "reach(4, 42)");
}

TEST(GuideTableYamlTest, FileWriteAndReadBack) {
  GuideTable table;
  table.Set(3, 0, Guide{true, {GuideCall::Move(3, 4), GuideCall::Reach(4, 8)}});
  const std::string path = ::testing::TempDir() + "/guide_roundtrip.yaml";
  ASSERT_TRUE(WriteGuideTableFile(table, path).ok());
  absl::StatusOr<GuideTable> back = ReadGuideTableFile(path);
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(*back, table);
  EXPECT_EQ(ReadGuideTableFile(path + ".missing").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace sgplan::guide

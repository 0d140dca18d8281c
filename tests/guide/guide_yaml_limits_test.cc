// Guide tables from untrusted text: anchors and aliases cannot amplify a parse (the expansion is counted before
// anything is built, and refused at the limit within milliseconds), an alias inside its own anchor is refused,
// the aliases PyYAML writes for shared lists still import, and a cancel or deadline stops a long parse.
#include <atomic>
#include <chrono>
#include <string>

#include "absl/strings/match.h"
#include "core/common/limit_status.h"
#include "core/guide/guide_yaml.h"
#include "gtest/gtest.h"
#include "tests/support/hostile_inputs.h"

namespace sgplan::guide {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

TEST(GuideYamlLimits, AliasBombIsRefusedBeforeItExpands) {
  const std::string bomb = testing::GuideAliasBomb(650);  // 650^3 = 2.7e8 calls
  ASSERT_LT(bomb.size(), 24u << 10);
  const Clock::time_point start = Clock::now();
  const absl::StatusOr<GuideTable> table = ParseGuideTableYaml(bomb, "<request>");
  EXPECT_LT(SecondsSince(start), 1.0);
  EXPECT_EQ(table.status().code(), absl::StatusCode::kResourceExhausted) << table.status();
  EXPECT_EQ(common::ExceededLimit(table.status()), "yaml_nodes");
  EXPECT_TRUE(absl::StrContains(table.status().message(), "<request>:")) << table.status();
}

TEST(GuideYamlLimits, ExpansionUnderTheLimitImportsEveryAliasedCall) {
  GuideYamlOptions options;
  options.limits.max_nodes = 2000;
  const absl::StatusOr<GuideTable> table = ParseGuideTableYaml(testing::GuideAliasBomb(10), "<request>", options);
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->entries().size(), 100u);  // 10 rooms x 10 states
  ASSERT_NE(table->Find(109, 9), nullptr);
  EXPECT_EQ(table->Find(109, 9)->calls.size(), 10u);
  options.limits.max_nodes = 1000;  // 10 + 10 * (1 + 10 * (1 + 1 + 10)) = 1220 nodes with the aliases expanded
  EXPECT_EQ(ParseGuideTableYaml(testing::GuideAliasBomb(10), "<request>", options).status().code(),
            absl::StatusCode::kResourceExhausted);
}

TEST(GuideYamlLimits, AliasCountAndByteSizeAreBounded) {
  GuideYamlOptions options;
  options.limits.max_aliases = 5;
  const absl::Status aliases = ParseGuideTableYaml(testing::GuideAliasBomb(10), "<request>", options).status();
  EXPECT_EQ(common::ExceededLimit(aliases), "yaml_aliases") << aliases;
  options = {};
  options.limits.max_bytes = 100;
  const absl::Status bytes = ParseGuideTableYaml(testing::GuideAliasBomb(10), "<request>", options).status();
  EXPECT_EQ(common::ExceededLimit(bytes), "yaml_bytes") << bytes;
}

TEST(GuideYamlLimits, AliasInsideItsOwnAnchorIsInvalidWithTheLine) {
  const absl::Status s = ParseGuideTableYaml("2: &a\n  0: *a\n", "<request>").status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "<request>:2")) << s;
  EXPECT_TRUE(absl::StrContains(s.message(), "contains it")) << s;
}

TEST(GuideYamlLimits, SharedListsAsPyYamlWritesThemImport) {
  const absl::StatusOr<GuideTable> table =
      ParseGuideTableYaml("2:\n  0: &id001\n  - move(2, 9)\n  1: *id001\n9:\n  0: *id001\n", "<request>");
  ASSERT_TRUE(table.ok()) << table.status();
  ASSERT_NE(table->Find(9, 0), nullptr);
  EXPECT_EQ(table->Find(9, 0)->calls.size(), 1u);
}

// A large alias-free table (about 1.6e5 nodes, 2 MB, within every limit) takes tenths of a second to import.
std::string LargeTable() {
  std::string text;
  for (int room = 0; room < 120; ++room) {
    text += std::to_string(room) + ":\n";
    for (int state = 0; state < 30; ++state) {
      text += "  " + std::to_string(state) + ":\n";
      for (int call = 0; call < 45; ++call) text += "  - move(2, 9)\n";
    }
  }
  return text;
}

TEST(GuideYamlLimits, CancelAndDeadlineStopALongParse) {
  const std::string text = LargeTable();
  std::atomic<bool> cancelled{true};
  const common::Interrupt cancel(&cancelled, 0.0);
  GuideYamlOptions options;
  options.interrupt = &cancel;
  Clock::time_point start = Clock::now();
  const absl::Status s = ParseGuideTableYaml(text, "<request>", options).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kCancelled) << s;
  EXPECT_LT(SecondsSince(start), 0.2);

  const common::Interrupt deadline(nullptr, 0.05);
  options.interrupt = &deadline;
  start = Clock::now();
  const absl::Status late = ParseGuideTableYaml(text, "<request>", options).status();
  EXPECT_EQ(late.code(), absl::StatusCode::kDeadlineExceeded) << late;
  EXPECT_LT(SecondsSince(start), 0.3);
  // Without the interrupt the same text imports (so the stops above are the interrupt's doing).
  options.interrupt = nullptr;
  start = Clock::now();
  const absl::StatusOr<GuideTable> table = ParseGuideTableYaml(text, "<request>", options);
  ASSERT_TRUE(table.ok()) << table.status();
  EXPECT_EQ(table->entries().size(), 3600u);
  EXPECT_GT(SecondsSince(start), 0.1);  // twice the deadline: it fired mid-parse
}

}  // namespace
}  // namespace sgplan::guide

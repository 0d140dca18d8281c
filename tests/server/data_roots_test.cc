#include "server/data_roots.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace sgplan::server {
namespace {

namespace fs = std::filesystem;

class DataRootsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = fs::temp_directory_path() / ("sgplan_data_roots_" + std::to_string(getpid()));
    fs::create_directories(base_ / "root" / "scenes");
    fs::create_directories(base_ / "outside");
    std::ofstream(base_ / "root" / "scenes" / "a.json") << "{}";
    std::ofstream(base_ / "outside" / "secret.txt") << "no";
    fs::create_symlink(base_ / "outside" / "secret.txt", base_ / "root" / "leak.txt");
    fs::create_symlink(base_ / "root" / "scenes" / "a.json", base_ / "root" / "alias.json");
    roots_ = {fs::canonical(base_ / "root").string()};
  }
  void TearDown() override { fs::remove_all(base_); }
  fs::path base_;
  std::vector<std::string> roots_;
};

TEST_F(DataRootsTest, RelativePathResolvesUnderRoot) {
  auto resolved = ResolveUnderDataRoots("scenes/a.json", roots_, "path");
  ASSERT_TRUE(resolved.ok()) << resolved.status();
  EXPECT_EQ(*resolved, roots_[0] + "/scenes/a.json");
}

TEST_F(DataRootsTest, AbsolutePathInsideRootIsAccepted) {
  auto resolved = ResolveUnderDataRoots(roots_[0] + "/scenes", roots_, "path");
  ASSERT_TRUE(resolved.ok()) << resolved.status();
}

TEST_F(DataRootsTest, SymlinkStayingInsideIsAccepted) {
  EXPECT_TRUE(ResolveUnderDataRoots("alias.json", roots_, "path").ok());
}

TEST_F(DataRootsTest, DotDotIsRefused) {
  auto resolved = ResolveUnderDataRoots("scenes/../../outside/secret.txt", roots_, "path");
  EXPECT_EQ(resolved.status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_NE(resolved.status().message().find("'..'"), std::string::npos);
}

TEST_F(DataRootsTest, AbsolutePathOutsideIsRefused) {
  auto resolved = ResolveUnderDataRoots((base_ / "outside" / "secret.txt").string(), roots_, "path");
  EXPECT_EQ(resolved.status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(ResolveUnderDataRoots("/etc/passwd", roots_, "path").status().code(), absl::StatusCode::kPermissionDenied);
}

TEST_F(DataRootsTest, SymlinkLeadingOutIsRefused) {
  auto resolved = ResolveUnderDataRoots("leak.txt", roots_, "path");
  EXPECT_EQ(resolved.status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_NE(resolved.status().message().find("symlink"), std::string::npos);
}

// The resolution reads a link's target as text and never looks outside the roots, so the answer cannot tell
// whether the outside file exists.
TEST_F(DataRootsTest, LinkLeadingOutIsRefusedAlikeWhetherOrNotItsTargetExists) {
  fs::create_symlink(base_ / "outside" / "missing.txt", base_ / "root" / "dangling.txt");
  const auto existing = ResolveUnderDataRoots("leak.txt", roots_, "path");
  const auto missing = ResolveUnderDataRoots("dangling.txt", roots_, "path");
  EXPECT_EQ(existing.status().code(), absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kPermissionDenied);
  // A link to a directory outside, followed by more path, is refused the same way.
  fs::create_symlink(base_ / "outside", base_ / "root" / "out");
  EXPECT_EQ(ResolveUnderDataRoots("out/secret.txt", roots_, "path").status().code(),
            absl::StatusCode::kPermissionDenied);
  EXPECT_EQ(ResolveUnderDataRoots("out/nothing.txt", roots_, "path").status().code(),
            absl::StatusCode::kPermissionDenied);
}

TEST_F(DataRootsTest, RelativeLinksInsideTheRootAreFollowed) {
  fs::create_symlink("scenes", base_ / "root" / "s");
  fs::create_symlink("../scenes/a.json", base_ / "root" / "scenes" / "up.json");
  auto resolved = ResolveUnderDataRoots("s/up.json", roots_, "path");
  ASSERT_TRUE(resolved.ok()) << resolved.status();
  EXPECT_EQ(*resolved, roots_[0] + "/scenes/a.json");
  fs::create_symlink("../../outside/secret.txt", base_ / "root" / "scenes" / "escape.txt");
  EXPECT_EQ(ResolveUnderDataRoots("scenes/escape.txt", roots_, "path").status().code(),
            absl::StatusCode::kPermissionDenied);
}

TEST_F(DataRootsTest, MissingFileIsNotFoundAndNamesTheField) {
  auto resolved = ResolveUnderDataRoots("nope.json", roots_, "LoadSceneRequest.path");
  EXPECT_EQ(resolved.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(resolved.status().message().find("LoadSceneRequest.path"), std::string::npos);
}

TEST_F(DataRootsTest, NoRootsMeansNoFiles) {
  EXPECT_EQ(ResolveUnderDataRoots("scenes/a.json", {}, "path").status().code(), absl::StatusCode::kPermissionDenied);
}

TEST_F(DataRootsTest, SiblingWithCommonPrefixIsNotInside) {
  fs::create_directories(base_ / "rootx");
  std::ofstream(base_ / "rootx" / "f") << "x";
  EXPECT_EQ(ResolveUnderDataRoots((base_ / "rootx" / "f").string(), roots_, "path").status().code(),
            absl::StatusCode::kPermissionDenied);
}

}  // namespace
}  // namespace sgplan::server

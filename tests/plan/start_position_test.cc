// Starts given as positions: snapped to the nearest node when within the limit, refused naming the distance and the
// limit when farther (a position off the map is not a start), refused when a coordinate is not finite.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/plan/start_position.h"
#include "core/scene/generator.h"

namespace sgplan::plan {
namespace {

class StartPositionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
    ASSERT_TRUE(demo.ok()) << demo.status();
    scene_ = new scene::SceneGraph(*std::move(demo));
  }
  static void TearDownTestSuite() { delete scene_; }
  static scene::SceneGraph* scene_;
};
scene::SceneGraph* StartPositionTest::scene_ = nullptr;

TEST_F(StartPositionTest, PositionNearANodeSnapsToIt) {
  const Eigen::Vector3d at = scene_->position(0);
  absl::StatusOr<scene::NodeIndex> node = ResolveStartPosition(*scene_, at + Eigen::Vector3d(0.01, 0, 0), 2.0, "limit");
  ASSERT_TRUE(node.ok()) << node.status();
  EXPECT_LE((scene_->position(*node) - at).norm(), 0.5);
}

TEST_F(StartPositionTest, PositionFartherThanTheLimitIsInvalidArgumentNamingTheDistanceAndTheLimit) {
  absl::StatusOr<scene::NodeIndex> node = ResolveStartPosition(*scene_, Eigen::Vector3d(1e9, 0, 0), 2.0, "--the-flag");
  EXPECT_TRUE(absl::IsInvalidArgument(node.status())) << node.status();
  EXPECT_NE(node.status().message().find("m from the nearest node"), absl::string_view::npos) << node.status();
  EXPECT_NE(node.status().message().find("--the-flag"), absl::string_view::npos) << node.status();
  // The same position is accepted under a limit that covers it: the distance, not the position, decides.
  const Eigen::Vector3d near = scene_->position(0) + Eigen::Vector3d(0, 0, 1.2);
  EXPECT_TRUE(ResolveStartPosition(*scene_, near, 2.0, "limit").ok());
  EXPECT_TRUE(absl::IsInvalidArgument(ResolveStartPosition(*scene_, near, 1.0, "limit").status()));
}

TEST_F(StartPositionTest, NonFiniteCoordinateIsInvalidArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(absl::IsInvalidArgument(ResolveStartPosition(*scene_, Eigen::Vector3d(nan, 0, 0), 2.0, "l").status()));
  EXPECT_TRUE(absl::IsInvalidArgument(
      ResolveStartPosition(*scene_, Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0), 2.0, "l")
          .status()));
}

}  // namespace
}  // namespace sgplan::plan

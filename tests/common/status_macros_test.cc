// SGPLAN_RETURN_IF_ERROR returns the first error and nothing else; SGPLAN_ASSIGN_OR_RETURN moves the value out or
// returns the error, in functions returning Status and StatusOr alike.
#include "core/common/status_macros.h"

#include <memory>
#include <string>

#include <gtest/gtest.h>

namespace sgplan::common {
namespace {

absl::Status Step(bool ok, int* calls) {
  ++*calls;
  return ok ? absl::OkStatus() : absl::InvalidArgumentError("step failed");
}

absl::Status TwoSteps(bool first, bool second, int* calls) {
  SGPLAN_RETURN_IF_ERROR(Step(first, calls));
  SGPLAN_RETURN_IF_ERROR(Step(second, calls));
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<std::string>> Made(bool ok) {
  if (!ok) return absl::NotFoundError("nothing made");
  return std::make_unique<std::string>("made");
}

absl::StatusOr<size_t> LengthOfMade(bool ok) {
  SGPLAN_ASSIGN_OR_RETURN(std::unique_ptr<std::string> made, Made(ok));  // move-only value
  SGPLAN_ASSIGN_OR_RETURN(auto again, Made(true));                       // two on consecutive lines
  return made->size() + again->size();
}

TEST(StatusMacrosTest, ReturnIfErrorStopsAtTheFirstError) {
  int calls = 0;
  EXPECT_TRUE(TwoSteps(true, true, &calls).ok());
  EXPECT_EQ(calls, 2);
  calls = 0;
  const absl::Status failed = TwoSteps(false, true, &calls);
  EXPECT_EQ(failed.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(calls, 1);
}

TEST(StatusMacrosTest, AssignOrReturnMovesTheValueOrReturnsTheError) {
  absl::StatusOr<size_t> length = LengthOfMade(true);
  ASSERT_TRUE(length.ok()) << length.status();
  EXPECT_EQ(*length, 8u);
  EXPECT_EQ(LengthOfMade(false).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace sgplan::common

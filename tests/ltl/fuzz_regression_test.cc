// Replays saved fuzz inputs (seeds and every input that once crashed or broke a property) through the same checks
// the fuzz targets run, in every build.
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "tests/ltl/fuzz/fuzz_checks.h"
#include "tests/support/corpus_replay.h"

namespace sgplan::ltl {
namespace {

void ReplayDirectory(const std::string& kind, const std::function<std::string(absl::string_view)>& check) {
  testing::ReplayCorpus(std::string(SGPLAN_SOURCE_DIR) + "/tests/ltl/fuzz/corpus/" + kind, check);
}

TEST(LtlFuzzRegressions, InfixInputs) {
  ReplayDirectory("infix", [](absl::string_view s) { return fuzz::CheckFormulaInput(Syntax::kInfix, s); });
}
TEST(LtlFuzzRegressions, SpotPrefixInputs) {
  ReplayDirectory("spot_prefix", [](absl::string_view s) { return fuzz::CheckFormulaInput(Syntax::kSpotPrefix, s); });
}
TEST(LtlFuzzRegressions, WordPrefixInputs) {
  ReplayDirectory("word_prefix", [](absl::string_view s) { return fuzz::CheckFormulaInput(Syntax::kWordPrefix, s); });
}
TEST(LtlFuzzRegressions, HoaInputs) { ReplayDirectory("hoa", fuzz::CheckHoaInput); }

}  // namespace
}  // namespace sgplan::ltl

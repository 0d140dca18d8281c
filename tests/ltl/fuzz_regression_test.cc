// Replays saved fuzz inputs (seeds and every input that once crashed or broke a property) through the same checks
// the fuzz targets run, in every build.
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/ltl/fuzz/fuzz_checks.h"

namespace sgplan::ltl {
namespace {

namespace fs = std::filesystem;

void ReplayDirectory(const std::string& kind, const std::function<std::string(absl::string_view)>& check) {
  const fs::path dir = fs::path(SGPLAN_SOURCE_DIR) / "tests" / "ltl" / "fuzz" / "corpus" / kind;
  ASSERT_TRUE(fs::exists(dir)) << dir;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    EXPECT_EQ(check(buffer.str()), "") << entry.path();
    ++files;
  }
  EXPECT_GT(files, 0);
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

// Directory walk + one EXPECT per saved input.
#include "tests/support/corpus_replay.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace sgplan::testing {

void ReplayCorpus(const std::string& directory, const std::function<std::string(absl::string_view)>& check) {
  namespace fs = std::filesystem;
  ASSERT_TRUE(fs::is_directory(directory)) << directory;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(directory)) {
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream buffer;
    buffer << in.rdbuf();
    EXPECT_EQ(check(buffer.str()), "") << entry.path();
    ++files;
  }
  EXPECT_GT(files, 0) << directory << " has no inputs";
}

}  // namespace sgplan::testing

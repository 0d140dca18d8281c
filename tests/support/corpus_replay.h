// Replays a directory of saved fuzz inputs (seeds and every input that once crashed or broke a property)
// through a fuzz target's check, so each build re-proves them without a fuzzer.
#ifndef SGPLAN_TESTS_SUPPORT_CORPUS_REPLAY_H_
#define SGPLAN_TESTS_SUPPORT_CORPUS_REPLAY_H_

#include <functional>
#include <string>

#include "absl/strings/string_view.h"

namespace sgplan::testing {

// `check` returns "" when the input passes, else what went wrong. Each failing file is a test failure naming
// it; an empty or missing directory is one too (the replay would prove nothing).
void ReplayCorpus(const std::string& directory, const std::function<std::string(absl::string_view)>& check);

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_SUPPORT_CORPUS_REPLAY_H_

// Properties the input fuzz targets check, shared by the libFuzzer executables (SGPLAN_FUZZ builds) and the
// replay of the saved corpus in every build. Each check returns "" or a description of the violated property;
// a crash, leak or sanitizer report is a failure too.
#ifndef SGPLAN_TESTS_FUZZ_INPUT_CHECKS_H_
#define SGPLAN_TESTS_FUZZ_INPUT_CHECKS_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace sgplan::fuzz {

// Native scene decoder: any accepted scene re-encodes and decodes to the same counts, in both encodings.
std::string CheckSceneBinary(absl::string_view bytes);
std::string CheckSceneJson(absl::string_view text);

// Spark-DSG importer: an accepted graph has places, consistent symbols, and converts to native and back with
// the same counts and symbols; a refusal has a message naming the input.
std::string CheckSparkDsgJson(absl::string_view text);

// Reference-grid importer: `text` as building.yaml beside the synthetic building's maps, or `png` as its
// floor-0 room map. Errors are fine; an accepted grid must have nodes and consistent edges.
std::string CheckGridYaml(absl::string_view text);
std::string CheckGridPng(absl::string_view png);

// Reference guide tables (llm_heuristic.yaml text, aliases included): a parse ends within the default limits,
// an accepted table exports and re-imports to the same entries, a refusal says why.
std::string CheckGuideYaml(absl::string_view text);

// LLM answers: guidance parsing keeps only calls naming ids of the scene; formula extraction, entity mentions
// and the chat JSON decoder never fail on any text.
std::string CheckLlmAnswer(absl::string_view answer);

// For the corpus replay: whether a seed reaches the accepting path.
absl::Status ImportGridYaml(absl::string_view text);
absl::Status DecodeScene(absl::string_view bytes, bool json);
absl::Status ImportGuideYaml(absl::string_view text);

}  // namespace sgplan::fuzz

#endif  // SGPLAN_TESTS_FUZZ_INPUT_CHECKS_H_

// libFuzzer entry point; SGPLAN_FUZZ_TARGET selects the input kind: 0 scene binary, 1 scene JSON,
// 2 building.yaml, 3 room-map PNG, 4 LLM answer, 5 reference guide table, 6 Spark-DSG JSON.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "tests/fuzz/input_checks.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const absl::string_view input(reinterpret_cast<const char*>(data), size);
  using Check = std::string (*)(absl::string_view);
  constexpr Check kChecks[] = {sgplan::fuzz::CheckSceneBinary, sgplan::fuzz::CheckSceneJson,
                               sgplan::fuzz::CheckGridYaml,    sgplan::fuzz::CheckGridPng,
                               sgplan::fuzz::CheckLlmAnswer,   sgplan::fuzz::CheckGuideYaml,
                               sgplan::fuzz::CheckSparkDsgJson};
  const std::string violation = kChecks[SGPLAN_FUZZ_TARGET](input);
  if (!violation.empty()) {
    std::fprintf(stderr, "property violated: %s\n", violation.c_str());
    std::abort();
  }
  return 0;
}

// llm_client: the prompt template files compiled into the library (generated from llm_client/prompts/).
#pragma once

#include <utility>
#include <vector>

namespace sgplan::llm {

// (file name, file text) for every llm_client/prompts/*.prompt.
const std::vector<std::pair<const char*, const char*>>& CompiledPromptFiles();

}  // namespace sgplan::llm

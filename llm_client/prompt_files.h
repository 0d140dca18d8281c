// llm_client: the prompt template files compiled into the library (generated from llm_client/prompts/).
#ifndef SGPLAN_LLM_CLIENT_PROMPT_FILES_H_
#define SGPLAN_LLM_CLIENT_PROMPT_FILES_H_

#include <utility>
#include <vector>

namespace sgplan::llm {

// (file name, file text) for every llm_client/prompts/*.prompt.
const std::vector<std::pair<const char*, const char*>>& CompiledPromptFiles();

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_PROMPT_FILES_H_

// llm_client: versioned prompt templates (the files in llm_client/prompts/, see its README.md). A template is
// a list of role-tagged sections with {{placeholders}}; rendering gives the chat messages. The library holds
// the templates compiled into the binary, or those of a directory given at run time.
#ifndef SGPLAN_LLM_CLIENT_PROMPT_TEMPLATE_H_
#define SGPLAN_LLM_CLIENT_PROMPT_TEMPLATE_H_

#include <map>
#include <string>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "llm_client/chat_types.h"

namespace sgplan::llm {

struct PromptTemplate {
  struct Section {
    std::string role;
    std::string text;
  };
  std::string name;
  int version = 0;
  std::vector<Section> sections;
  // "translation/v1" — goes into the cache key of every request built from this template.
  std::string VersionTag() const;
};

using PromptValues = absl::flat_hash_map<std::string, std::string>;

// `source` names the template (file name) in error messages, with the line.
absl::StatusOr<PromptTemplate> ParsePromptTemplate(absl::string_view text, absl::string_view source);

// Every placeholder must have a value and every value must be used.
absl::StatusOr<std::vector<ChatMessage>> RenderPrompt(const PromptTemplate& prompt, const PromptValues& values);

class PromptLibrary {
 public:
  // The templates compiled from llm_client/prompts/.
  static absl::StatusOr<PromptLibrary> Builtin();
  // Every *.prompt file in `directory` (for trying prompt changes without a rebuild).
  static absl::StatusOr<PromptLibrary> FromDirectory(const std::string& directory);

  // The highest version of the template `name`.
  absl::StatusOr<const PromptTemplate*> Get(absl::string_view name) const;
  absl::Status Add(PromptTemplate prompt);

 private:
  std::map<std::string, PromptTemplate, std::less<>> latest_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_PROMPT_TEMPLATE_H_

#include "llm_client/prompt_template.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/container/flat_hash_set.h"
#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "core/common/status_macros.h"
#include "llm_client/prompt_files.h"

namespace sgplan::llm {

std::string PromptTemplate::VersionTag() const { return absl::StrCat(name, "/v", version); }

absl::StatusOr<PromptTemplate> ParsePromptTemplate(absl::string_view text, absl::string_view source) {
  PromptTemplate prompt;
  int line_number = 0;
  bool in_header = true;
  for (absl::string_view line : absl::StrSplit(text, '\n')) {
    ++line_number;
    if (absl::ConsumePrefix(&line, "=== ")) {
      std::string role(absl::StripAsciiWhitespace(line));
      if (role != "system" && role != "user" && role != "assistant") {
        return absl::InvalidArgumentError(
            absl::StrCat(source, ":", line_number, ": section role '", role, "' is not system, user or assistant"));
      }
      in_header = false;
      prompt.sections.push_back({role, ""});
      continue;
    }
    if (in_header) {
      if (absl::StripAsciiWhitespace(line).empty()) continue;
      if (!absl::ConsumePrefix(&line, "# ")) {
        return absl::InvalidArgumentError(
            absl::StrCat(source, ":", line_number, ": expected a '# key: value' header or a '=== role' section"));
      }
      std::pair<absl::string_view, absl::string_view> kv = absl::StrSplit(line, absl::MaxSplits(':', 1));
      absl::string_view key = absl::StripAsciiWhitespace(kv.first);
      absl::string_view value = absl::StripAsciiWhitespace(kv.second);
      if (key == "name") {
        prompt.name = std::string(value);
      } else if (key == "version") {
        if (!absl::SimpleAtoi(value, &prompt.version) || prompt.version < 1) {
          return absl::InvalidArgumentError(
              absl::StrCat(source, ":", line_number, ": version '", value, "' is not a positive integer"));
        }
      }
      continue;
    }
    absl::StrAppend(&prompt.sections.back().text, line, "\n");
  }
  if (prompt.name.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": missing '# name:' header"));
  if (prompt.version == 0) return absl::InvalidArgumentError(absl::StrCat(source, ": missing '# version:' header"));
  if (prompt.sections.empty()) return absl::InvalidArgumentError(absl::StrCat(source, ": no '=== role' section"));
  for (auto& section : prompt.sections) {
    section.text = std::string(absl::StripTrailingAsciiWhitespace(section.text));
  }
  return prompt;
}

absl::StatusOr<std::vector<ChatMessage>> RenderPrompt(const PromptTemplate& prompt, const PromptValues& values) {
  absl::flat_hash_set<std::string> used;
  std::vector<ChatMessage> messages;
  for (const auto& section : prompt.sections) {
    std::string out;
    absl::string_view rest = section.text;
    while (true) {
      size_t open = rest.find("{{");
      if (open == absl::string_view::npos) break;
      size_t close = rest.find("}}", open + 2);
      if (close == absl::string_view::npos) {
        return absl::InvalidArgumentError(absl::StrCat("prompt ", prompt.VersionTag(), ": unterminated '{{'"));
      }
      std::string name(absl::StripAsciiWhitespace(rest.substr(open + 2, close - open - 2)));
      auto it = values.find(name);
      if (it == values.end()) {
        return absl::InvalidArgumentError(
            absl::StrCat("prompt ", prompt.VersionTag(), ": no value for placeholder {{", name, "}}"));
      }
      used.insert(name);
      absl::StrAppend(&out, rest.substr(0, open), it->second);
      rest = rest.substr(close + 2);
    }
    absl::StrAppend(&out, rest);
    messages.push_back({section.role, std::move(out)});
  }
  for (const auto& [name, value] : values) {
    if (!used.contains(name)) {
      return absl::InvalidArgumentError(
          absl::StrCat("prompt ", prompt.VersionTag(), ": value '", name, "' has no placeholder"));
    }
  }
  return messages;
}

absl::Status PromptLibrary::Add(PromptTemplate prompt) {
  auto it = latest_.find(prompt.name);
  if (it != latest_.end() && it->second.version == prompt.version) {
    return absl::AlreadyExistsError(absl::StrCat("prompt ", prompt.VersionTag(), " is defined twice"));
  }
  if (it == latest_.end() || it->second.version < prompt.version) latest_[prompt.name] = std::move(prompt);
  return absl::OkStatus();
}

absl::StatusOr<PromptLibrary> PromptLibrary::Builtin() {
  PromptLibrary library;
  for (const auto& [file, text] : CompiledPromptFiles()) {
    SGPLAN_ASSIGN_OR_RETURN(PromptTemplate prompt, ParsePromptTemplate(text, file));
    SGPLAN_RETURN_IF_ERROR(library.Add(std::move(prompt)));
  }
  return library;
}

absl::StatusOr<PromptLibrary> PromptLibrary::FromDirectory(const std::string& directory) {
  PromptLibrary library;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(directory, error)) {
    if (entry.path().extension() != ".prompt") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    SGPLAN_ASSIGN_OR_RETURN(PromptTemplate prompt, ParsePromptTemplate(text.str(), entry.path().string()));
    SGPLAN_RETURN_IF_ERROR(library.Add(std::move(prompt)));
  }
  if (error) {
    return absl::NotFoundError(absl::StrCat("prompt directory '", directory, "': ", error.message()));
  }
  return library;
}

absl::StatusOr<const PromptTemplate*> PromptLibrary::Get(absl::string_view name) const {
  auto it = latest_.find(name);
  if (it == latest_.end()) return absl::NotFoundError(absl::StrCat("no prompt template named '", name, "'"));
  return &it->second;
}

}  // namespace sgplan::llm

#include "llm_client/chat_json.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "core/common/text_excerpt.h"
#include "nlohmann/json.hpp"

namespace sgplan::llm {
namespace {

using nlohmann::json;

json MessagesJson(const ChatRequest& request) {
  json messages = json::array();
  for (const ChatMessage& m : request.messages) messages.push_back({{"role", m.role}, {"content", m.content}});
  return messages;
}

json ResponseFormat(const ChatRequest& request) {
  if (request.response_format_json.empty()) return nullptr;
  json parsed = json::parse(request.response_format_json, nullptr, /*allow_exceptions=*/false);
  return parsed.is_discarded() ? json(request.response_format_json) : parsed;
}

int64_t IntOr(const json& object, const char* key) {
  auto it = object.find(key);
  return it != object.end() && it->is_number_integer() ? it->get<int64_t>() : 0;
}

}  // namespace

std::string ChatRequestToJson(const ChatRequest& request) {
  json body = {{"model", request.model}, {"messages", MessagesJson(request)}, {"temperature", request.temperature}};
  if (request.max_tokens) body["max_tokens"] = *request.max_tokens;
  if (request.seed) body["seed"] = *request.seed;
  json format = ResponseFormat(request);
  if (!format.is_null()) body["response_format"] = format;
  return body.dump();
}

std::string CanonicalRequestJson(const ChatRequest& request) {
  // nlohmann::json objects are std::map-backed, so dump() is key-sorted: a canonical form.
  json key = {{"model", request.model},
              {"messages", MessagesJson(request)},
              {"temperature", request.temperature},
              {"max_tokens", request.max_tokens ? json(*request.max_tokens) : json(nullptr)},
              {"seed", request.seed ? json(*request.seed) : json(nullptr)},
              {"response_format", ResponseFormat(request)},
              {"template_version", request.template_version}};
  return key.dump();
}

std::string ExtractErrorMessage(absl::string_view body) {
  json parsed = json::parse(body.begin(), body.end(), nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded() || !parsed.is_object()) return "";
  auto error = parsed.find("error");
  if (error == parsed.end()) return "";
  if (error->is_string()) return error->get<std::string>();
  if (error->is_object()) {
    auto message = error->find("message");
    if (message != error->end() && message->is_string()) return message->get<std::string>();
    return error->dump();
  }
  return error->dump();
}

absl::StatusOr<ChatResponse> ParseChatResponseJson(absl::string_view body) {
  json parsed = json::parse(body.begin(), body.end(), nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded() || !parsed.is_object()) {
    return absl::DataLossError(absl::StrCat("chat response is not a JSON object (", body.size(), " bytes)"));
  }
  if (parsed.contains("error") && !parsed["error"].is_null()) {
    return absl::InternalError(absl::StrCat("chat endpoint returned an error: ", Excerpt(ExtractErrorMessage(body))));
  }
  auto choices = parsed.find("choices");
  if (choices == parsed.end() || !choices->is_array() || choices->empty() || !(*choices)[0].is_object()) {
    return absl::DataLossError("chat response has no choices[0]");
  }
  const json& choice = (*choices)[0];
  auto message = choice.find("message");
  if (message == choice.end() || !message->is_object()) {
    return absl::DataLossError("chat response has no choices[0].message");
  }
  auto content = message->find("content");
  if (content == message->end() || !content->is_string()) {
    return absl::DataLossError("chat response has no string choices[0].message.content");
  }
  ChatResponse response;
  response.content = content->get<std::string>();
  auto finish = choice.find("finish_reason");
  if (finish != choice.end() && finish->is_string()) response.finish_reason = finish->get<std::string>();
  auto usage = parsed.find("usage");
  if (usage != parsed.end() && usage->is_object()) {
    response.usage.prompt_tokens = IntOr(*usage, "prompt_tokens");
    response.usage.completion_tokens = IntOr(*usage, "completion_tokens");
    response.usage.total_tokens = IntOr(*usage, "total_tokens");
  }
  return response;
}

}  // namespace sgplan::llm

// llm_client: JSON encoding of chat requests and decoding of chat responses / `{"error": …}` bodies.
// JSON is handled with nlohmann::json (Debian's nlohmann-json3-dev, header-only): it gives sorted-key
// serialisation for canonical cache keys and precise parse errors; protobuf's Struct would lose integer types.
#ifndef SGPLAN_LLM_CLIENT_CHAT_JSON_H_
#define SGPLAN_LLM_CLIENT_CHAT_JSON_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "llm_client/chat_types.h"

namespace sgplan::llm {

// The body of POST /chat/completions.
std::string ChatRequestToJson(const ChatRequest& request);

// Canonical JSON (sorted keys, no whitespace) of what determines an answer: model, messages, temperature,
// max_tokens, seed, response_format and the template version. Its SHA-256 is the cache key.
std::string CanonicalRequestJson(const ChatRequest& request);

// Parses a 2xx body. Malformed JSON or a missing choices[0].message.content is kDataLoss; an `error` object
// becomes a status carrying the server's message.
absl::StatusOr<ChatResponse> ParseChatResponseJson(absl::string_view body);

// The server's message from an `{"error": {"message": …}}` (or `{"error": "…"}`) body, or empty.
std::string ExtractErrorMessage(absl::string_view body);

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_CHAT_JSON_H_

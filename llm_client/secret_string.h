// llm_client: a string that holds a credential (the API key). It cannot be streamed, formatted or
// concatenated by accident: the only way to the bytes is `Reveal()`, used where the HTTP header is built.
#ifndef SGPLAN_LLM_CLIENT_SECRET_STRING_H_
#define SGPLAN_LLM_CLIENT_SECRET_STRING_H_

#include <string>
#include <utility>

namespace sgplan::llm {

class SecretString {
 public:
  SecretString() = default;
  explicit SecretString(std::string value) : value_(std::move(value)) {}

  bool empty() const { return value_.empty(); }
  const std::string& Reveal() const { return value_; }
  // What logs and debug output show instead of the value.
  static constexpr const char* kRedacted = "[redacted]";

 private:
  std::string value_;
};

}  // namespace sgplan::llm

#endif  // SGPLAN_LLM_CLIENT_SECRET_STRING_H_

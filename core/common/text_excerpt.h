// Bounded echoes of untrusted text (LLM replies, client-sent strings) in error messages and log lines: a long
// text is cut to its first characters and its full size is stated, so one large input cannot turn into an equally
// large status message or log line.
#ifndef SGPLAN_CORE_COMMON_TEXT_EXCERPT_H_
#define SGPLAN_CORE_COMMON_TEXT_EXCERPT_H_

#include <cstddef>
#include <string>

#include "absl/strings/string_view.h"

namespace sgplan {

// Characters of an untrusted text kept when it is echoed.
inline constexpr size_t kExcerptChars = 200;

// `text` itself when it has at most `max_chars` bytes; otherwise its first `max_chars` bytes (cut back to a whole
// UTF-8 character) followed by "… (N bytes)", N being the size of the whole text.
inline std::string Excerpt(absl::string_view text, size_t max_chars = kExcerptChars) {
  if (text.size() <= max_chars) return std::string(text);
  size_t cut = max_chars;
  // Never split a multi-byte character: step back over continuation bytes (10xxxxxx).
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  std::string out(text.substr(0, cut));
  out += "\xE2\x80\xA6 (";  // "…"
  out += std::to_string(text.size());
  out += " bytes)";
  return out;
}

}  // namespace sgplan

#endif  // SGPLAN_CORE_COMMON_TEXT_EXCERPT_H_

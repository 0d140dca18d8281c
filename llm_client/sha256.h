// llm_client: SHA-256 (OpenSSL) as lower-case hex, for cache keys and cache entry checksums.
#pragma once

#include <string>

#include "absl/strings/string_view.h"

namespace sgplan::llm {

std::string Sha256Hex(absl::string_view data);

}  // namespace sgplan::llm

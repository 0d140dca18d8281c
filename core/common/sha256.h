// SHA-256 (OpenSSL's EVP interface): of one string, or of data fed piece by piece — the one implementation for
// cache keys and checksums, scene digests, token digests and mission ids.
#ifndef SGPLAN_CORE_COMMON_SHA256_H_
#define SGPLAN_CORE_COMMON_SHA256_H_

#include <array>
#include <span>
#include <string>

#include "absl/strings/string_view.h"

struct evp_md_ctx_st;

namespace sgplan::common {

using Sha256Digest = std::array<unsigned char, 32>;

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void Update(absl::string_view bytes);
  // The values' bytes as they lie in memory.
  template <typename T>
  void Update(std::span<const T> values) {
    Update(absl::string_view(reinterpret_cast<const char*>(values.data()), values.size_bytes()));
  }
  // The digest of everything fed so far; call once.
  Sha256Digest Finish();

 private:
  evp_md_ctx_st* context_;
};

Sha256Digest Sha256Of(absl::string_view data);
// Lower-case hex, 64 characters.
std::string Sha256Hex(absl::string_view data);
std::string ToHex(const Sha256Digest& digest);

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_SHA256_H_

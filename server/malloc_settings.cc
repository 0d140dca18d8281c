#include "server/malloc_settings.h"

#include <malloc.h>

#include "absl/base/config.h"
#include "absl/strings/str_cat.h"

namespace sgplan::server {

absl::Status ApplyMallocSettings(const ServerConfig& config) {
  if (config.malloc_arena_max == 0) return absl::OkStatus();  // glibc's default
#if !defined(ABSL_HAVE_ADDRESS_SANITIZER) && !defined(ABSL_HAVE_THREAD_SANITIZER) && \
    !defined(ABSL_HAVE_MEMORY_SANITIZER)
  // (In a sanitizer build its runtime replaces glibc's allocator: no arenas, and its mallopt refuses everything.)
  if (mallopt(M_ARENA_MAX, static_cast<int>(config.malloc_arena_max)) != 1) {
    return absl::InternalError(
        absl::StrCat("--malloc-arena-max ", config.malloc_arena_max, ": glibc refused M_ARENA_MAX"));
  }
#endif
  return absl::OkStatus();
}

}  // namespace sgplan::server

// Process-wide glibc malloc settings from the server's configuration, applied once at start before any thread
// exists (arenas are created per thread on first use). Kept out of the service so tests that embed it leave
// their own process's allocator alone.
#ifndef SGPLAN_SERVER_MALLOC_SETTINGS_H_
#define SGPLAN_SERVER_MALLOC_SETTINGS_H_

#include "absl/status/status.h"
#include "server/server_config.h"

namespace sgplan::server {

// InternalError naming the flag when glibc refuses a value. Nothing to apply in a sanitizer build (its runtime
// owns malloc).
absl::Status ApplyMallocSettings(const ServerConfig& config);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_MALLOC_SETTINGS_H_

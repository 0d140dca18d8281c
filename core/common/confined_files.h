// Reading files whose names come from untrusted input (a request path, the map paths inside building.yaml).
// Confined access resolves a path under a set of root directories without ever touching anything outside
// them: "..", absolute paths elsewhere and symlinks leading out are refused from the path text and the links'
// own targets alone, so no error tells whether a file outside exists. Reads accept regular files only (no
// device, FIFO or socket can stall or flood the reader) and refuse a file over the size cap before reading.
#ifndef SGPLAN_CORE_COMMON_CONFINED_FILES_H_
#define SGPLAN_CORE_COMMON_CONFINED_FILES_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/common/interrupt.h"

namespace sgplan::common {

struct FileAccess {
  // false: any path the process can read (local tools); true: only under `roots`, and none when it is empty.
  bool confined = false;
  std::vector<std::string> roots;  // canonical absolute directories
  uint64_t max_file_bytes = 256ull << 20;
};

absl::Status ValidateFileAccess(const FileAccess& access);

// A relative `path` is looked up under each root in order; an absolute one must lie under some root. The
// result is the canonical path of an existing file or directory inside a root. Errors (`field` names the
// input): INVALID_ARGUMENT (empty, NUL byte), PERMISSION_DENIED (no roots, "..", outside every root, or a
// symlink leading out), NOT_FOUND (nothing there inside the roots).
absl::StatusOr<std::string> ResolveUnderRoots(absl::string_view path, const std::vector<std::string>& roots,
                                              absl::string_view field);

// The whole regular file at `path` (resolved under the roots when confined). Beyond ResolveUnderRoots's
// errors: INVALID_ARGUMENT (not a regular file), RESOURCE_EXHAUSTED (LimitExceededError "file_bytes"),
// DATA_LOSS (read error), CANCELLED / DEADLINE_EXCEEDED when `interrupt` (may be null) fires mid-read.
absl::StatusOr<std::string> ReadRegularFile(const std::string& path, const FileAccess& access, absl::string_view field,
                                            const Interrupt* interrupt = nullptr);

}  // namespace sgplan::common

#endif  // SGPLAN_CORE_COMMON_CONFINED_FILES_H_

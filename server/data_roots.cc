#include "server/data_roots.h"

#include "absl/strings/str_cat.h"
#include "core/common/confined_files.h"

namespace sgplan::server {

absl::StatusOr<std::string> ResolveUnderDataRoots(absl::string_view path, const std::vector<std::string>& roots,
                                                  absl::string_view field) {
  if (roots.empty() && !path.empty()) {
    return absl::PermissionDeniedError(
        absl::StrCat(field, " '", path, "': the server has no --data-root, so it reads no files"));
  }
  return common::ResolveUnderRoots(path, roots, field);
}

}  // namespace sgplan::server

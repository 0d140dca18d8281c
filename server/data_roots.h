// Confines client-supplied paths to the configured data roots: nothing a client sends may make
// the server read outside them (no "..", no absolute paths elsewhere, no symlinks leading out).
#ifndef SGPLAN_SERVER_DATA_ROOTS_H_
#define SGPLAN_SERVER_DATA_ROOTS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace sgplan::server {

// `roots` are canonical absolute directories. A relative `path` is looked up under each root in
// order; an absolute one must lie under some root. The result is the canonical path of an
// existing file or directory, whose every symlink resolves inside the same root.
// Errors: PERMISSION_DENIED (no roots configured, "..", outside every root), NOT_FOUND (no such
// file under the roots), INVALID_ARGUMENT (empty path or NUL byte). `field` names the request field.
// The resolution is core's (common::ResolveUnderRoots), which the scene importer also applies to every file a
// building.yaml names; no error tells whether a path outside the roots exists.
absl::StatusOr<std::string> ResolveUnderDataRoots(absl::string_view path, const std::vector<std::string>& roots,
                                                  absl::string_view field);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_DATA_ROOTS_H_

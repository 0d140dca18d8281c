#include "server/data_roots.h"

#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace sgplan::server {
namespace {

namespace fs = std::filesystem;

bool IsUnder(const fs::path& candidate, const fs::path& root) {
  auto c = candidate.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++c) {
    if (r->empty()) continue;  // trailing separator
    if (c == candidate.end() || *c != *r) return false;
  }
  return true;
}

}  // namespace

absl::StatusOr<std::string> ResolveUnderDataRoots(absl::string_view path, const std::vector<std::string>& roots,
                                                  absl::string_view field) {
  if (path.empty()) return absl::InvalidArgumentError(absl::StrCat(field, " is empty"));
  if (path.find('\0') != absl::string_view::npos) {
    return absl::InvalidArgumentError(absl::StrCat(field, " contains a NUL byte"));
  }
  if (roots.empty()) {
    return absl::PermissionDeniedError(
        absl::StrCat(field, " '", path, "': the server has no --data-root, so it reads no files"));
  }
  for (absl::string_view part : absl::StrSplit(path, '/')) {
    if (part == "..") {
      return absl::PermissionDeniedError(absl::StrCat(field, " '", path, "' may not contain '..'"));
    }
  }
  const fs::path requested{std::string(path)};
  std::vector<fs::path> candidates;
  if (requested.is_absolute()) {
    for (const auto& root : roots) {
      if (IsUnder(requested.lexically_normal(), fs::path(root))) candidates.push_back(requested);
    }
    if (candidates.empty()) {
      return absl::PermissionDeniedError(absl::StrCat(field, " '", path, "' is outside every data root"));
    }
  } else {
    for (const auto& root : roots) candidates.push_back(fs::path(root) / requested);
  }
  for (const auto& candidate : candidates) {
    std::error_code error;
    if (!fs::exists(candidate, error)) continue;
    const fs::path canonical = fs::canonical(candidate, error);
    if (error) continue;
    for (const auto& root : roots) {
      if (IsUnder(canonical, fs::path(root))) return canonical.string();
    }
    return absl::PermissionDeniedError(
        absl::StrCat(field, " '", path, "' resolves (through a symlink) outside every data root"));
  }
  return absl::NotFoundError(absl::StrCat(field, " '", path, "' does not exist under any data root"));
}

}  // namespace sgplan::server

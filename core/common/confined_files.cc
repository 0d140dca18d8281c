// Component-by-component resolution under the roots, and a bounded read of one regular file.
#include "core/common/confined_files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <filesystem>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "core/common/limit_status.h"
#include "core/common/status_macros.h"

namespace sgplan::common {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxSymlinks = 40;  // as the kernel's ELOOP bound
constexpr size_t kReadChunk = 1 << 20;

bool IsUnder(const fs::path& candidate, const fs::path& root) {
  auto c = candidate.begin();
  for (auto r = root.begin(); r != root.end(); ++r, ++c) {
    if (r->empty()) continue;  // trailing separator
    if (c == candidate.end() || *c != *r) return false;
  }
  return true;
}

// The first root that `path` (absolute, lexically normal) lies under, or null.
const std::string* RootOf(const fs::path& path, const std::vector<std::string>& roots) {
  for (const std::string& root : roots) {
    if (IsUnder(path, fs::path(root))) return &root;
  }
  return nullptr;
}

void PrependComponents(const fs::path& path, std::deque<fs::path>& pending) {
  std::deque<fs::path> parts(path.begin(), path.end());
  pending.insert(pending.begin(), parts.begin(), parts.end());
}

enum class Found { kInside, kOutside, kMissing };
struct Resolution {
  Found found = Found::kMissing;
  fs::path path;
};

// Follows `candidate` (absolute, lexically normal) from its root one component at a time. Symlinks are read,
// never followed by the system, and their targets checked against the roots before the next look-up, so
// nothing outside the roots is ever examined.
Resolution ResolveInside(const fs::path& candidate, const std::vector<std::string>& roots) {
  const std::string* root = RootOf(candidate, roots);
  if (root == nullptr) return {Found::kOutside, {}};
  fs::path current(*root);
  std::deque<fs::path> pending;
  PrependComponents(candidate.lexically_relative(current), pending);
  int links = 0;
  while (!pending.empty()) {
    const fs::path part = pending.front();
    pending.pop_front();
    if (part.empty() || part == ".") continue;
    if (part == "..") {
      current = current.parent_path();
      if (RootOf(current, roots) == nullptr) return {Found::kOutside, {}};
      continue;
    }
    const fs::path next = current / part;
    std::error_code error;
    const fs::file_status status = fs::symlink_status(next, error);
    if (error || !fs::exists(status)) return {Found::kMissing, {}};
    if (!fs::is_symlink(status)) {
      current = next;
      continue;
    }
    if (++links > kMaxSymlinks) return {Found::kMissing, {}};
    const fs::path target = fs::read_symlink(next, error);
    if (error || target.empty()) return {Found::kMissing, {}};
    if (target.is_absolute()) {
      const fs::path normal = target.lexically_normal();
      root = RootOf(normal, roots);
      if (root == nullptr) return {Found::kOutside, {}};
      current = fs::path(*root);
      PrependComponents(normal.lexically_relative(current), pending);
    } else {
      PrependComponents(target, pending);
    }
  }
  return {Found::kInside, current};
}

}  // namespace

absl::Status ValidateFileAccess(const FileAccess& access) {
  if (access.max_file_bytes == 0) return absl::InvalidArgumentError("file access: max_file_bytes must be positive");
  for (const std::string& root : access.roots) {
    if (!fs::path(root).is_absolute()) {
      return absl::InvalidArgumentError(absl::StrCat("file access: root '", root, "' is not absolute"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> ResolveUnderRoots(absl::string_view path, const std::vector<std::string>& roots,
                                              absl::string_view field) {
  if (path.empty()) return absl::InvalidArgumentError(absl::StrCat(field, " is empty"));
  if (path.find('\0') != absl::string_view::npos) {
    return absl::InvalidArgumentError(absl::StrCat(field, " contains a NUL byte"));
  }
  if (roots.empty()) {
    return absl::PermissionDeniedError(
        absl::StrCat(field, " '", path, "': no data root is configured, so no file is read"));
  }
  for (absl::string_view part : absl::StrSplit(path, '/')) {
    if (part == "..") return absl::PermissionDeniedError(absl::StrCat(field, " '", path, "' may not contain '..'"));
  }
  const fs::path requested{std::string(path)};
  std::vector<fs::path> candidates;
  if (requested.is_absolute()) {
    if (RootOf(requested.lexically_normal(), roots) == nullptr) {
      return absl::PermissionDeniedError(absl::StrCat(field, " '", path, "' is outside every data root"));
    }
    candidates.push_back(requested.lexically_normal());
  } else {
    for (const std::string& root : roots) candidates.push_back((fs::path(root) / requested).lexically_normal());
  }
  for (const fs::path& candidate : candidates) {
    const Resolution resolution = ResolveInside(candidate, roots);
    if (resolution.found == Found::kInside) return resolution.path.string();
    if (resolution.found == Found::kOutside) {
      return absl::PermissionDeniedError(
          absl::StrCat(field, " '", path, "' resolves (through a symlink) outside every data root"));
    }
  }
  return absl::NotFoundError(absl::StrCat(field, " '", path, "' does not exist under any data root"));
}

absl::StatusOr<std::string> ReadRegularFile(const std::string& path, const FileAccess& access, absl::string_view field,
                                            const Interrupt* interrupt) {
  SGPLAN_RETURN_IF_ERROR(ValidateFileAccess(access));
  std::string resolved = path;
  if (access.confined) {
    SGPLAN_ASSIGN_OR_RETURN(resolved, ResolveUnderRoots(path, access.roots, field));
  }
  // Non-blocking, so opening a FIFO returns at once (and is then refused); a confined path has no symlink left,
  // so one swapped in since the resolution is refused too.
  const int flags = O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK | (access.confined ? O_NOFOLLOW : 0);
  const int fd = ::open(resolved.c_str(), flags);
  if (fd < 0) {
    if (errno == ENOENT) return absl::NotFoundError(absl::StrCat(field, " '", path, "' does not exist"));
    return absl::PermissionDeniedError(absl::StrCat(field, " '", path, "' cannot be opened: ", std::strerror(errno)));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info;
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    return absl::InvalidArgumentError(absl::StrCat(field, " '", path, "' is not a regular file"));
  }
  auto too_big = [&](uint64_t bytes) {
    return LimitExceededError(
        absl::StrCat(field, " '", path, "' has ", bytes, " bytes, over the limit of ", access.max_file_bytes),
        "file_bytes");
  };
  if (static_cast<uint64_t>(info.st_size) > access.max_file_bytes) return too_big(info.st_size);
  std::string bytes;
  bytes.reserve(static_cast<size_t>(info.st_size));
  char chunk[4096];
  size_t since_poll = 0;
  for (;;) {
    const ssize_t n = ::read(fd, chunk, sizeof(chunk));
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return absl::DataLossError(absl::StrCat(field, " '", path, "': read error: ", std::strerror(errno)));
    }
    bytes.append(chunk, static_cast<size_t>(n));
    if (bytes.size() > access.max_file_bytes) return too_big(bytes.size());  // it grew while being read
    since_poll += static_cast<size_t>(n);
    if (since_poll >= kReadChunk && interrupt != nullptr) {
      since_poll = 0;
      if (interrupt->Stopped()) return interrupt->ToStatus(absl::StrCat(bytes.size(), " bytes"), "file read");
    }
  }
  return bytes;
}

}  // namespace sgplan::common

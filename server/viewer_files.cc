#include "server/viewer_files.h"

#include "absl/strings/match.h"

namespace sgplan::server {

const EmbeddedFile* FindViewerFile(absl::string_view name) {
  for (const EmbeddedFile& file : ViewerFiles()) {
    if (file.name == name) return &file;
  }
  return nullptr;
}

absl::string_view ViewerContentType(absl::string_view name) {
  if (absl::EndsWith(name, ".html")) return "text/html; charset=utf-8";
  if (absl::EndsWith(name, ".js")) return "text/javascript; charset=utf-8";
  if (absl::EndsWith(name, ".css")) return "text/css; charset=utf-8";
  if (absl::EndsWith(name, ".svg")) return "image/svg+xml";
  return "application/octet-stream";
}

}  // namespace sgplan::server

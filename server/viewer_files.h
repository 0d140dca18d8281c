// The plan viewer's static files (server/viewer/), compiled into the server by cmake/embed_files.cmake and
// served by the HTTP door at GET / and GET /viewer/<file>.
#ifndef SGPLAN_SERVER_VIEWER_FILES_H_
#define SGPLAN_SERVER_VIEWER_FILES_H_

#include <span>

#include "absl/strings/string_view.h"

namespace sgplan::server {

struct EmbeddedFile {
  absl::string_view name;  // the file's name, e.g. "viewer.js"
  absl::string_view bytes;
};

// Every file, in the order CMake lists them (generated).
std::span<const EmbeddedFile> ViewerFiles();

// The file called `name`, or null.
const EmbeddedFile* FindViewerFile(absl::string_view name);

// The Content-Type to serve a file called `name` with (by its extension; octet-stream for others).
absl::string_view ViewerContentType(absl::string_view name);

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_VIEWER_FILES_H_
